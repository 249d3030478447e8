#pragma once
// Options declared once. A struct read from or written to a file declares its keys in one
// member template, in the style of Drake's Serialize:
//
//   struct RepetitiveSpec {
//     int period_samples = 0;
//     double gain = 0.2;
//     template <class Archive>
//     void Serialize(Archive* a) {
//       a->Visit(FESCTL_NVP(period_samples).required().at_least(2).doc("N (5.33)"));
//       a->Visit(FESCTL_NVP(gain).above(0).below(2).doc("k_r (2.61)"));
//     }
//   };
//
// and that one declaration drives every archive: the strict TOML reader
// (toml_read_archive.hpp), the bounds check of a struct filled in code
// (check_options.hpp), the TOML and JSON writers (toml_write_archive.hpp,
// json_write_archive.hpp) and the markdown table of the documentation (docs_archive.hpp).
//
// An option holds a pointer to the field and what the archives need to know about it:
// unit, description, allowed range, a scale between the struct's unit and the file's
// (decision_period_ms in the file, decision_period_s in the struct), whether it is
// required, the names of an enum's values, and a default computed from fields declared
// before it. Bounds are in the file's unit. Value types: double, integers, bool,
// std::string, enums (with choices), std::vector<double>, a struct with Serialize (a
// sub-table), std::optional of one (an optional sub-table), std::vector of one (an
// array of tables), or a type with a ValueCodec specialisation (custom shapes).
#include <charconv>
#include <cmath>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fesctl/base/checks.hpp"

namespace fesctl::config {

/// A bound as a user would write it: the shorter of plain digits and exponent form, plain
/// digits winning up to 4 characters longer (100000 and 2147483647, not 1e+05; but 1e12,
/// 1e-9, 1e308).
inline std::string bound_text(double value) {
  char buf[400];
  auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed);
  const std::string plain(buf, r.ec == std::errc() ? r.ptr : buf);
  r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific);
  std::string exponent(buf, r.ptr);
  if (const std::size_t e = exponent.find('e'); e != std::string::npos) {
    std::size_t digits = e + 1;
    if (exponent[digits] == '+') exponent.erase(digits, 1);
    if (exponent[digits] == '-') ++digits;
    while (digits + 1 < exponent.size() && exponent[digits] == '0') exponent.erase(digits, 1);
  }
  return !plain.empty() && plain.size() <= exponent.size() + 4 ? plain : exponent;
}

/// Allowed range [min, max], either end open or absent (infinite).
struct Bounds {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  bool any() const { return std::isfinite(min) || std::isfinite(max); }
  /// "[0, 360)", "> 0", "<= 5"; "" without bounds.
  std::string text() const {
    const bool lo = std::isfinite(min);
    const bool hi = std::isfinite(max);
    if (lo && hi) {
      return std::string(min_open ? "(" : "[") + bound_text(min) + ", " + bound_text(max) +
             (max_open ? ")" : "]");
    }
    if (lo) return std::string(min_open ? "> " : ">= ") + bound_text(min);
    if (hi) return std::string(max_open ? "< " : "<= ") + bound_text(max);
    return "";
  }
  /// Why x is outside (naming the smallest or largest allowed value); "" when inside.
  std::string violation(double x) const {
    if (std::isnan(x)) return "is not a number (allowed " + text() + ")";
    if (min_open ? !(x > min) : !(x >= min)) {
      return (min_open ? "must be greater than " : "below the smallest allowed value ") + bound_text(min) +
             " (allowed " + text() + ")";
    }
    if (max_open ? !(x < max) : !(x <= max)) {
      return (max_open ? "must be less than " : "above the largest allowed value ") + bound_text(max) +
             " (allowed " + text() + ")";
    }
    return "";
  }
};

/// One declared option: the field and what is known about it. Built by FESCTL_NVP(field)
/// or option("file_key", &field) and refined by the chained setters.
template <typename T>
struct Option {
  Option(const char* name_in, T* value_in) : name(name_in), value(value_in) {}

  const char* name;
  T* value;
  const char* unit = "";
  const char* description = "";
  Bounds bounds;
  /// value in the file = value in the struct * scale (1e3 for ms in the file, s in the struct).
  double scale = 1.0;
  bool is_required = false;
  /// +-inf means "no limit" and is written by leaving the key out (files never hold inf).
  bool infinite_means_absent = false;
  /// Default computed when the key is absent, from fields declared (and read) before it.
  std::function<T()> fallback;
  const char* fallback_text = "";
  /// The most entries a list (numbers or tables) may hold: a list is written by hand, and a
  /// longer one is a mistake that would only make the work on it run for minutes.
  std::size_t max_items = 4096;
  /// The names of an enum's values in the file.
  std::vector<std::pair<const char*, T>> choices;

  Option&& doc(const char* text) && { description = text; return std::move(*this); }
  Option&& in_unit(const char* u) && { unit = u; return std::move(*this); }
  Option&& at_least(double lo) && { bounds.min = lo; bounds.min_open = false; return std::move(*this); }
  Option&& above(double lo) && { bounds.min = lo; bounds.min_open = true; return std::move(*this); }
  Option&& at_most(double hi) && { bounds.max = hi; bounds.max_open = false; return std::move(*this); }
  Option&& below(double hi) && { bounds.max = hi; bounds.max_open = true; return std::move(*this); }
  Option&& scaled(double file_per_struct) && { scale = file_per_struct; return std::move(*this); }
  Option&& required() && { is_required = true; return std::move(*this); }
  Option&& at_most_items(std::size_t n) && {
    max_items = n;
    return std::move(*this);
  }
  Option&& unlimited_when_absent() && { infinite_means_absent = true; return std::move(*this); }
  Option&& default_from(std::function<T()> f, const char* text) && {
    fallback = std::move(f);
    fallback_text = text;
    return std::move(*this);
  }
  Option&& one_of(std::initializer_list<std::pair<const char*, T>> names) && {
    choices.assign(names.begin(), names.end());
    return std::move(*this);
  }

  /// The file name of an enum value ("" if it has none).
  const char* choice_name(const T& v) const {
    for (const auto& [n, e] : choices) {
      if (e == v) return n;
    }
    return "";
  }
};

/// An option whose file key differs from the field's name (units converted by scaled()).
template <typename T>
Option<T> option(const char* file_key, T* field) {
  return Option<T>(file_key, field);
}

/// Custom value shapes (e.g. a list of weighting factors) specialise this with
///   static void read(TomlReader&, const std::string& key, T&);
///   static std::string toml_text(const T&);
///   static nlohmann::json to_json(const T&);
///   static const char* type_name();
template <typename T>
struct ValueCodec;

template <typename T>
concept HasValueCodec = requires { ValueCodec<T>::type_name(); };

template <typename T>
struct is_optional : std::false_type {};
template <typename T>
struct is_optional<std::optional<T>> : std::true_type {};
template <typename T>
struct is_vector : std::false_type {};
template <typename T, typename A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <typename T, typename Archive>
concept SerializableWith = requires(T& t, Archive* a) { t.Serialize(a); };

template <typename T>
inline constexpr bool is_integer_option = std::is_integral_v<T> && !std::is_same_v<T, bool>;

}  // namespace fesctl::config

/// The option named as the field: FESCTL_NVP(pulse_width_us).
#define FESCTL_NVP(field) ::fesctl::config::Option(#field, &(field))
