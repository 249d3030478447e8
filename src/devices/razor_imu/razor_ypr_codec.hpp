#pragma once
// The text output of the Razor AHRS firmware on the SparkFun 9DOF Razor IMU, the sensor of
// Seel/Schauer/Raisch 2013 §3 (footnote 5): one line per sample, at 50 Hz by default,
//
//   #YPR=<yaw>,<pitch>,<roll>\r\n        angles in degrees, decimal text, e.g. "#YPR=-155.73,-10.12,2.34"
//
// after the commands "#ot" (output angles as text) and "#o1" (stream continuously) that the
// driver sends when it opens the port. Any other line (the firmware's "#SYNCH" answers,
// calibration output) is not a sample. Decoding allocates nothing and throws nothing.
#include <optional>
#include <string_view>

namespace fesctl::devices {

struct RazorYpr {
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

/// The angles of one line (without its CR/LF), or nothing when it is not a "#YPR=" line
/// with three finite numbers.
std::optional<RazorYpr> decode_razor_ypr(std::string_view line) noexcept;

/// The commands the driver sends at open: text angles, continuous streaming.
inline constexpr std::string_view kRazorStartCommands = "#ot#o1";

}  // namespace fesctl::devices
