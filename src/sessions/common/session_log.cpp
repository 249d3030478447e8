#include "fesctl/sessions/common/session_log.hpp"

#include <stdexcept>

#include "fesctl/runtime/live_feed.hpp"

namespace fesctl::sessions {

SessionLog::SessionLog(const std::string& path, std::ostream* terminal)
    : path_(path), file_(path), terminal_(terminal) {
  if (!file_) throw std::invalid_argument("cannot write '" + path + "'");
}

void SessionLog::line(const std::string& text) {
  file_ << text << '\n';
  file_.flush();
  // the live view's stage: the session's last progress line (`--live`)
  if (runtime::LiveFeed* live = runtime::installed_live_feed()) live->set_stage(text);
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "' (disk full or I/O error)");
  if (terminal_ != nullptr) {
    *terminal_ << text << std::endl;
    if (!*terminal_) throw std::runtime_error("cannot write the progress to the terminal (standard output)");
  }
}

}  // namespace fesctl::sessions
