#include "stim/toml_reader.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::stim {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string describe(const toml::node& node) {
  std::ostringstream s;
  if (const auto* t = node.as_table()) {
    s << "a table";
    (void)t;
  } else if (node.as_array() != nullptr) {
    s << "an array";
  } else {
    node.visit([&s](const auto& v) { s << v; });
  }
  return s.str();
}

}  // namespace

TomlTableReader::TomlTableReader(const toml::table& table, std::string context)
    : table_(table), context_(std::move(context)) {}

const toml::node* TomlTableReader::get(const std::string& key) {
  read_.insert(key);
  return table_.get(key);
}

bool TomlTableReader::has(const std::string& key) const { return table_.contains(key); }

double TomlTableReader::number(const std::string& key, double default_value) {
  const toml::node* node = get(key);
  if (node == nullptr) return default_value;
  if (node->is_integer()) return static_cast<double>(node->as_integer()->get());
  if (node->is_floating_point()) {
    const double v = node->as_floating_point()->get();
    if (!std::isfinite(v)) fail(context_ + "." + key + " must be finite, got " + describe(*node));
    return v;
  }
  fail(context_ + "." + key + " must be a number, got " + describe(*node));
}

double TomlTableReader::required_number(const std::string& key) {
  if (!has(key)) fail(context_ + "." + key + " is missing");
  return number(key, 0.0);
}

int TomlTableReader::integer(const std::string& key, int default_value) {
  const toml::node* node = get(key);
  if (node == nullptr) return default_value;
  if (!node->is_integer()) fail(context_ + "." + key + " must be an integer, got " + describe(*node));
  const std::int64_t v = node->as_integer()->get();
  if (v < -(1LL << 30) || v > (1LL << 30)) fail(context_ + "." + key + " is out of range: " + describe(*node));
  return static_cast<int>(v);
}

bool TomlTableReader::boolean(const std::string& key, bool default_value) {
  const toml::node* node = get(key);
  if (node == nullptr) return default_value;
  if (!node->is_boolean()) fail(context_ + "." + key + " must be true or false, got " + describe(*node));
  return node->as_boolean()->get();
}

std::string TomlTableReader::text(const std::string& key, const std::string& default_value) {
  const toml::node* node = get(key);
  if (node == nullptr) return default_value;
  if (!node->is_string()) fail(context_ + "." + key + " must be a string, got " + describe(*node));
  return node->as_string()->get();
}

std::string TomlTableReader::required_text(const std::string& key) {
  if (!has(key)) fail(context_ + "." + key + " is missing");
  return text(key, "");
}

const toml::table* TomlTableReader::table(const std::string& key) {
  const toml::node* node = get(key);
  if (node == nullptr) return nullptr;
  if (!node->is_table()) fail(context_ + "." + key + " must be a table");
  return node->as_table();
}

const toml::array* TomlTableReader::table_array(const std::string& key) {
  const toml::node* node = get(key);
  if (node == nullptr) return nullptr;
  if (!node->is_array_of_tables()) fail(context_ + "." + key + " must be an array of tables ([[" + key + "]])");
  return node->as_array();
}

void TomlTableReader::finish() const {
  std::string unknown;
  for (const auto& [key, node] : table_) {
    (void)node;
    const std::string k(key.str());
    if (read_.count(k) == 0) unknown += (unknown.empty() ? "" : ", ") + k;
  }
  if (!unknown.empty()) fail(context_ + ": unknown key(s) " + unknown);
}

toml::table parse_toml_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path << ":" << e.source().begin.line << ": " << e.description();
    fail(s.str());
  }
}

toml::table parse_toml_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ":" << e.source().begin.line << ": " << e.description();
    fail(s.str());
  }
}

}  // namespace fesctl::stim
