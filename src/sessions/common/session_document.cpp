#include "fesctl/sessions/common/session_document.hpp"

#include <fstream>
#include <stdexcept>

#ifndef FESCTL_VERSION_STRING
#error "FESCTL_VERSION_STRING is defined by src/sessions/CMakeLists.txt from the CMake project version"
#endif

namespace fesctl::sessions {

const char* fesctl_version() { return FESCTL_VERSION_STRING; }

void SessionHeader::add_to(nlohmann::json& document) const {
  document["session"] = session;
  document["command"] = command;
  document["fesctl_version"] = fesctl_version();
}

void write_summary(const nlohmann::json& document, const std::string& path) {
  std::ofstream f(path);
  f << document.dump(2) << '\n';
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace fesctl::sessions
