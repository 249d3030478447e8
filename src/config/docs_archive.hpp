#pragma once
// The documentation half of the declaration (option.hpp): a markdown table of every key
// of a struct with its type, unit, default, allowed values and description, generated
// from the same Serialize that reads and writes the file, so the docs cannot drift.
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fesctl/config/option.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::config {

struct OptionRow {
  std::string key;          ///< full dotted key; "channel[]." below an array of tables
  std::string type;
  std::string unit;
  std::string default_text; ///< "required" for a required key
  std::string allowed;
  std::string description;
};

class DocsArchive {
 public:
  DocsArchive(std::vector<OptionRow>& rows, std::string prefix) : rows_(rows), prefix_(std::move(prefix)) {}
  std::size_t array_index() const { return 0; }

  template <typename T>
  void Visit(Option<T> o) {
    OptionRow row{prefix_ + o.name, "", o.unit, "", o.bounds.text(), o.description};
    if constexpr (HasValueCodec<T>) {
      row.type = ValueCodec<T>::type_name();
      row.default_text = ValueCodec<T>::toml_text(*o.value);
    } else if constexpr (std::is_same_v<T, double>) {
      row.type = "number";
      row.default_text = std::isinf(*o.value) && o.infinite_means_absent
                             ? "unlimited"
                             : toml_float_text(*o.value * o.scale, o.scale == 1.0 ? 0 : 12);
    } else if constexpr (is_integer_option<T>) {
      row.type = "integer";
      row.default_text = std::to_string(*o.value);
    } else if constexpr (std::is_same_v<T, bool>) {
      row.type = "boolean";
      row.default_text = *o.value ? "true" : "false";
    } else if constexpr (std::is_same_v<T, std::string>) {
      row.type = "string";
      row.default_text = toml_string_text(*o.value);
    } else if constexpr (std::is_enum_v<T>) {
      row.type = "string";
      row.default_text = toml_string_text(o.choice_name(*o.value));
      for (const auto& [n, e] : o.choices) row.allowed += (row.allowed.empty() ? "" : ", ") + toml_string_text(n);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      row.type = "array of numbers";
      row.default_text = o.value->empty() ? "[]" : "";
    } else if constexpr (is_optional<T>::value) {
      row.type = "table (optional)";
      row.default_text = "absent";
      rows_.push_back(row);
      typename T::value_type s{};
      DocsArchive a(rows_, row.key + ".");
      s.Serialize(&a);
      return;
    } else if constexpr (is_vector<T>::value) {
      row.type = "array of tables";
      row.default_text = "none";
      rows_.push_back(row);
      typename T::value_type s{};
      DocsArchive a(rows_, row.key + "[].");
      s.Serialize(&a);
      return;
    } else if constexpr (SerializableWith<T, DocsArchive>) {
      row.type = "table";
      rows_.push_back(row);
      DocsArchive a(rows_, row.key + ".");
      o.value->Serialize(&a);
      return;
    } else {
      row.type = ValueCodec<T>::type_name();
      row.default_text = ValueCodec<T>::toml_text(*o.value);
    }
    if (o.is_required) row.default_text = "required";
    if (o.fallback_text != nullptr && *o.fallback_text != '\0') row.default_text = o.fallback_text;
    rows_.push_back(std::move(row));
  }

  template <typename Body>
  void Table(const char* name, const char* description, Body&& body) {
    rows_.push_back(OptionRow{prefix_ + name, "table", "", "", "", description});
    DocsArchive a(rows_, prefix_ + name + ".");
    body(a);
  }

 private:
  std::vector<OptionRow>& rows_;
  std::string prefix_;
};

/// The rows of every declared option of a default-constructed S (defaults are S's).
template <typename S>
std::vector<OptionRow> option_rows(S s = S{}) {
  std::vector<OptionRow> rows;
  DocsArchive a(rows, "");
  s.Serialize(&a);
  return rows;
}

/// A markdown table: | key | type | unit | default | allowed | description |.
std::string markdown_table(const std::vector<OptionRow>& rows);

/// The text between "<!-- generated: name -->\n" and "<!-- end generated: name -->" of a
/// markdown document (std::nullopt without the markers), and the document with that text
/// replaced: how a test checks, and regenerates, a generated table in docs/*.md.
std::optional<std::string> generated_block(const std::string& markdown, const std::string& name);
std::string with_generated_block(const std::string& markdown, const std::string& name, const std::string& content);

/// Checks that the generated block `name` of the markdown file at path equals content;
/// with the environment variable FESCTL_UPDATE_DOCS=1 it rewrites the block instead.
/// Returns "" when they agree (or after rewriting), else what differs.
std::string check_generated_docs(const std::string& path, const std::string& name, const std::string& content);

}  // namespace fesctl::config
