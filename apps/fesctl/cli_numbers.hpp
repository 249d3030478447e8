#pragma once
// One grammar for the numbers on fesctl's command line. CLI11 alone converts "" to 0,
// accepts "nan", "inf" and 1e400 for a double, and wraps "-1" to 2^64 - 1 for an unsigned
// option; add_number() refuses all of these with a message that names the option and value.
//
// Names list the unit-carrying spelling first and older spellings after it as aliases:
//   add_number(cmd, "--Ts-s,--Ts", args.Ts_s, "sample time in s");
//
// Header-only: apps/fesctl/CMakeLists.txt compiles main.cpp, command_registry.cpp and
// cmd_*.cpp only.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace fesctl::app {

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

/// "" when text is a number of type T, else why not.
template <class T>
std::string number_error(const std::string& text) {
  if (text.empty()) return "an empty value is not a number";
  if constexpr (std::is_floating_point_v<T>) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) return "'" + text + "' is not a number";
    if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
    return {};
  } else {
    static_assert(std::is_integral_v<T>);
    T v{};
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (std::is_unsigned_v<T> && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (std::is_unsigned_v<T> && text.front() == '-') return "'" + text + "' is negative; a whole number >= 0 is needed";
    if (ec == std::errc::result_out_of_range) return "'" + text + "' is out of range";
    if (ec != std::errc() || ptr != last) return "'" + text + "' is not a whole number";
    return {};
  }
}

}  // namespace detail

/// Validator that accepts exactly the numbers of type T (finite for floating point).
template <class T>
CLI::Validator number_check() {
  using N = typename detail::number_type<T>::type;
  return CLI::Validator([](std::string& text) { return detail::number_error<N>(text); }, "", "number");
}

/// add_option with number_check(): value is a number, std::optional or std::vector of numbers.
template <class T>
CLI::Option* add_number(CLI::App* cmd, const std::string& names, T& value, const std::string& description) {
  return cmd->add_option(names, value, description)->check(number_check<T>());
}

}  // namespace fesctl::app
