#pragma once
// The manual intensity dial on an Arduino potentiometer reader (analog_line_codec.hpp):
// intensity() = reading / full_scale in [0, 1]. A dial that stops talking must not hold
// the last intensity: once the newest reading is older than stale_ms, or the port is gone,
// intensity() is 0 (no stimulation) and faulted() is true. Whatever the dial says, the
// pulse width it gives is limited again by the safety supervisor (runtime/).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/serial_line_reader.hpp"

namespace fesctl::devices {

struct ArduinoDialOptions {
  int baud = 9600;          ///< AnalogReadSerial's Serial.begin(9600)
  int full_scale = 1023;    ///< reading of the dial turned fully up (10-bit ADC)
  double stale_ms = 500.0;  ///< AnalogReadSerial sends every few ms
  void validate() const;    ///< throws std::invalid_argument naming the field and value
};

class ArduinoDial final : public IntensityDial, private LineSink {
 public:
  /// Opens the port; throws std::runtime_error naming it.
  ArduinoDial(const std::string& port, const ArduinoDialOptions& options);
  ~ArduinoDial() override;
  double intensity() const noexcept override;
  bool faulted() const noexcept;
  std::uint32_t readings() const noexcept { return readings_.load(std::memory_order_acquire); }
  std::uint64_t bad_lines() const noexcept { return bad_lines_.load(std::memory_order_relaxed); }

 private:
  void on_line(std::string_view line) noexcept override;
  double now_s() const noexcept;
  bool fresh() const noexcept;
  ArduinoDialOptions options_;
  std::chrono::steady_clock::time_point epoch_;
  std::atomic<double> fraction_{0.0};
  std::atomic<double> received_s_{0.0};
  std::atomic<std::uint32_t> readings_{0};
  std::atomic<std::uint64_t> bad_lines_{0};
  std::unique_ptr<SerialLineReader> reader_;  // last: its thread calls on_line()
};

}  // namespace fesctl::devices
