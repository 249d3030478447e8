#include "fesctl/config/toml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::config {
namespace {

std::string where(const std::string& source, const toml::node* n) {
  if (n == nullptr || !n->source().begin) return source;
  return fmt::format("{}:{}", source, n->source().begin.line);
}

// The value as the user wrote it (strings in TOML quotes); tables and arrays by their type.
std::string value_text(const toml::node& n) {
  std::ostringstream s;
  if (n.is_table() || n.is_array()) {
    s << "(" << n.type() << ")";
  } else {
    n.visit([&](const auto& v) { s << v; });
  }
  return s.str();
}

std::optional<double> finite_number(const toml::node& n) {
  double x = 0.0;
  if (const auto* i = n.as_integer()) {
    x = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    x = f->get();
  } else {
    return std::nullopt;
  }
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

std::string quoted_list(std::initializer_list<const char*> names) {
  std::string list;
  for (const char* name : names) list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", name);
  return list;
}

}  // namespace

toml::table parse_toml_text(const std::string& toml_text, const std::string& source_name) {
  try {
    return toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name, e.source().begin.line,
                                            e.source().begin.column, e.description()));
  }
}

toml::table parse_toml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("cannot read TOML file '{}'", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_toml_text(text.str(), path);
}

void fail_value(const std::string& source, const toml::node& value, const std::string& full_key,
                const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {} = {}: {}", where(source, &value), full_key, value_text(value), why));
}

TomlReader::TomlReader(const toml::table& table, std::string path, std::string source)
    : table_(&table), path_(std::move(path)), source_(std::move(source)) {}

std::string TomlReader::full_key(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void TomlReader::fail(const std::string& key, const std::string& why) const {
  const toml::node* n = table_->get(key);
  if (n != nullptr) fail_value(source_, *n, full_key(key), why);
  throw std::invalid_argument(fmt::format("{}: {}: {}", source_, full_key(key), why));
}

bool TomlReader::has(const std::string& key) {
  known_.insert(key);
  return table_->contains(key);
}

const toml::node* TomlReader::node(const std::string& key) {
  known_.insert(key);
  return table_->get(key);
}

const toml::node* TomlReader::value(const std::string& key) { return node(key); }

void TomlReader::require(const std::string& key, const char* what) {
  if (has(key)) return;
  throw std::invalid_argument(fmt::format("{}: {} is missing ({} is required)", source_, full_key(key), what));
}

double TomlReader::number(const std::string& key, double fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (!n->is_number()) fail(key, "must be a number");
  const std::optional<double> x = finite_number(*n);
  if (!x) fail(key, "must be finite");
  return *x;
}

double TomlReader::required_number(const std::string& key) {
  require(key, "a number");
  return number(key, 0.0);
}

std::optional<std::vector<double>> TomlReader::numbers(const std::string& key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty()) fail(key, "must be a non-empty array of numbers");
  std::vector<double> out;
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::optional<double> x = finite_number(*a->get(i));
    if (!x) fail_value(source_, *a->get(i), fmt::format("{}[{}]", full_key(key), i), "must be a finite number");
    out.push_back(*x);
  }
  return out;
}

std::vector<double> TomlReader::required_numbers(const std::string& key) {
  require(key, "an array of numbers");
  return *numbers(key);
}

std::int64_t TomlReader::integer_in(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr) fail(key, "must be an integer");
  if (i->get() < lo || i->get() > hi) fail(key, fmt::format("must be an integer in [{}, {}]", lo, hi));
  return i->get();
}

bool TomlReader::boolean(const std::string& key, bool fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (const auto* b = n->as_boolean()) return b->get();
  fail(key, "must be true or false");
}

std::string TomlReader::string(const std::string& key, const std::string& fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (const auto* s = n->as_string()) return s->get();
  fail(key, "must be a string");
}

std::string TomlReader::required_string(const std::string& key) {
  require(key, "a string");
  return string(key, "");
}

std::string TomlReader::choice(const std::string& key, const std::string& fallback,
                               std::initializer_list<const char*> allowed) {
  const std::string v = string(key, fallback);
  for (const char* name : allowed) {
    if (v == name) return v;
  }
  fail(key, "must be one of " + quoted_list(allowed));
}

std::string TomlReader::required_choice(const std::string& key, std::initializer_list<const char*> allowed) {
  if (!has(key)) {
    throw std::invalid_argument(
        fmt::format("{}: {} is missing (one of {} is required)", source_, full_key(key), quoted_list(allowed)));
  }
  return choice(key, "", allowed);
}

std::optional<std::vector<std::pair<double, double>>> TomlReader::pairs(const std::string& key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  const auto* arr = n->as_array();
  if (arr == nullptr) fail(key, "must be a list of [time_s, value] pairs");
  std::vector<std::pair<double, double>> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* pair = arr->get(i)->as_array();
    if (pair == nullptr || pair->size() != 2) fail(key, fmt::format("element {} must be a [time_s, value] pair", i));
    double v[2] = {0.0, 0.0};
    for (std::size_t j = 0; j < 2; ++j) {
      const std::optional<double> x = finite_number(*pair->get(j));
      if (!x) fail(key, fmt::format("element {} must hold two finite numbers", i));
      v[j] = *x;
    }
    out.emplace_back(v[0], v[1]);
  }
  return out;
}

TomlReader TomlReader::table(const std::string& key) {
  static const toml::table kEmpty;
  const toml::node* n = node(key);
  if (n == nullptr) return TomlReader(kEmpty, full_key(key), source_);
  const auto* t = n->as_table();
  if (t == nullptr) fail(key, "must be a table");
  return TomlReader(*t, full_key(key), source_);
}

TomlReader TomlReader::required_table(const std::string& key) {
  if (!has(key)) {
    throw std::invalid_argument(
        fmt::format("{}: {} is missing (a table [{}] is required)", source_, full_key(key), full_key(key)));
  }
  return table(key);
}

std::vector<TomlReader> TomlReader::tables(const std::string& key) {
  std::vector<TomlReader> out;
  const toml::node* n = node(key);
  if (n == nullptr) return out;
  const auto* arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    fail(key, fmt::format("must be an array of tables [[{}]]", full_key(key)));
  }
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    out.emplace_back(*arr->get(i)->as_table(), fmt::format("{}[{}]", full_key(key), i), source_);
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (known_.count(key) != 0) continue;
    std::string list;
    for (const std::string& name : known_) list += (list.empty() ? "" : ", ") + name;
    throw std::invalid_argument(fmt::format("{}: unknown key {}{}", where(source_, &v), full_key(key),
                                            list.empty() ? std::string(" (this table takes no keys)")
                                                         : " (known keys: " + list + ")"));
  }
}

}  // namespace fesctl::config
