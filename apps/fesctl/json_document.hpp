#pragma once
// Every JSON document fesctl prints or writes is started here, so that a reader can always tell
// which program version and which command produced it:
//
//   nlohmann::json j = fesctl::app::json_document("model info");
//   j["dc_gain"] = ...;
//
// Header-only: apps/fesctl/CMakeLists.txt compiles main.cpp, command_registry.cpp and
// cmd_*.cpp only.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fesctl/version.hpp"

namespace fesctl::app {

/// {"fesctl_version": "<project version>", "command": command}; the command is spelled as
/// typed, e.g. "model margins", "design", "session isotonic-cadence".
inline nlohmann::json json_document(std::string_view command) {
  nlohmann::json j = nlohmann::json::object();
  j["fesctl_version"] = std::string(fesctl::kVersion);
  j["command"] = std::string(command);
  return j;
}

/// json_document(command) with the keys of body (an object) added.
inline nlohmann::json json_document(std::string_view command, const nlohmann::json& body) {
  nlohmann::json j = json_document(command);
  j.update(body);
  return j;
}

}  // namespace fesctl::app
