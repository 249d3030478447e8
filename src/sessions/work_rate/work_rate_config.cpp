#include "fesctl/sessions/work_rate/work_rate_config.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "fesctl/base/checks.hpp"
#include "fesctl/config/check_options.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"

namespace fesctl::sessions {

void WorkRateConfig::validate() const {
  if (subject.empty()) throw std::invalid_argument("subject is missing (e.g. subject = \"S1\")");
  config::check_options(*this);
  if (test_p.settle_s >= 0.5 * test_p.duration_s)
    input_error("test_p.settle_s", test_p.settle_s, "must be below half of test_p.duration_s");
  if (test_t.max_us < test_t.start_us + 2.0 * test_t.step_us)
    input_error("test_t.max_us", test_t.max_us, "must leave at least three steps above test_t.start_us");
  if (test_t.max_us > loop.max_pulse_width_us)
    input_error("test_t.max_us", test_t.max_us, "must be at most loop.max_pulse_width_us");
  double last = 0.0;
  for (std::size_t i = 0; i < test_wrt.step_times_s.size(); ++i) {
    const double t = test_wrt.step_times_s[i];
    if (!std::isfinite(t) || t <= last || t >= test_wrt.duration_s)
      input_error(fmt::format("test_wrt.step_times_s[{}]", i), t,
                  "must increase strictly, above 0 and below test_wrt.duration_s");
    last = t;
  }
  if (test_wrt.forgetting_factors.empty())
    throw std::invalid_argument("test_wrt.forgetting_factors is empty (e.g. [0.95, 0.98])");
  for (std::size_t i = 0; i < test_wrt.forgetting_factors.size(); ++i) {
    const double l = test_wrt.forgetting_factors[i];
    if (!(l > 0.5 && l <= 1.0))
      input_error(fmt::format("test_wrt.forgetting_factors[{}]", i), l, "must be in (0.5, 1]");
  }
  if (test_wrt.initial_gain_Nm_per_us <= test_wrt.min_gain_Nm_per_us)
    input_error("test_wrt.initial_gain_Nm_per_us", test_wrt.initial_gain_Nm_per_us,
                "must be above test_wrt.min_gain_Nm_per_us");
  if (test_wrt.max_covariance < test_wrt.initial_covariance)
    input_error("test_wrt.max_covariance", test_wrt.max_covariance,
                "must be at least test_wrt.initial_covariance");
  if (isotonic.base_cadence_rpm >= cadence_rpm)
    input_error("isotonic.base_cadence_rpm", isotonic.base_cadence_rpm, "must be below cadence_rpm");
  if (isotonic.initial_pulse_width_us > loop.max_pulse_width_us)
    input_error("isotonic.initial_pulse_width_us", isotonic.initial_pulse_width_us,
                "must be at most loop.max_pulse_width_us");
  if (cadence_rpm >= loop.max_cadence_rpm)
    input_error("cadence_rpm", cadence_rpm, "must be below loop.max_cadence_rpm");
}

std::string WorkRateConfig::motor_design_path() const {
  const std::filesystem::path p(motor_design_file);
  return p.is_absolute() ? p.string() : (std::filesystem::path(source_dir) / p).string();
}

std::string WorkRateConfig::cadence_design_path() const {
  const std::filesystem::path p(isotonic.cadence_design_file);
  return p.is_absolute() ? p.string() : (std::filesystem::path(source_dir) / p).string();
}

runtime::StepSchedule WorkRateConfig::work_rate_reference() const {
  std::vector<runtime::Step> steps;
  bool high = false;
  for (double t : test_wrt.step_times_s) {
    high = !high;
    steps.push_back({t, high ? test_wrt.work_rate_W : 0.0});
  }
  return runtime::StepSchedule(0.0, std::move(steps));
}

WorkRateConfig parse_work_rate_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  WorkRateConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source_name, e.what()));
  }
  return c;
}

WorkRateConfig load_work_rate_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  WorkRateConfig c = parse_work_rate_config(text, path);
  c.source_dir = std::filesystem::path(path).parent_path().string();
  if (c.source_dir.empty()) c.source_dir = ".";
  return c;
}

nlohmann::json work_rate_config_to_json(const WorkRateConfig& config) {
  return config::options_to_json(config);
}

}  // namespace fesctl::sessions
