#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::sessions {

using config::TomlReader;

namespace {
[[noreturn]] void bad(const std::string& key, double value, const std::string& why) {
  throw std::invalid_argument(fmt::format("{} = {}: {}", key, value, why));
}
}  // namespace

void DropFootConfig::validate() const {
  // every single-key bound is declared in Serialize; what follows relates several keys
  config::check_options(*this);
  if (swing.stance_jitter_s > swing.stance_s)
    bad("swing.stance_jitter_s", swing.stance_jitter_s, "must be in [0, stance_s]");
  foot.validate();
  geometry.validate();
  reference.validate();
  const auto& id = identification;
  if (id.level_min > id.level_max)
    bad("identification.level_max", id.level_max, "need 0 <= level_min <= level_max <= 1");
  if (id.method != "oe" && id.method != "arx")
    throw std::invalid_argument("identification.method = \"" + id.method + "\": must be oe or arx");
  if (id.nk_max < id.nk_min)
    bad("identification.nk_max", id.nk_max, "need 0 <= nk_min <= nk_max <= 40");
  const auto& l = learning;
  if (l.learning_matrix != "diagonal" && l.learning_matrix != "inversion" &&
      l.learning_matrix != "model_inverse")
    throw std::invalid_argument("learning.learning_matrix = \"" + l.learning_matrix +
                                "\": must be diagonal, inversion or model_inverse");
  if (l.q_filter != "butterworth" && l.q_filter != "identity")
    throw std::invalid_argument("learning.q_filter = \"" + l.q_filter + "\": must be butterworth or identity");
  if (l.q_edge != "truncated" && l.q_edge != "row_normalised")
    throw std::invalid_argument("learning.q_edge = \"" + l.q_edge + "\": must be truncated or row_normalised");
  if (l.q_cutoff_hz >= 0.5 / foot.Ts_s)
    bad("learning.q_cutoff_hz", l.q_cutoff_hz, "must be in (0, Nyquist)");
  if (!(calibration.pulse_width_max_us > calibration.pulse_width_min_us))
    bad("calibration.pulse_width_max_us", calibration.pulse_width_max_us,
        "must be above calibration.pulse_width_min_us");
}

DropFootConfig parse_drop_foot_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  DropFootConfig c;
  TomlReader r(root, "", source_name);
  config::read_options(r, c);  // unknown keys, types and declared bounds, naming file:line and key
  c.foot.seed = static_cast<unsigned>(c.seed);
  c.validate();
  return c;
}

DropFootConfig load_drop_foot_config(const std::string& path) {
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_drop_foot_config(text, path);
}

std::string format_drop_foot_config(const DropFootConfig& config) { return config::write_toml(config); }

nlohmann::json drop_foot_config_to_json(const DropFootConfig& config) { return config::options_to_json(config); }

std::string drop_foot_config_keys_markdown() { return config::markdown_table(config::option_rows<DropFootConfig>()); }

}  // namespace fesctl::sessions
