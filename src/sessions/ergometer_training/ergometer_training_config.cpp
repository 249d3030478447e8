#include "fesctl/sessions/ergometer_training/ergometer_training_config.hpp"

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

namespace {

template <class Config>
Config parse(const std::string& text, const std::string& source) {
  const toml::table root = config::parse_toml_text(text, source);
  Config c;
  config::TomlReader r(root, "", source);
  config::read_options(r, c);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source, e.what()));
  }
  return c;
}

std::string read_file(const std::string& path) {
  return config::toml_file_text(path);  // refuses a directory, /dev/null
}

}  // namespace

void IsokineticConfig::validate() const {
  if (subject.empty()) throw std::invalid_argument("subject is missing (e.g. subject = \"S1\")");
  config::check_options(*this);
  if (duration_s < passive_s + settle_s + 1.0)
    input_error("duration_s", duration_s, "must exceed passive_s + settle_s by at least 1 s");
  if (pulse_width_us > loop.max_pulse_width_us)
    input_error("pulse_width_us", pulse_width_us, "must be at most loop.max_pulse_width_us");
  if (cadence_rpm >= loop.max_cadence_rpm)
    input_error("cadence_rpm", cadence_rpm, "must be below loop.max_cadence_rpm");
}

void IsotonicErgometerConfig::validate() const {
  if (subject.empty()) throw std::invalid_argument("subject is missing (e.g. subject = \"S1\")");
  config::check_options(*this);
  if (pulse_width_us > loop.max_pulse_width_us)
    input_error("pulse_width_us", pulse_width_us, "must be at most loop.max_pulse_width_us");
  double last = 0.0;
  for (std::size_t i = 0; i < resisting_moment_Nm.steps().size(); ++i) {
    const runtime::Step& s = resisting_moment_Nm.steps()[i];
    const std::string key = fmt::format("resisting_moment_steps[{}]", i);
    if (s.t_s <= last || s.t_s >= duration_s)
      input_error(key + " time", s.t_s, "must increase and lie in (0, duration_s)");
    if (s.value < -20.0 || s.value > 20.0) input_error(key + " moment", s.value, "must be in [-20, 20] N m");
    last = s.t_s;
  }
}

IsokineticConfig parse_isokinetic_config(const std::string& text, const std::string& source) {
  return parse<IsokineticConfig>(text, source);
}
IsotonicErgometerConfig parse_isotonic_ergometer_config(const std::string& text, const std::string& source) {
  return parse<IsotonicErgometerConfig>(text, source);
}
IsokineticConfig load_isokinetic_config(const std::string& path) {
  return parse_isokinetic_config(read_file(path), path);
}
IsotonicErgometerConfig load_isotonic_ergometer_config(const std::string& path) {
  return parse_isotonic_ergometer_config(read_file(path), path);
}
nlohmann::json isokinetic_config_to_json(const IsokineticConfig& c) { return config::options_to_json(c); }
nlohmann::json isotonic_ergometer_config_to_json(const IsotonicErgometerConfig& c) {
  return config::options_to_json(c);
}
std::string isokinetic_config_keys_markdown() {
  return config::markdown_table(config::option_rows<IsokineticConfig>());
}
std::string isotonic_ergometer_config_keys_markdown() {
  return config::markdown_table(config::option_rows<IsotonicErgometerConfig>());
}

}  // namespace fesctl::sessions
