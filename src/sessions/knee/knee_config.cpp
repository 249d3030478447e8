#include "fesctl/sessions/knee/knee_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/config/toml_write_archive.hpp"
#include "fesctl/plants/knee_parameters.hpp"

namespace fesctl::sessions {

namespace {
[[noreturn]] void bad(const std::string& key, double value, const std::string& why) {
  throw std::invalid_argument(fmt::format("{} = {}: {}", key, value, why));
}

void check_steps(const std::string& key, const runtime::StepSchedule& s, double duration_s, double lo,
                 double hi) {
  for (std::size_t i = 0; i < s.steps().size(); ++i) {
    const runtime::Step& step = s.steps()[i];
    const std::string at = fmt::format("{}[{}]", key, i);
    if (step.t_s < 0.0 || step.t_s >= duration_s) bad(at + " time", step.t_s, "must be in [0, duration_s)");
    if (step.value < lo || step.value > hi)
      bad(at + " value", step.value, fmt::format("must be in [{}, {}]", lo, hi));
  }
}
}  // namespace

void KneeSessionConfig::validate() const {
  // every single-key bound is declared in Serialize; what follows relates several keys
  config::check_options(*this);
  (void)plants::knee_preset(knee);  // names the preset when unknown
  check_steps("tracking.steps", tracking.reference, tracking.duration_s, 0.0, 1.0);
  check_steps("disturbance.moment_steps", disturbance.external_moment_Nm, disturbance.duration_s, -50.0,
              50.0);
  if (low_extension.start_s + low_extension.judge_window_s >= low_extension.duration_s)
    bad("low_extension.duration_s", low_extension.duration_s, "must exceed start_s + judge_window_s");
  const double samples =
      prbs.duration_s / 0.1 * std::min(prbs.validation_fraction, 1.0 - prbs.validation_fraction);
  if (samples < 20)
    bad("prbs.validation_fraction", prbs.validation_fraction, "leaves fewer than 20 samples in a part");
}

KneeSessionConfig parse_knee_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  KneeSessionConfig c;
  config::TomlReader r(root, "", source_name);
  config::read_options(r, c);  // unknown keys, types and declared bounds, naming file:line and key
  c.validate();
  return c;
}

KneeSessionConfig load_knee_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_knee_config(text, path);
}

std::string format_knee_config(const KneeSessionConfig& config) { return config::write_toml(config); }

nlohmann::json knee_config_to_json(const KneeSessionConfig& config) {
  return config::options_to_json(config);
}

std::string knee_config_keys_markdown() {
  return config::markdown_table(config::option_rows<KneeSessionConfig>());
}

}  // namespace fesctl::sessions
