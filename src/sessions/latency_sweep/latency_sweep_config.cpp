#include "fesctl/sessions/latency_sweep/latency_sweep_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

std::vector<double> LatencySweepConfig::latencies_ms() const {
  std::vector<double> out;
  const int n = static_cast<int>(std::floor((latency_stop_ms - latency_start_ms) / latency_step_ms + 1e-9));
  for (int k = 0; k <= n; ++k) out.push_back(latency_start_ms + k * latency_step_ms);
  return out;
}

void LatencySweepConfig::validate() const {
  config::check_options(*this);
  if (latency_stop_ms < latency_start_ms)
    throw std::invalid_argument(
        fmt::format("latency_stop_ms = {}: below latency_start_ms = {}", latency_stop_ms, latency_start_ms));
  if (pulse_width_us > max_pulse_width_us)
    throw std::invalid_argument(fmt::format("pulse_width_us = {}: above max_pulse_width_us = {}",
                                            pulse_width_us, max_pulse_width_us));
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const ChannelSetting& c = channels[i];
    const std::string key = fmt::format("channel[{}]", i + 1);
    (void)stim::muscle_group_named(c.muscle);  // throws naming a misspelt muscle
    if (c.start_deg == c.stop_deg)
      throw std::invalid_argument(
          fmt::format("{}.stop_deg = {}: equals start_deg (empty interval)", key, c.stop_deg));
    if (c.current_mA > max_current_mA)
      throw std::invalid_argument(
          fmt::format("{}.current_mA = {}: above max_current_mA = {}", key, c.current_mA, max_current_mA));
  }
  isotonic().validate();  // what the cycling rig checks besides (muscles used twice, safety ranges)
}

IsotonicConfig LatencySweepConfig::isotonic() const {
  IsotonicConfig c;
  c.subject = subject;
  c.seed = seed;
  c.initial_cadence_rpm = initial_cadence_rpm;
  c.stimulation.frequency_Hz = frequency_Hz;
  c.stimulation.channels = channels;
  c.safety.max_current_mA = max_current_mA;
  c.safety.max_pulse_width_us = max_pulse_width_us;
  c.prbs.mean_us = max_pulse_width_us / 2;  // no PRBS here; kept valid for IsotonicConfig::validate
  c.prbs.amplitude_us = c.prbs.mean_us / 2;
  return c;
}

LatencySweepConfig parse_latency_sweep_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  LatencySweepConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  if (c.subject.empty())
    throw std::invalid_argument(source_name + ": subject is required (S1, S2 with --devices sim)");
  c.validate();
  return c;
}

LatencySweepConfig load_latency_sweep_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_latency_sweep_config(text, path);
}

nlohmann::json latency_sweep_config_to_json(const LatencySweepConfig& config) {
  return config::options_to_json(config);
}

std::string latency_sweep_config_keys_markdown() {
  return config::markdown_table(config::option_rows<LatencySweepConfig>());
}

}  // namespace fesctl::sessions
