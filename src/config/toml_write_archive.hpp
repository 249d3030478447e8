#pragma once
// Writes a struct's declared options (option.hpp) as TOML text that TomlReadArchive reads
// back into the same struct: keys in declaration order, a table's own keys before its
// sub-tables, numbers in the shortest form that reads back exactly. A value converted to
// the file's unit (scaled()) is written to 12 significant digits, so 55 deg read into
// radians is written as 55 again.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>

#include "fesctl/config/option.hpp"

namespace fesctl::config {

/// A TOML number: shortest exact form (or `significant` digits), always with a decimal
/// point or exponent so that it reads back as a float.
inline std::string toml_float_text(double x, int significant = 0) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = significant > 0 ? std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, significant)
                                 : std::to_chars(buf, buf + sizeof buf, x);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t;
}

/// A TOML basic string with quotes and escapes.
inline std::string toml_string_text(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default: out += c;
    }
  }
  return out + "\"";
}

class TomlWriteArchive {
 public:
  /// path: the dotted name of the table written ("" for the root).
  explicit TomlWriteArchive(std::string path = "") : path_(std::move(path)) {}
  std::size_t array_index() const { return 0; }

  template <typename T>
  void Visit(Option<T> o) {
    if constexpr (HasValueCodec<T>) {
      line(o.name, ValueCodec<T>::toml_text(*o.value));
    } else if constexpr (std::is_same_v<T, double>) {
      const double v = *o.value;
      if (std::isinf(v) && o.infinite_means_absent) return;
      line(o.name, o.scale == 1.0 ? toml_float_text(v) : toml_float_text(v * o.scale, 12));
    } else if constexpr (is_integer_option<T>) {
      line(o.name, std::to_string(*o.value));
    } else if constexpr (std::is_same_v<T, bool>) {
      line(o.name, *o.value ? "true" : "false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      line(o.name, toml_string_text(*o.value));
    } else if constexpr (std::is_enum_v<T>) {
      const char* name = o.choice_name(*o.value);
      FESCTL_CHECK(*name != '\0');  // every enum value of a declared option has a file name
      line(o.name, toml_string_text(name));
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      std::string t = "[";
      for (std::size_t i = 0; i < o.value->size(); ++i) {
        t += (i == 0 ? "" : ", ") + (o.scale == 1.0 ? toml_float_text((*o.value)[i])
                                                    : toml_float_text((*o.value)[i] * o.scale, 12));
      }
      line(o.name, t + "]");
    } else if constexpr (is_optional<T>::value) {
      if (o.value->has_value()) child(o.name, o.description, **o.value, false);
    } else if constexpr (is_vector<T>::value) {
      for (auto& element : *o.value) child(o.name, o.description, element, true);
    } else if constexpr (SerializableWith<T, TomlWriteArchive>) {
      child(o.name, o.description, *o.value, false);
    } else {
      line(o.name, ValueCodec<T>::toml_text(*o.value));
    }
  }

  template <typename Body>
  void Table(const char* name, const char* description, Body&& body) {
    TomlWriteArchive a(sub_path(name));
    body(a);
    tables_ += a.text(description, false);
  }

  /// The table's text: its header (none for the root), its keys, then its sub-tables.
  std::string text(const char* description = "", bool array_element = false) const {
    if (path_.empty()) return keys_ + tables_;
    std::string header = array_element ? "[[" + path_ + "]]" : "[" + path_ + "]";
    if (description != nullptr && *description != '\0') header += "  # " + std::string(description);
    return "\n" + header + "\n" + keys_ + tables_;
  }

 private:
  std::string sub_path(const char* name) const { return path_.empty() ? name : path_ + "." + name; }
  void line(const char* key, const std::string& value) { keys_ += std::string(key) + " = " + value + "\n"; }
  template <typename S>
  void child(const char* name, const char* description, S& s, bool array_element) {
    TomlWriteArchive a(sub_path(name));
    s.Serialize(&a);
    tables_ += a.text(description, array_element);
  }

  std::string path_;
  std::string keys_;
  std::string tables_;
};

/// TOML text of every declared option of s; table_path puts it below a table
/// ("pattern" writes [pattern] keys and [[pattern.channel]] arrays).
template <typename T>
std::string write_toml(T s, const std::string& table_path = "") {
  TomlWriteArchive a(table_path);
  s.Serialize(&a);
  return a.text();
}

}  // namespace fesctl::config
