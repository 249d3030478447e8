#pragma once
// Reads a struct's declared options (option.hpp) from a TOML table through TomlReader:
// unknown keys rejected, wrong types, nan/inf, integers outside their type and values
// outside an option's bounds refused with "<file>:<line>: <full.key> = <value>: <why>".
// An absent key leaves the field at its default (or its default_from() value). A numeric
// option declared without both a smallest and a largest value is an internal error.
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fesctl/config/option.hpp"
#include "fesctl/config/toml_reader.hpp"

namespace fesctl::config {

class TomlReadArchive {
 public:
  explicit TomlReadArchive(TomlReader& reader, std::size_t array_index = 0)
      : reader_(reader), array_index_(array_index) {}

  /// Index of the element being read when the table is one of an array of tables.
  std::size_t array_index() const { return array_index_; }

  template <typename T>
  void Visit(Option<T> o);

  /// Keys grouped in a sub-table of the file that is no struct of its own ([legs]).
  template <typename Body>
  void Table(const char* name, const char* /*description*/, Body&& body) {
    TomlReader sub = reader_.table(name);
    TomlReadArchive a(sub);
    body(a);
    sub.finish();
  }

 private:
  template <typename T>
  void check(const Option<T>& o, double x) {
    const std::string why = o.bounds.violation(x);
    if (!why.empty()) reader_.fail(o.name, why);
  }

  template <typename T>
  static std::string choices_text(const Option<T>& o) {
    std::string list;
    for (const auto& [n, e] : o.choices) list += std::string(list.empty() ? "\"" : ", \"") + n + "\"";
    return list;
  }

  TomlReader& reader_;
  std::size_t array_index_;
};

/// Reads every declared option of s from the table under reader, then rejects unknown keys.
template <typename T>
void read_options(TomlReader& reader, T& s) {
  TomlReadArchive a(reader);
  s.Serialize(&a);
  reader.finish();
}

template <typename T>
void TomlReadArchive::Visit(Option<T> o) {
  const std::string key = o.name;
  if constexpr (std::is_same_v<T, double> || is_integer_option<T> || std::is_same_v<T, std::vector<double>>) {
    // Every number a file holds is declared with its smallest and largest allowed value, so
    // that a hostile value (max_current_mA = 1e9) is refused here, naming the key; checked
    // on every read, present key or not, so a declaration without both is caught by any test.
    if (!std::isfinite(o.bounds.min) || !std::isfinite(o.bounds.max)) {
      throw std::logic_error(
          "option '" + reader_.full_key(key) +
          "' is declared without a smallest and a largest allowed value (config/option.hpp)");
    }
  }
  if (!reader_.has(key)) {
    if (o.is_required) {
      if constexpr (std::is_same_v<T, double>) reader_.require(key, "a number");
      else if constexpr (is_integer_option<T>) reader_.require(key, "an integer");
      else if constexpr (std::is_same_v<T, std::string>) reader_.require(key, "a string");
      else if constexpr (std::is_enum_v<T>) reader_.require(key, ("one of " + choices_text(o)).c_str());
      else if constexpr (SerializableWith<T, TomlReadArchive>)
        reader_.require(key, ("a table [" + reader_.full_key(key) + "]").c_str());
      else reader_.require(key, "a value");
    }
    if (o.fallback) {
      try {
        *o.value = o.fallback();
      } catch (const InputError& e) {
        reader_.fail(key, std::string("not given, and ") + e.what());
      }
    }
    return;
  }
  if constexpr (HasValueCodec<T>) {
    ValueCodec<T>::read(reader_, key, *o.value);
  } else if constexpr (std::is_same_v<T, double>) {
    const double x = reader_.number(key, 0.0);
    check(o, x);
    *o.value = o.scale == 1.0 ? x : x / o.scale;
  } else if constexpr (is_integer_option<T>) {
    const T x = reader_.integer<T>(key, T{});
    check(o, static_cast<double>(x));
    *o.value = x;
  } else if constexpr (std::is_same_v<T, bool>) {
    *o.value = reader_.boolean(key, false);
  } else if constexpr (std::is_same_v<T, std::string>) {
    *o.value = reader_.string(key, "");
  } else if constexpr (std::is_enum_v<T>) {
    const std::string name = reader_.string(key, "");
    for (const auto& [n, e] : o.choices) {
      if (name == n) {
        *o.value = e;
        return;
      }
    }
    reader_.fail(key, "must be one of " + choices_text(o));
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    std::optional<std::vector<double>> numbers = reader_.numbers(key);
    FESCTL_CHECK(numbers.has_value());  // has(key) was true
    if (numbers->size() > o.max_items) {
      reader_.fail(key, std::to_string(numbers->size()) + " entries, at most " + std::to_string(o.max_items));
    }
    *o.value = std::move(*numbers);
    // an element outside the bounds is named with its index and value: "key[2] = 1.2: ..."
    const toml::array* items = reader_.value(key)->as_array();
    for (std::size_t i = 0; i < o.value->size(); ++i) {
      const std::string why = o.bounds.violation((*o.value)[i]);
      if (!why.empty()) {
        fail_value(reader_.source(), *items->get(i), reader_.full_key(key) + "[" + std::to_string(i) + "]",
                   why);
      }
    }
  } else if constexpr (is_optional<T>::value) {
    using S = typename T::value_type;
    S s = o.value->value_or(S{});
    TomlReader sub = reader_.table(key);
    read_options(sub, s);
    *o.value = std::move(s);
  } else if constexpr (is_vector<T>::value) {
    using S = typename T::value_type;
    std::vector<TomlReader> subs = reader_.tables(key);
    if (subs.size() > o.max_items) {
      reader_.fail(key, std::to_string(subs.size()) + " tables, at most " + std::to_string(o.max_items));
    }
    T out;
    out.reserve(subs.size());
    for (std::size_t i = 0; i < subs.size(); ++i) {
      S s{};
      TomlReadArchive a(subs[i], i);
      s.Serialize(&a);
      subs[i].finish();
      out.push_back(std::move(s));
    }
    *o.value = std::move(out);
  } else if constexpr (SerializableWith<T, TomlReadArchive>) {
    TomlReader sub = reader_.table(key);
    read_options(sub, *o.value);
  } else {
    ValueCodec<T>::read(reader_, key, *o.value);
  }
}

}  // namespace fesctl::config
