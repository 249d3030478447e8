#pragma once
// Three tiers of checks, one for each kind of failure:
//
//  1. FESCTL_ASSERT(expr): a debug assertion of something the surrounding code makes true
//     by construction (an index inside a buffer it sized itself). Compiled out when NDEBUG
//     is defined (Release); in a debug build a failure prints file:line and the expression
//     and aborts, so the developer gets a core dump at the faulty line.
//  2. FESCTL_CHECK(expr): an internal invariant kept in every build (a design whose
//     polynomial degrees do not add up). A failure throws std::logic_error
//     "<file>:<line>: internal check failed: <expr>". It throws rather than aborts: the
//     supervisor thread of a stimulator must be able to catch it, switch the stimulation
//     off and record why, instead of the process dying with the outputs in an unknown state.
//  3. fesctl::InputError: bad input from a user or a file. Derived from
//     std::invalid_argument, so every existing catch site keeps working; input_error()
//     formats "<name> = <value>: <why>" so the message names the offending value.
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace fesctl {

/// Bad user input (a file, a flag, a struct filled by a caller); the message names the value.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The value as a user would write it: numbers in the shortest form that reads back
/// exactly, strings in double quotes, booleans as true/false.
template <typename T>
std::string value_text(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, value);
    return std::string(buf, r.ptr);
  } else {
    std::string out(1, '"');
    out.append(std::string_view(value));
    out.push_back('"');
    return out;
  }
}

/// Throws InputError "<name> = <value>: <why>".
template <typename T>
[[noreturn]] void input_error(std::string_view name, const T& value, std::string_view why) {
  std::string message(name);
  message.append(" = ").append(value_text(value)).append(": ").append(why);
  throw InputError(message);
}

namespace detail {
[[noreturn]] inline void check_failed(const char* expr, const char* file, int line) {
  throw std::logic_error(std::string(file) + ":" + std::to_string(line) + ": internal check failed: " + expr);
}
[[noreturn]] inline void assert_failed(const char* expr, const char* file, int line) {
  std::cerr << file << ":" << line << ": assertion failed: " << expr << std::endl;
  std::abort();
}
}  // namespace detail

}  // namespace fesctl

/// Tier 2: always on; throws std::logic_error naming file, line and expression.
#define FESCTL_CHECK(expr) \
  ((expr) ? static_cast<void>(0) : ::fesctl::detail::check_failed(#expr, __FILE__, __LINE__))

/// Tier 1: debug builds only (compiled out under NDEBUG; the expression is not evaluated).
#ifdef NDEBUG
#define FESCTL_ASSERT(expr) static_cast<void>(sizeof(!(expr)))
#else
#define FESCTL_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::fesctl::detail::assert_failed(#expr, __FILE__, __LINE__))
#endif
