#include "fesctl/plants/subject_file.hpp"

#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::plants {
namespace {

VirtualSubject read_subject(const toml::table& root, const std::string& source) {
  VirtualSubject s;
  config::TomlReader r(root, "", source);
  config::read_options(r, s);
  try {
    s.cyclist.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  if (r.has("pattern")) {
    // Session files refuse start == stop and two channels for one muscle; so do subjects.
    try {
      s.pattern.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + " [pattern]: " + e.what());
    }
  }
  // Every key has a default, so an empty file (or one holding only comments) would silently
  // be a full default subject: a subject file states what it defines, at least its name.
  if (!r.has("name")) {
    throw std::invalid_argument(
        source + (root.empty() ? ": the file defines nothing" : ": name is missing") +
        ": a subject file states which subject it defines (name = \"...\", then the "
        "keys that differ from the defaults; `fesctl simulate subject S1` prints a full one)");
  }
  return s;
}

}  // namespace

VirtualSubject parse_subject(const std::string& toml_text, const std::string& source) {
  return read_subject(config::parse_toml_text(toml_text, source), source);
}

VirtualSubject load_subject_file(const std::string& path) {
  return read_subject(config::parse_toml_file(path), path);
}

VirtualSubject load_subject(const std::string& name_or_path) {
  for (const std::string& preset : cyclist_preset_names()) {
    if (name_or_path == preset) return subject_preset(preset);
  }
  if (!std::filesystem::exists(name_or_path)) {
    throw std::invalid_argument("subject '" + name_or_path + "' is neither a preset (S1, S2) nor a file");
  }
  return load_subject_file(name_or_path);
}

std::string format_subject(const VirtualSubject& s) {
  return "# Virtual FES cyclist (rider + trike + cycle trainer); see docs/cycling-model.md.\n" + config::write_toml(s);
}

nlohmann::json subject_to_json(const VirtualSubject& s) { return config::options_to_json(s); }

std::string subject_file_keys_markdown() { return config::markdown_table(config::option_rows<VirtualSubject>()); }

}  // namespace fesctl::plants
