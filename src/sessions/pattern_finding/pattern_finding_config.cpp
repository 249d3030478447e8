#include "fesctl/sessions/pattern_finding/pattern_finding_config.hpp"

#include <set>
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

void PatternFindingConfig::validate() const {
  config::check_options(*this);
  if (average_s > stimulation_s)
    throw std::invalid_argument(
        fmt::format("average_s = {}: at most stimulation_s = {}", average_s, stimulation_s));
  if (pulse_width_us > max_pulse_width_us)
    throw std::invalid_argument(fmt::format("pulse_width_us = {}: above max_pulse_width_us = {}",
                                            pulse_width_us, max_pulse_width_us));
  geometry.validate();
  std::set<int> used_channels;
  std::set<std::string> used_muscles;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const PatternFindingChannel& c = channels[i];
    const std::string key = fmt::format("channel[{}]", i + 1);
    (void)stim::muscle_group_named(c.muscle);  // throws naming a misspelt muscle
    (void)stim::side_named(c.muscle);
    if (c.current_mA > max_current_mA)
      throw std::invalid_argument(
          fmt::format("{}.current_mA = {}: above max_current_mA = {}", key, c.current_mA, max_current_mA));
    if (!used_channels.insert(c.channel).second)
      throw std::invalid_argument(fmt::format("{}.channel = {}: used twice", key, c.channel));
    if (!used_muscles.insert(c.muscle).second)
      throw std::invalid_argument(fmt::format("{}.muscle = '{}': measured twice", key, c.muscle));
  }
}

PatternFindingConfig parse_pattern_finding_config(const std::string& toml_text,
                                                  const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  PatternFindingConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  if (c.subject.empty())
    throw std::invalid_argument(source_name + ": subject is required (S1, S2 with --devices sim)");
  c.validate();
  return c;
}

PatternFindingConfig load_pattern_finding_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_pattern_finding_config(text, path);
}

nlohmann::json pattern_finding_config_to_json(const PatternFindingConfig& config) {
  return config::options_to_json(config);
}

std::string pattern_finding_config_keys_markdown() {
  return config::markdown_table(config::option_rows<PatternFindingConfig>());
}

std::vector<devices::StimulationLimit> pattern_finding_limits(const PatternFindingConfig& config) {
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
