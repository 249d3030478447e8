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
  /// Throws std::runtime_error naming the path when the line cannot be written (a full
  /// disk, a closed terminal): a session whose record is lost does not go on as if it were not.
  void line(const std::string& text);

 private:
  std::string path_;
  std::ofstream file_;
  std::ostream* terminal_;
};

}  // namespace fesctl::sessions
