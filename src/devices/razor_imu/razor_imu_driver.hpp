#pragma once
// The foot-pitch sensor on a Razor IMU (razor_ypr_codec.hpp) at the serial port: the
// reader thread decodes each "#YPR=" line and publishes the chosen angle (pitch, or roll
// when the board is mounted turned by 90 degrees) with its receive time; read() takes the
// newest one without waiting. A sample older than stale_ms is reported invalid (the runtime
// supervisor's stale-sensor stop then acts), and so is everything after the port is gone.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "fesctl/devices/input_devices.hpp"
#include "fesctl/devices/serial_line_reader.hpp"

namespace fesctl::devices {

struct RazorImuOptions {
  int baud = 57600;         ///< the firmware's default
  bool use_roll = false;    ///< axis = roll: the board's roll is the foot's pitch
  double stale_ms = 100.0;  ///< five samples at 50 Hz
  void validate() const;    ///< throws std::invalid_argument naming the field and value
};

class RazorImuPitchSensor final : public PitchSensor, private LineSink {
 public:
  /// Opens the port (std::runtime_error naming it) and sends kRazorStartCommands.
  RazorImuPitchSensor(const std::string& port, const RazorImuOptions& options);
  ~RazorImuPitchSensor() override;
  PitchSample read() noexcept override;
  bool faulted() const noexcept override;
  std::uint64_t bad_lines() const noexcept { return bad_lines_.load(std::memory_order_relaxed); }

 private:
  void on_line(std::string_view line) noexcept override;
  double now_s() const noexcept;
  RazorImuOptions options_;
  std::chrono::steady_clock::time_point epoch_;
  std::atomic<double> pitch_deg_{0.0};
  std::atomic<double> received_s_{0.0};
  std::atomic<std::uint32_t> sequence_{0};
  std::atomic<std::uint64_t> bad_lines_{0};
  std::atomic<std::uint32_t> bad_in_a_row_{0};
  std::unique_ptr<SerialLineReader> reader_;  // last: its thread calls on_line()
};

}  // namespace fesctl::devices
