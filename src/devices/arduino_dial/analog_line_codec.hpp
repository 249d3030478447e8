#pragma once
// The manual intensity dial as most labs build it: a potentiometer on an Arduino analog
// input, read by the Arduino IDE's example sketch AnalogReadSerial
//
//   Serial.begin(9600); ... Serial.println(analogRead(A0));    // "0" .. "1023" + CR LF
//
// i.e. one decimal reading per line, 0 .. full_scale (1023 for the 10-bit ADC of an Uno).
// Decoding allocates nothing and throws nothing.
#include <optional>
#include <string_view>

namespace fesctl::devices {

/// The reading of one line (without CR/LF; blanks around it allowed), or nothing when the
/// line is not a whole number in [0, full_scale].
std::optional<int> decode_analog_line(std::string_view line, int full_scale) noexcept;

}  // namespace fesctl::devices
