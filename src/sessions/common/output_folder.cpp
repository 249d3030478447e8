#include "fesctl/sessions/common/output_folder.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace fesctl::sessions {

namespace fs = std::filesystem;

void prepare_output_folder(const std::string& out_dir, bool replace) {
  if (out_dir.empty()) throw std::invalid_argument("--out: an output directory is required");
  const fs::path dir(out_dir);
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw std::invalid_argument("--out " + out_dir + ": exists and is not a directory");
  }
  if (fs::is_directory(st) && !fs::is_empty(dir, ec)) {
    if (!replace) {
      throw std::invalid_argument(
          "--out " + out_dir +
          ": the folder is not empty (an output folder holds one run); give --replace to "
          "replace the previous run, or choose another folder");
    }
    if (!fs::exists(dir / "session.log") && !fs::exists(dir / "summary.json")) {
      throw std::invalid_argument(
          "--out " + out_dir +
          " --replace: the folder holds no previous run (no session.log or summary.json); "
          "not removing its contents");
    }
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      fs::remove_all(e.path(), ec);
      if (ec) throw std::runtime_error("cannot remove '" + e.path().string() + "': " + ec.message());
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder '" + out_dir + "': " + ec.message());
}

}  // namespace fesctl::sessions
