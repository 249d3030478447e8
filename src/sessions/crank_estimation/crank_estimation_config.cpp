#include "fesctl/sessions/crank_estimation/crank_estimation_config.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"

namespace fesctl::sessions {

simulation::CrankEstimationOptions CrankEstimationConfig::options() const {
  simulation::CrankEstimationOptions o;
  o.subject = subject;
  o.seed = seed;
  o.test_duration_s = test_duration_s;
  o.angle_threshold_deg = angle_threshold_deg;
  o.lut_bins = lut_bins;
  o.k_omega_random_walk_variance = k_omega_random_walk_variance;
  o.passive_duration_s = passive_duration_s;
  o.active_duration_s = active_duration_s;
  for (std::size_t i = 0; i < 3 && i < test_b_pulse_widths_us.size(); ++i)
    o.test_b_pulse_widths_us[i] = test_b_pulse_widths_us[i];
  return o;
}

void CrankEstimationConfig::validate() const {
  config::check_options(*this);
  if (test_b_pulse_widths_us.size() != 3)
    throw std::invalid_argument("test_b_pulse_widths_us has " +
                                std::to_string(test_b_pulse_widths_us.size()) +
                                " values: Test B needs exactly 3 levels");
  (void)plants::subject_preset(subject);  // throws naming an unknown subject
}

CrankEstimationConfig parse_crank_estimation_config(const std::string& toml_text,
                                                    const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  CrankEstimationConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);
  c.validate();
  return c;
}

CrankEstimationConfig load_crank_estimation_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_crank_estimation_config(text, path);
}

nlohmann::json crank_estimation_config_to_json(const CrankEstimationConfig& config) {
  return config::options_to_json(config);
}

std::string crank_estimation_config_keys_markdown() {
  return config::markdown_table(config::option_rows<CrankEstimationConfig>());
}

}  // namespace fesctl::sessions
