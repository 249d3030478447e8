#include "fesctl/sessions/common/session_log.hpp"

#include <stdexcept>

namespace fesctl::sessions {

SessionLog::SessionLog(const std::string& path, std::ostream* terminal) : file_(path), terminal_(terminal) {
  if (!file_) throw std::invalid_argument("cannot write '" + path + "'");
}

void SessionLog::line(const std::string& text) {
  file_ << text << '\n';
  file_.flush();
  if (terminal_ != nullptr) *terminal_ << text << std::endl;
}

}  // namespace fesctl::sessions
