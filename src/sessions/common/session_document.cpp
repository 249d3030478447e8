#include "fesctl/sessions/common/session_document.hpp"

#include <fstream>
#include <stdexcept>

#include "fesctl/version.hpp"

namespace fesctl::sessions {

const char* fesctl_version() { return fesctl::kVersion.data(); }  // NUL-terminated literal

void SessionHeader::add_to(nlohmann::json& document) const {
  document["session"] = session;
  document["command"] = command;
  document["fesctl_version"] = fesctl_version();
}

void write_summary(const nlohmann::json& document, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  f << document.dump(2) << '\n';
  f.close();  // a full disk shows only when the buffer is written out
  if (!f) throw std::runtime_error("cannot write '" + path + "' (disk full or I/O error)");
}

}  // namespace fesctl::sessions
