#pragma once
// The summary document of a session: what it writes as <out>/summary.json and what
// `--json` prints, the same text. Every document starts with the same header: which
// session, the command that ran it and the fesctl version that computed it.
#include <string>

#include <nlohmann/json.hpp>

namespace fesctl::sessions {

/// The version of this build (CMake's project version).
const char* fesctl_version();

struct SessionHeader {
  std::string session;  ///< registered name, e.g. "isotonic-cadence"
  std::string command;  ///< e.g. "session isotonic-cadence"
  /// Adds "session", "command" and "fesctl_version" to `document`.
  void add_to(nlohmann::json& document) const;
};

/// Writes `document` (indented by 2, newline-terminated) to `path`; throws
/// std::runtime_error naming the path when it cannot be written.
void write_summary(const nlohmann::json& document, const std::string& path);

}  // namespace fesctl::sessions
