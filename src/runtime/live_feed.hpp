#pragma once
// The hand-off from the loop to a live view (`fesctl session ... --live HOST:PORT`): the
// loop publishes one sample per recorded row; a web server on its own threads takes them.
// The same rule as the recorder: publish() copies the sample into a triple buffer (the
// newest sample, for /api/state) and a lock-free single-producer ring (the stream of
// samples for the page) and returns. A full ring (a stalled consumer) drops the sample and
// counts it; the loop never waits for a browser.
//
// The feed is process-wide: the command line installs one (install_live_feed) before the
// session runs, and every SignalRecorder built while it is installed publishes its rows,
// so every session that records its trials gets the live view without code of its own.
// The trial is the journal's name, the stage the session's last progress line.
//
// Real-time contract: publish() and LiveRowMap::sample() allocate nothing, take no lock
// and throw nothing. begin_trial(), set_stage() and the consumer side may allocate.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/base/latest_value.hpp"
#include "fesctl/base/spsc_ring.hpp"

namespace fesctl::runtime {

/// Most stimulation channels a live sample carries (the recorder's pw_ch<i>_us columns).
inline constexpr std::size_t kLiveMaxChannels = 8;

/// One recorded row as the live view shows it. NaN: the recorder has no such column.
struct LiveSample {
  std::uint64_t seq = 0;    ///< 1, 2, ... in publishing order (0: nothing published yet)
  std::uint32_t trial = 0;  ///< index into LiveFeed::trial_name()
  double t_s = 0.0;
  double cadence_rpm = 0.0;
  double reference_rpm = 0.0;
  double angle_rad = 0.0;
  double torque_Nm = 0.0;
  double resistance = 0.0;
  double power_W = 0.0;
  std::uint32_t channel_count = 0;
  std::array<double, kLiveMaxChannels> pulse_width_us{};
  int stop_code = 0;  ///< runtime::StopReason of the row's "stopped" column (0: running)
  /// Any channel pulses and the supervisor has not stopped.
  bool stimulation_on() const noexcept;
};

/// {"seq", "t_s", "trial", "stage", "cadence_rpm", "reference_rpm", "angle_rad", "torque_Nm",
///  "resistance", "power_W", "pulse_width_us": [...], "stimulation_on", "stop_reason"}:
/// NaN as null, stop_reason null while running.
nlohmann::json to_json(const LiveSample& s, const std::string& trial, const std::string& stage);

/// Where a recorder row's columns go in a LiveSample (by the channel names of
/// CadenceLoop::channel_names: t_s, cadence_rpm, reference_rpm, angle_rad, torque_Nm,
/// resistance, power_W, stopped, pw_ch<i>_us).
class LiveRowMap {
 public:
  LiveRowMap() = default;
  explicit LiveRowMap(const std::vector<std::string>& channels);
  LiveSample sample(std::span<const double> row, std::uint32_t trial) const noexcept;

 private:
  static constexpr int kAbsent = -1;
  int t_ = kAbsent, cadence_ = kAbsent, reference_ = kAbsent, angle_ = kAbsent, torque_ = kAbsent,
      resistance_ = kAbsent, power_ = kAbsent, stopped_ = kAbsent;
  std::array<int, kLiveMaxChannels> pw_{};
  std::uint32_t channel_count_ = 0;
};

class LiveFeed {
 public:
  /// ring_samples: the stream's buffer (1024: 51 s at 20 Hz of a stalled consumer).
  explicit LiveFeed(std::size_t ring_samples = 1024);
  LiveFeed(const LiveFeed&) = delete;
  LiveFeed& operator=(const LiveFeed&) = delete;

  // --- the loop's thread ---
  /// Numbers the sample and hands it over; never waits (a full ring drops and counts it).
  void publish(LiveSample sample) noexcept;

  // --- the session's thread, outside the loop ---
  /// A trial starts (a recorder was built); returns its index for the samples.
  std::uint32_t begin_trial(const std::string& name);
  void set_stage(const std::string& stage);

  // --- one consumer thread (the web server's pump) ---
  bool try_pop(LiveSample& out) noexcept { return ring_.try_pop(out); }
  /// The newest published sample (seq 0 before the first).
  LiveSample latest() noexcept { return latest_.read(); }

  // --- any thread ---
  std::string trial_name(std::uint32_t trial) const;
  std::string stage() const;
  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  /// Samples the stream lost to a full ring (/api/state still had them).
  std::uint64_t dropped() const noexcept { return ring_.dropped(); }

 private:
  base::SpscRing<LiveSample> ring_;
  base::LatestValue<LiveSample> latest_;
  std::atomic<std::uint64_t> published_{0};
  mutable std::mutex names_mutex_;  ///< never taken by publish()
  std::vector<std::string> trials_;
  std::string stage_;
};

/// The process-wide feed the recorders publish to (nullptr: none, the default). Install
/// before the session builds its recorders, uninstall after it returns.
void install_live_feed(LiveFeed* feed) noexcept;
LiveFeed* installed_live_feed() noexcept;

}  // namespace fesctl::runtime
