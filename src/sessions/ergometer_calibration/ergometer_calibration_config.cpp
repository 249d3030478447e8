#include "fesctl/sessions/ergometer_calibration/ergometer_calibration_config.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"

namespace fesctl::sessions {

namespace {

std::vector<int> levels(const std::vector<double>& values, const char* key) {
  std::vector<int> out;
  for (const double v : values) {
    if (v != std::floor(v))
      throw std::invalid_argument(fmt::format("{} contains {}: levels are integers", key, v));
    out.push_back(static_cast<int>(v));
  }
  return out;
}

}  // namespace

simulation::ErgometerCalibrationOptions ErgometerCalibrationConfig::options() const {
  simulation::ErgometerCalibrationOptions o;
  o.weight_kg = weight_kg;
  o.cadences_rpm = cadences_rpm;
  o.settle_s = settle_s;
  o.record_s = record_s;
  o.lower_steps = levels(lower_steps, "lower_steps");
  o.upper_steps = levels(upper_steps, "upper_steps");
  o.step_hold_s = step_hold_s;
  o.step_average_s = step_average_s;
  o.pedalling_rpm = pedalling_rpm;
  o.device.truth = truth;
  return o;
}

void ErgometerCalibrationConfig::validate() const {
  config::check_options(*this);
  options().validate();  // relations between keys (signs of the speeds, hold > average, ...)
}

ErgometerCalibrationConfig parse_ergometer_calibration_config(const std::string& toml_text,
                                                              const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  ErgometerCalibrationConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);  // unknown keys, types and declared bounds, naming file:line and key
  c.validate();
  return c;
}

ErgometerCalibrationConfig load_ergometer_calibration_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_ergometer_calibration_config(text, path);
}

nlohmann::json ergometer_calibration_config_to_json(const ErgometerCalibrationConfig& config) {
  return config::options_to_json(config);
}

std::string ergometer_calibration_config_keys_markdown() {
  return config::markdown_table(config::option_rows<ErgometerCalibrationConfig>());
}

}  // namespace fesctl::sessions
