#include "fesctl/runtime/live_feed.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "fesctl/runtime/stop_reason.hpp"

namespace fesctl::runtime {

namespace {

std::atomic<LiveFeed*> g_live_feed{nullptr};

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

bool LiveSample::stimulation_on() const noexcept {
  if (stop_code != 0) return false;
  for (std::uint32_t ch = 0; ch < channel_count; ++ch) {
    if (pulse_width_us[ch] > 0.0) return true;
  }
  return false;
}

nlohmann::json to_json(const LiveSample& s, const std::string& trial, const std::string& stage) {
  nlohmann::json pw = nlohmann::json::array();
  for (std::uint32_t ch = 0; ch < s.channel_count; ++ch) pw.push_back(number_or_null(s.pulse_width_us[ch]));
  nlohmann::json stop = nullptr;
  if (s.stop_code != 0) stop = std::string(to_string(static_cast<StopReason>(s.stop_code)));
  return {{"seq", s.seq},
          {"t_s", number_or_null(s.t_s)},
          {"trial", trial},
          {"stage", stage},
          {"cadence_rpm", number_or_null(s.cadence_rpm)},
          {"reference_rpm", number_or_null(s.reference_rpm)},
          {"angle_rad", number_or_null(s.angle_rad)},
          {"torque_Nm", number_or_null(s.torque_Nm)},
          {"resistance", number_or_null(s.resistance)},
          {"power_W", number_or_null(s.power_W)},
          {"pulse_width_us", pw},
          {"stimulation_on", s.stimulation_on()},
          {"stop_reason", stop}};
}

LiveRowMap::LiveRowMap(const std::vector<std::string>& channels) {
  pw_.fill(kAbsent);
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const std::string& c = channels[i];
    const int idx = static_cast<int>(i);
    if (c == "t_s") t_ = idx;
    if (c == "cadence_rpm") cadence_ = idx;
    if (c == "reference_rpm") reference_ = idx;
    if (c == "angle_rad") angle_ = idx;
    if (c == "torque_Nm") torque_ = idx;
    if (c == "resistance") resistance_ = idx;
    if (c == "power_W") power_ = idx;
    if (c == "stopped") stopped_ = idx;
    for (std::size_t ch = 0; ch < kLiveMaxChannels; ++ch) {
      if (c == fmt::format("pw_ch{}_us", ch)) {
        pw_[ch] = idx;
        channel_count_ = std::max<std::uint32_t>(channel_count_, static_cast<std::uint32_t>(ch + 1));
      }
    }
  }
}

LiveSample LiveRowMap::sample(std::span<const double> row, std::uint32_t trial) const noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const auto at = [&](int idx) {
    return idx >= 0 && static_cast<std::size_t>(idx) < row.size() ? row[static_cast<std::size_t>(idx)] : kNaN;
  };
  LiveSample s;
  s.trial = trial;
  s.t_s = at(t_);
  s.cadence_rpm = at(cadence_);
  s.reference_rpm = at(reference_);
  s.angle_rad = at(angle_);
  s.torque_Nm = at(torque_);
  s.resistance = at(resistance_);
  s.power_W = at(power_);
  s.channel_count = channel_count_;
  for (std::uint32_t ch = 0; ch < channel_count_; ++ch) s.pulse_width_us[ch] = at(pw_[ch]);
  const double stopped = at(stopped_);
  s.stop_code = std::isfinite(stopped) ? static_cast<int>(stopped) : 0;
  return s;
}

LiveFeed::LiveFeed(std::size_t ring_samples) : ring_(ring_samples) {}

void LiveFeed::publish(LiveSample sample) noexcept {
  sample.seq = published_.fetch_add(1, std::memory_order_relaxed) + 1;
  latest_.write(sample);
  ring_.try_push(sample);  // full: counted by the ring (dropped())
}

std::uint32_t LiveFeed::begin_trial(const std::string& name) {
  const std::lock_guard lock(names_mutex_);
  trials_.push_back(name);
  return static_cast<std::uint32_t>(trials_.size() - 1);
}

void LiveFeed::set_stage(const std::string& stage) {
  const std::lock_guard lock(names_mutex_);
  stage_ = stage;
}

std::string LiveFeed::trial_name(std::uint32_t trial) const {
  const std::lock_guard lock(names_mutex_);
  return trial < trials_.size() ? trials_[trial] : std::string();
}

std::string LiveFeed::stage() const {
  const std::lock_guard lock(names_mutex_);
  return stage_;
}

void install_live_feed(LiveFeed* feed) noexcept { g_live_feed.store(feed); }
LiveFeed* installed_live_feed() noexcept { return g_live_feed.load(); }

}  // namespace fesctl::runtime
