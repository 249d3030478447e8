#pragma once
// The progress lines of a session: to the terminal (unless quiet) and to <out>/session.log.
#include <fstream>
#include <ostream>
#include <string>

namespace fesctl::sessions {

class SessionLog {
 public:
  /// Throws std::invalid_argument when `path` cannot be written.
  SessionLog(const std::string& path, std::ostream* terminal);
  void line(const std::string& text);

 private:
  std::ofstream file_;
  std::ostream* terminal_;
};

}  // namespace fesctl::sessions
