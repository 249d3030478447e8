#pragma once
// A fresh folder for a test's files, unique to the test process: two test runs at once
// (the Release and sanitizer builds, ctest -j) never write into the same one.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace fesctl::test {

/// <tmp>/fesctl_test_<pid>/<name>, emptied and created.
inline std::filesystem::path fresh_output_dir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("fesctl_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace fesctl::test
