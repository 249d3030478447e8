#pragma once
// One grammar for the numbers and paths on fesctl's command line. CLI11 alone converts ""
// to 0, accepts "nan", "inf" and 1e400 for a double, and wraps "-1" to 2^64 - 1 for an
// unsigned option; add_number() refuses all of these, and every number carries its allowed
// range, declared once with the option, so that a size, count or step that would run for
// minutes or exhaust memory is refused at once, naming the option, the value and the
// largest (or smallest) allowed value:
//
//   add_number(cmd, "--samples", args.samples, "number of samples", {.min = 1, .max = 1e6});
//
// The range is config::Bounds, the one the file keys declare (config/option.hpp).
// A whole number may be written in exponent form ("2e3"); it is rewritten to its digits
// before CLI11 converts it, and "2.5" stays refused. Names list the unit-carrying spelling
// first and older spellings after it as aliases ("--Ts-s,--Ts").
//
// add_path() is the same for a path: "" is refused (it would name nothing).
//
// Header-only: apps/fesctl/CMakeLists.txt compiles main.cpp, command_registry.cpp and
// cmd_*.cpp only.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "fesctl/config/option.hpp"

namespace fesctl::app {

using NumberBounds = config::Bounds;

/// The ranges shared by several commands. Counts are capped where a larger one would run
/// for minutes or exhaust memory; a sample time of an hour is already far beyond FES use.
inline constexpr double kMaxSamples = 1'000'000;    ///< samples of a signal or response
inline constexpr double kMaxPoints = 100'000;       ///< frequencies of a grid
inline constexpr double kMaxDelaySamples = 10'000;  ///< an input delay q^-nk
inline constexpr double kMaxDurationSamples = 1e6;  ///< a simulated or emulated run, in samples
inline constexpr NumberBounds kSampleTimeBounds_s{.min = 0, .max = 3600, .min_open = true};

/// What add_number() and add_path() declared of an option, for `fesctl options --json`
/// (cmd_options.cpp), from which scripts/hostile-rows.py writes the hostile rows of every
/// numeric and path option.
struct DeclaredValue {
  NumberBounds bounds;
  bool number = false;
  bool integer = false;
  bool path = false;
};

/// Every option declared through add_number() or add_path(), by its CLI11 option.
inline std::map<const CLI::Option*, DeclaredValue>& declared_values() {
  static std::map<const CLI::Option*, DeclaredValue> declared;
  return declared;
}

namespace detail {

template <class T>
struct number_type {
  using type = T;
};
template <class T>
struct number_type<std::optional<T>> {
  using type = T;
};
template <class T>
struct number_type<std::vector<T>> {
  using type = T;
};

/// "" when text is a number of type T inside `bounds`, else why not. A whole number
/// written in exponent form is rewritten to its digits (CLI11 then converts it).
template <class T>
std::string number_error(std::string& text, const NumberBounds& bounds) {
  if (text.empty()) return "an empty value is not a number";
  double v = 0.0;
  if constexpr (std::is_floating_point_v<T>) {
    char* end = nullptr;
    v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) return "'" + text + "' is not a number";
    if (text.find_first_of("xX") != std::string::npos) return "'" + text + "' is not a decimal number";
    if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
  } else {
    static_assert(std::is_integral_v<T>);
    if (std::is_unsigned_v<T> && text.front() == '-') {
      return "'" + text + "' is negative; a whole number >= 0 is needed";
    }
    T parsed{};
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (*first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, parsed);
    if (ec == std::errc() && ptr == last) {
      v = static_cast<double>(parsed);
    } else {
      // "2e9": a whole number in exponent form; out of range or fractional: refused
      char* end = nullptr;
      v = std::strtod(text.c_str(), &end);
      const bool whole = end == text.c_str() + text.size() && std::isfinite(v) && v == std::floor(v) &&
                         text.find_first_of("xX") == std::string::npos;
      if (!whole) return "'" + text + "' is not a whole number";
      const std::string bound = bounds.violation(v);
      if (!bound.empty()) return "'" + text + "' " + bound;
      if (v < static_cast<double>(std::numeric_limits<T>::min()) ||
          v > static_cast<double>(std::numeric_limits<T>::max())) {
        return "'" + text + "' is out of range";
      }
      text = fmt::format("{}", static_cast<T>(v));
      return {};
    }
  }
  const std::string bound = bounds.violation(v);
  if (!bound.empty()) return "'" + text + "' " + bound;
  return {};
}

}  // namespace detail

/// Validator that accepts exactly the numbers of type T (finite for floating point) inside `bounds`.
template <class T>
CLI::Validator number_check(const NumberBounds& bounds) {
  using N = typename detail::number_type<T>::type;
  return CLI::Validator([bounds](std::string& text) { return detail::number_error<N>(text, bounds); },
                        bounds.text(), "number");
}

/// add_option with number_check(): value is a number, std::optional or std::vector of
/// numbers; `bounds` is its allowed range (every number has one: sizes and counts a
/// largest value, so nothing runs for minutes or runs out of memory).
template <class T>
CLI::Option* add_number(CLI::App* cmd, const std::string& names, T& value, const std::string& description,
                        const NumberBounds& bounds) {
  // transform, not check: a whole number in exponent form is rewritten before conversion
  CLI::Option* option = cmd->add_option(names, value, description)->transform(number_check<T>(bounds));
  using N = typename detail::number_type<T>::type;
  declared_values()[option] = DeclaredValue{bounds, true, std::is_integral_v<N>, false};
  return option;
}

/// add_option for a path: "" is refused.
inline CLI::Option* add_path(CLI::App* cmd, const std::string& names, std::string& value,
                             const std::string& description) {
  CLI::Option* option =
      cmd->add_option(names, value, description)
          ->check(CLI::Validator(
              [](std::string& text) {
                return text.empty() ? std::string("an empty path names no file") : std::string();
              },
              "PATH", "path"));
  declared_values()[option] = DeclaredValue{{}, false, false, true};
  return option;
}

}  // namespace fesctl::app
