#include "sessions/toml_reader.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::sessions {

toml::table parse_toml_text(const std::string& toml_text, const std::string& source_name) {
  try {
    return toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}:{}: TOML syntax error: {}", source_name,
                                            e.source().begin.line, e.description()));
  }
}

TomlReader::TomlReader(const toml::table& table, std::string path, std::string source)
    : table_(&table), path_(std::move(path)), source_(std::move(source)) {}

std::string TomlReader::full_key(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string TomlReader::where(const toml::node* n) const {
  if (n == nullptr || !n->source().begin) return source_;
  return fmt::format("{}:{}", source_, n->source().begin.line);
}

void TomlReader::fail(const std::string& key, const std::string& why) const {
  const toml::node* n = table_->get(key);
  std::string value;
  if (n != nullptr) {
    std::ostringstream s;
    if (n->is_table() || n->is_array()) {
      s << "(" << n->type() << ")";
    } else {
      n->visit([&](const auto& v) { s << v; });
    }
    value = " = " + s.str();
  }
  throw std::invalid_argument(fmt::format("{}: {}{}: {}", where(n), full_key(key), value, why));
}

bool TomlReader::has(const std::string& key) const { return table_->contains(key); }

const toml::node* TomlReader::node(const std::string& key) {
  used_.insert(key);
  return table_->get(key);
}

double TomlReader::number(const std::string& key, double fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  double x = 0.0;
  if (const auto* i = n->as_integer()) {
    x = static_cast<double>(i->get());
  } else if (const auto* f = n->as_floating_point()) {
    x = f->get();
  } else {
    fail(key, "must be a number");
  }
  if (!std::isfinite(x)) fail(key, "must be finite");
  return x;
}

double TomlReader::required_number(const std::string& key) {
  if (!has(key)) {
    used_.insert(key);
    throw std::invalid_argument(fmt::format("{}: {} is missing (a number is required)", source_, full_key(key)));
  }
  return number(key, 0.0);
}

std::int64_t TomlReader::integer(const std::string& key, std::int64_t fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (const auto* i = n->as_integer()) return i->get();
  fail(key, "must be an integer");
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
  if (!has(key)) {
    used_.insert(key);
    throw std::invalid_argument(fmt::format("{}: {} is missing (a string is required)", source_, full_key(key)));
  }
  return string(key, "");
}

std::optional<std::vector<std::pair<double, double>>> TomlReader::pairs(const std::string& key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  const auto* arr = n->as_array();
  if (arr == nullptr) fail(key, "must be a list of [time_s, value] pairs");
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* pair = arr->get(i)->as_array();
    if (pair == nullptr || pair->size() != 2) {
      fail(key, fmt::format("element {} must be a [time_s, value] pair", i));
    }
    double v[2];
    for (std::size_t j = 0; j < 2; ++j) {
      const toml::node* e = pair->get(j);
      if (const auto* ii = e->as_integer()) v[j] = static_cast<double>(ii->get());
      else if (const auto* ff = e->as_floating_point()) v[j] = ff->get();
      else fail(key, fmt::format("element {} must hold two numbers", i));
      if (!std::isfinite(v[j])) fail(key, fmt::format("element {} must hold finite numbers", i));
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

std::vector<TomlReader> TomlReader::tables(const std::string& key) {
  std::vector<TomlReader> out;
  const toml::node* n = node(key);
  if (n == nullptr) return out;
  const auto* arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) fail(key, "must be an array of tables [[...]]");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    out.emplace_back(*arr->get(i)->as_table(), fmt::format("{}[{}]", full_key(key), i), source_);
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (!used_.count(key)) {
      throw std::invalid_argument(fmt::format("{}: unknown key {}", where(&v), full_key(key)));
    }
  }
}

}  // namespace fesctl::sessions
