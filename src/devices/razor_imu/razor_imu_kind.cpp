// The razor_imu kind: the foot-pitch sensor of the drop-foot session (a SparkFun Razor IMU
// with the Razor AHRS firmware, razor_ypr_codec.hpp). It brings a pitch sensor only; join
// it to a stimulator with '+': "rehastim2:/dev/ttyUSB0+razor_imu:/dev/ttyUSB1".
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/device_kind.hpp"
#include "fesctl/devices/input_stream_check.hpp"
#include "fesctl/devices/razor_imu/razor_imu_driver.hpp"

namespace fesctl::devices {
namespace {

RazorImuOptions razor_settings(const DevicePart& p) {
  RazorImuOptions o;
  o.baud = static_cast<int>(p.number("baud"));
  o.use_roll = p.option("axis") == "roll";
  o.stale_ms = p.number("stale_ms");
  return o;
}

}  // namespace

DeviceKindInfo razor_imu_kind() {
  DeviceKindInfo k;
  k.name = "razor_imu";
  k.summary =
      "foot-pitch sensor: Razor IMU streaming \"#YPR=yaw,pitch,roll\" lines (join after a stimulator with +)";
  k.example = "razor_imu:/dev/ttyUSB1,axis=roll";
  k.brings_pitch_sensor = true;
  k.options = {{"baud", "serial speed", {}, "57600"},
               {"axis", "which angle of the board is the foot pitch", {"pitch", "roll"}, "pitch"},
               {"stale_ms", "a sample older than this is invalid, ms", {}, "100"}};
  k.validate = [](const DevicePart& p) {
    if (!(p.number("baud") >= 1 && p.number("baud") <= 1e7)) {
      throw std::invalid_argument(fmt::format("baud = {}: not a serial speed", p.option("baud")));
    }
    razor_settings(p).validate();
  };
  k.describe = [](const DevicePart& p) {
    const RazorImuOptions o = razor_settings(p);
    return fmt::format("Razor IMU at {} baud, foot pitch = board {}, stale after {} ms", o.baud,
                       o.use_roll ? "roll" : "pitch", o.stale_ms);
  };
  k.open = [](const DevicePart& p, HardwareDevices& out) {
    out.pitch_sensor = std::make_shared<RazorImuPitchSensor>(p.port, razor_settings(p));
  };
  k.self_test = [](const DevicePart& p, const DeviceCheckSettings&) {
    return check_input_stream(p.text(), p.port, "razor-ypr", "deg", [&p] {
      auto sensor = std::make_shared<RazorImuPitchSensor>(p.port, razor_settings(p));
      return std::function<InputPoll()>([sensor] {
        const PitchSample s = sensor->read();
        return InputPoll{s.valid, s.pitch_deg, s.sequence};
      });
    });
  };
  return k;
}

}  // namespace fesctl::devices
