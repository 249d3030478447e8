// The arduino_dial kind: the clinician's manual intensity dial (seed 000 §2.1, thesis §5.6)
// as a potentiometer on an Arduino running AnalogReadSerial (analog_line_codec.hpp). It
// brings a dial only; join it after a stimulator: "rehastim2:/dev/ttyUSB0+arduino_dial:/dev/ttyACM0".
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/arduino_dial/arduino_dial_driver.hpp"
#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/input_stream_check.hpp"

namespace fesctl::devices {
namespace {

ArduinoDialOptions dial_settings(const DevicePart& p) {
  ArduinoDialOptions o;
  o.baud = static_cast<int>(p.number("baud"));
  o.full_scale = static_cast<int>(p.number("full_scale"));
  o.stale_ms = p.number("stale_ms");
  return o;
}

}  // namespace

DeviceKindInfo arduino_dial_kind() {
  DeviceKindInfo k;
  k.name = "arduino_dial";
  k.summary =
      "manual intensity dial: potentiometer on an Arduino printing analogRead() lines (join after a "
      "stimulator with +)";
  k.example = "arduino_dial:/dev/ttyACM0,full_scale=4095";
  k.brings_dial = true;
  k.options = {{"baud", "serial speed", {}, "9600"},
               {"full_scale", "reading of the dial turned fully up", {}, "1023"},
               {"stale_ms", "older readings give intensity 0, ms", {}, "500"}};
  k.validate = [](const DevicePart& p) {
    const double fs = p.number("full_scale");
    if (!(fs >= 1 && fs <= 1e6) || fs != static_cast<double>(static_cast<long>(fs))) {
      throw std::invalid_argument(
          fmt::format("full_scale = {}: must be a whole number in [1, 1000000]", p.option("full_scale")));
    }
    if (!(p.number("baud") >= 1 && p.number("baud") <= 1e7)) {
      throw std::invalid_argument(fmt::format("baud = {}: not a serial speed", p.option("baud")));
    }
    dial_settings(p).validate();
  };
  k.describe = [](const DevicePart& p) {
    const ArduinoDialOptions o = dial_settings(p);
    return fmt::format("Arduino dial at {} baud, full scale {}, silent after {} ms means 0", o.baud,
                       o.full_scale, o.stale_ms);
  };
  k.open = [](const DevicePart& p, HardwareDevices& out) {
    out.dial = std::make_shared<ArduinoDial>(p.port, dial_settings(p));
  };
  k.self_test = [](const DevicePart& p, const DeviceCheckSettings&) {
    return check_input_stream(p.text(), p.port, "analog-lines", "of full scale", [&p] {
      auto dial = std::make_shared<ArduinoDial>(p.port, dial_settings(p));
      return std::function<InputPoll()>([dial] {
        const bool valid = dial->readings() > 0 && !dial->faulted();
        return InputPoll{valid, dial->intensity(), dial->readings()};
      });
    });
  };
  return k;
}

}  // namespace fesctl::devices
