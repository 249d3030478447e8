#pragma once
// Every number fesctl writes is finite, or the command fails saying which one is not:
// nlohmann::json writes NaN and inf as null and a CSV cell would say "inf" or "-nan", both
// of which look like a result. print_json() and require_finite() are the one check every
// command's output passes through.
//
// Header-only: apps/fesctl/CMakeLists.txt compiles main.cpp, command_registry.cpp and
// cmd_*.cpp only.
#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <iostream>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>

namespace fesctl::app {

/// The path ("points[3].phase_deg") of the first non-finite number in j; "" when all are finite.
inline std::string first_non_finite(const nlohmann::json& j, const std::string& path = "") {
  if (j.is_number_float())
    return std::isfinite(j.get<double>()) ? std::string() : (path.empty() ? "value" : path);
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      std::string found = first_non_finite(value, path.empty() ? key : path + "." + key);
      if (!found.empty()) return found;
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string found = first_non_finite(j[i], fmt::format("{}[{}]", path, i));
      if (!found.empty()) return found;
    }
  }
  return "";
}

/// Throws std::runtime_error "<what>: <key> is not finite (...)" for a non-finite number in j.
inline void require_finite(const nlohmann::json& j, const std::string& what) {
  const std::string key = first_non_finite(j);
  if (!key.empty()) {
    throw std::runtime_error(
        fmt::format("{}: {} is not finite (the result diverged or overflowed); nothing written", what, key));
  }
}

/// Throws std::runtime_error naming the first non-finite value of v and its index.
inline void require_finite_samples(std::span<const double> v, const std::string& what) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      throw std::runtime_error(fmt::format(
          "{}: sample {} is {} (the result diverged or overflowed); nothing written", what, k, v[k]));
    }
  }
}

/// Prints j (indent as nlohmann::json::dump) after require_finite(j, its command).
inline void print_json(const nlohmann::json& j, int indent = 2) {
  require_finite(
      j, j.contains("command") && j["command"].is_string() ? j["command"].get<std::string>() : "output");
  std::cout << j.dump(indent) << '\n';
}

}  // namespace fesctl::app
