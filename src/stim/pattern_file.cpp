#include "fesctl/stim/pattern_file.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::stim {

bool muscle_from_name(const std::string& name, MuscleGroup& group, Side& side) {
  bool has_side = false;
  if (name.find("right") != std::string::npos) {
    side = Side::right;
    has_side = true;
  } else if (name.find("left") != std::string::npos) {
    side = Side::left;
    has_side = true;
  }
  bool has_group = true;
  if (name.find("quadriceps") != std::string::npos) {
    group = MuscleGroup::quadriceps;
  } else if (name.find("hamstring") != std::string::npos) {
    group = MuscleGroup::hamstrings;
  } else if (name.find("gluteus") != std::string::npos) {
    group = MuscleGroup::gluteus;
  } else {
    has_group = false;
  }
  return has_side && has_group;
}

PatternSettings read_pattern(config::TomlReader& r) {
  PatternSettings p;
  config::read_options(r, p);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string table = r.path().empty() ? "" : " [" + r.path() + "]";
    throw std::invalid_argument(r.source() + table + ": " + e.what());
  }
  return p;
}

PatternSettings parse_pattern(const std::string& toml_text, const std::string& source) {
  const toml::table root = config::parse_toml_text(toml_text, source);
  config::TomlReader r(root, "", source);
  return read_pattern(r);
}

PatternSettings load_pattern_file(const std::string& path) {
  const toml::table root = config::parse_toml_file(path);
  config::TomlReader r(root, "", path);
  return read_pattern(r);
}

std::string format_pattern(const PatternSettings& p, const std::string& table_path) {
  return config::write_toml(p, table_path);
}

nlohmann::json pattern_to_json(const PatternSettings& p) { return config::options_to_json(p); }

std::string pattern_file_keys_markdown() { return config::markdown_table(config::option_rows<PatternSettings>()); }

}  // namespace fesctl::stim
