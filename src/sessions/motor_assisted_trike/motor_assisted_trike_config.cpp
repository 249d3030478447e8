#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_config.hpp"

#include <cmath>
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

void MotorAssistedTrikeConfig::validate() const {
  if (subject.empty()) throw std::invalid_argument("subject is missing (e.g. subject = \"S1\")");
  config::check_options(*this);
  if (cadence_rpm >= max_cadence_rpm)
    input_error("cadence_rpm", cadence_rpm, "must be below max_cadence_rpm");
  if (power.threshold_us >= max_pulse_width_us)
    input_error("power.threshold_us", power.threshold_us, "must be below max_pulse_width_us");
  if (power.levels_W.size() != power.step_times_s.size())
    throw std::invalid_argument(
        fmt::format("power.levels_W has {} entries, power.step_times_s {}: one level per step",
                    power.levels_W.size(), power.step_times_s.size()));
  double last = 0.0;
  for (std::size_t i = 0; i < power.step_times_s.size(); ++i) {
    const double t = power.step_times_s[i];
    if (!std::isfinite(t) || t <= last || t >= power.duration_s)
      input_error(fmt::format("power.step_times_s[{}]", i), t,
                  "must increase strictly, above 0 and below power.duration_s");
    last = t;
    if (!(power.levels_W[i] >= 0.0 && power.levels_W[i] <= 100.0))
      input_error(fmt::format("power.levels_W[{}]", i), power.levels_W[i], "must be in [0, 100] W");
  }
  if (power.load_step_s >= power.duration_s)
    input_error("power.load_step_s", power.load_step_s, "must be below power.duration_s");
  if (power.initial_gain_Nm_per_us <= power.min_gain_Nm_per_us)
    input_error("power.initial_gain_Nm_per_us", power.initial_gain_Nm_per_us,
                "must be above power.min_gain_Nm_per_us");
  if (power.max_covariance < power.initial_covariance)
    input_error("power.max_covariance", power.max_covariance, "must be at least power.initial_covariance");
  if (throttle.run && throttle.pulse_width_us.empty())
    throw std::invalid_argument("throttle.pulse_width_us is empty (e.g. [200, 300, 250])");
  for (std::size_t i = 0; i < throttle.pulse_width_us.size(); ++i) {
    const double u = throttle.pulse_width_us[i];
    if (!(u >= 0.0 && u <= max_pulse_width_us))
      input_error(fmt::format("throttle.pulse_width_us[{}]", i), u, "must be in [0, max_pulse_width_us]");
  }
}

runtime::StepSchedule MotorAssistedTrikeConfig::power_reference() const {
  std::vector<runtime::Step> steps;
  for (std::size_t i = 0; i < power.step_times_s.size(); ++i)
    steps.push_back({power.step_times_s[i], power.levels_W[i]});
  return runtime::StepSchedule(0.0, std::move(steps));
}

runtime::StepSchedule MotorAssistedTrikeConfig::throttle_schedule() const {
  std::vector<runtime::Step> steps;
  const double part = throttle.duration_s / static_cast<double>(throttle.pulse_width_us.size());
  for (std::size_t i = 1; i < throttle.pulse_width_us.size(); ++i)
    steps.push_back({part * static_cast<double>(i), throttle.pulse_width_us[i]});
  return runtime::StepSchedule(throttle.pulse_width_us.empty() ? 0.0 : throttle.pulse_width_us.front(),
                               std::move(steps));
}

runtime::StepSchedule MotorAssistedTrikeConfig::resistance_factor() const {
  std::vector<runtime::Step> steps;
  if (power.load_step_s > 0.0) steps.push_back({power.load_step_s, power.load_factor});
  return runtime::StepSchedule(1.0, std::move(steps));
}

MotorAssistedTrikeConfig parse_motor_assisted_trike_config(const std::string& toml_text,
                                                           const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  MotorAssistedTrikeConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source_name, e.what()));
  }
  return c;
}

MotorAssistedTrikeConfig load_motor_assisted_trike_config(const std::string& path) {
  return parse_motor_assisted_trike_config(config::toml_file_text(path), path);
}

std::string motor_assisted_trike_config_keys_markdown() {
  return config::markdown_table(config::option_rows<MotorAssistedTrikeConfig>());
}

nlohmann::json motor_assisted_trike_config_to_json(const MotorAssistedTrikeConfig& config) {
  return config::options_to_json(config);
}

}  // namespace fesctl::sessions
