#include "fesctl/sessions/motor_cadence/motor_cadence_config.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "fesctl/base/checks.hpp"
#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"

namespace fesctl::sessions {

void MotorCadenceConfig::validate() const {
  if (subject.empty()) throw std::invalid_argument("subject is missing (e.g. subject = \"S1\")");
  config::check_options(*this);
  if (prbs.mean_percent - prbs.amplitude_percent < -100.0 ||
      prbs.mean_percent + prbs.amplitude_percent > 100.0) {
    input_error("prbs.mean_percent", prbs.mean_percent, "mean +- amplitude must stay within [-100, 100] %");
  }
  if (prbs.hold_samples * 4 > prbs.samples)
    input_error("prbs.hold_samples", prbs.hold_samples, "must be at most samples / 4");
  if (prbs.trim_start_s >= 0.5 * prbs.samples * controller_Ts_s()) {
    input_error("prbs.trim_start_s", prbs.trim_start_s, "must be below half of Test PRBS");
  }
  const MotorTestC& c = test_c;
  if (c.repetitive_on_s < c.stimulation_start_s + c.window_s) {
    input_error("test_c.repetitive_on_s", c.repetitive_on_s,
                "must be at least test_c.stimulation_start_s + test_c.window_s");
  }
  if (c.raise_at_s < c.repetitive_on_s + c.window_s) {
    input_error("test_c.raise_at_s", c.raise_at_s,
                "must be at least test_c.repetitive_on_s + test_c.window_s");
  }
  if (c.raise_at_s + c.window_s > c.duration_s) {
    input_error("test_c.raise_at_s", c.raise_at_s,
                "must be at least test_c.window_s before test_c.duration_s");
  }
  for (const auto& [key, pw] : {std::pair{"test_c.pulse_width_us", c.pulse_width_us},
                                std::pair{"test_c.raised_pulse_width_us", c.raised_pulse_width_us}}) {
    if (pw > loop.max_pulse_width_us)
      input_error(key, pw,
                  fmt::format("must be at most loop.max_pulse_width_us = {}", loop.max_pulse_width_us));
  }
  if (c.reference_rpm >= loop.max_cadence_rpm)
    input_error("test_c.reference_rpm", c.reference_rpm, "must be below loop.max_cadence_rpm");
  const MotorTestD& d = test_d;
  if (d.duration_s > 0.0) {
    if (d.change_at_s < c.stimulation_start_s + c.window_s)
      input_error("test_d.change_at_s", d.change_at_s,
                  "must be at least test_c.stimulation_start_s + test_c.window_s");
    if (d.change_at_s + c.window_s > d.duration_s)
      input_error("test_d.change_at_s", d.change_at_s,
                  "must be at least test_c.window_s before test_d.duration_s");
    if (d.changed_reference_rpm >= loop.max_cadence_rpm)
      input_error("test_d.changed_reference_rpm", d.changed_reference_rpm,
                  "must be below loop.max_cadence_rpm");
    if (d.lowest_reference_rpm > std::min(c.reference_rpm, d.changed_reference_rpm))
      input_error("test_d.lowest_reference_rpm", d.lowest_reference_rpm,
                  "must be at most test_c.reference_rpm and test_d.changed_reference_rpm");
  }
}

std::string MotorCadenceConfig::design_path() const {
  const std::filesystem::path p(design_file);
  return p.is_absolute() ? p.string() : (std::filesystem::path(source_dir) / p).string();
}

MotorCadenceConfig parse_motor_cadence_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  MotorCadenceConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source_name, e.what()));
  }
  return c;
}

MotorCadenceConfig load_motor_cadence_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  MotorCadenceConfig c = parse_motor_cadence_config(text, path);
  c.source_dir = std::filesystem::path(path).parent_path().string();
  if (c.source_dir.empty()) c.source_dir = ".";
  return c;
}

nlohmann::json motor_cadence_config_to_json(const MotorCadenceConfig& config) {
  return config::options_to_json(config);
}

std::string motor_cadence_config_keys_markdown() {
  return config::markdown_table(config::option_rows<MotorCadenceConfig>());
}

}  // namespace fesctl::sessions
