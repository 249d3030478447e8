#include "fesctl/sessions/strength_training/strength_training_config.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"

namespace fesctl::sessions {

double StrengthTrainingConfig::bout_s() const {
  return 60.0 * (bout_min > 0.0 ? bout_min : regime_for_week(week).bout_min);
}

std::vector<StrengthChannel> StrengthTrainingConfig::programme_channels() const {
  std::vector<StrengthChannel> out;
  for (const StrengthTrainingChannel& c : channels) {
    out.push_back({c.muscle, stim::muscle_group_named(c.muscle), c.channel, c.current_mA, pulse_width_us});
  }
  return out;
}

void StrengthTrainingConfig::validate() const {
  config::check_options(*this);
  (void)regime_for_week(week);
  if (pulse_width_us > max_pulse_width_us)
    throw std::invalid_argument(fmt::format("pulse_width_us = {}: above max_pulse_width_us = {}",
                                            pulse_width_us, max_pulse_width_us));
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i].current_mA > max_current_mA)
      throw std::invalid_argument(fmt::format("channel[{}].current_mA = {}: above max_current_mA = {}", i + 1,
                                              channels[i].current_mA, max_current_mA));
  }
  StrengthProgramme(timing, programme_channels());  // the groups, channel indices, timing
}

StrengthTrainingConfig parse_strength_training_config(const std::string& toml_text,
                                                      const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  StrengthTrainingConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  if (c.subject.empty())
    throw std::invalid_argument(source_name + ": subject is required (S1, S2 with --devices sim)");
  c.validate();
  return c;
}

StrengthTrainingConfig load_strength_training_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_strength_training_config(text, path);
}

nlohmann::json strength_training_config_to_json(const StrengthTrainingConfig& config) {
  return config::options_to_json(config);
}

std::string strength_training_config_keys_markdown() {
  return config::markdown_table(config::option_rows<StrengthTrainingConfig>());
}

std::vector<devices::StimulationLimit> strength_training_limits(const StrengthTrainingConfig& config) {
  using Q = devices::StimulationLimit::Quantity;
  std::vector<devices::StimulationLimit> limits{
      {"max_current_mA", config.max_current_mA, Q::current_mA},
      {"pulse_width_us", config.pulse_width_us, Q::pulse_width_us},
      {"frequency_Hz", config.frequency_Hz, Q::frequency_Hz},
      {"channel (entries)", static_cast<double>(config.channels.size()), Q::channel_count}};
  for (std::size_t i = 0; i < config.channels.size(); ++i) {
    limits.push_back(
        {fmt::format("channel[{}].current_mA", i + 1), config.channels[i].current_mA, Q::current_mA});
  }
  return limits;
}

}  // namespace fesctl::sessions
