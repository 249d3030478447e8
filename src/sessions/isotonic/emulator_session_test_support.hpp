#pragma once
// Helpers shared by the tests that run the isotonic session / rig through the emulated
// devices over their ptys and compare with the direct simulation (header only, tests only).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_output_dir.hpp"

namespace fesctl::sessions::test_support {

/// Held while a test runs devices in real time through the emulators: the tests that do so
/// (ctest -j runs them side by side, also from other builds on the same machine) take
/// turns, so that one does not measure the other's load on a 2-core machine. An flock on
/// a file in the temp folder; the kernel releases it when the process ends, however.
class RealTimeTestLock {
 public:
  RealTimeTestLock() {
    const std::string path = (std::filesystem::temp_directory_path() / "fesctl_realtime_tests.lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) throw std::runtime_error("RealTimeTestLock: cannot open " + path);
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) {
        ::close(fd_);
        throw std::runtime_error("RealTimeTestLock: flock " + path + " failed");
      }
    }
  }
  ~RealTimeTestLock() { ::close(fd_); }
  RealTimeTestLock(const RealTimeTestLock&) = delete;
  RealTimeTestLock& operator=(const RealTimeTestLock&) = delete;

 private:
  int fd_ = -1;
};

/// A fresh output folder for one run of an emulator comparison test.
inline std::string out_dir(const std::string& name) {
  return fesctl::test::fresh_output_dir("emulator_session_" + name).string();
}

/// One column of a session log (CSV with a header row).
inline std::vector<double> column(const std::string& csv_path, const std::string& name) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  std::size_t index = 0, k = 0;
  bool found = false;
  for (std::stringstream header(line); std::getline(header, line, ',');) {
    if (line == name) {
      index = k;
      found = true;
    }
    ++k;
  }
  if (!found) throw std::runtime_error(csv_path + ": no column " + name);
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i <= index; ++i) std::getline(row, cell, ',');
    values.push_back(std::stod(cell));
  }
  return values;
}

/// A number at a path of keys in a session summary.
inline double num(const nlohmann::json& s, std::initializer_list<const char*> path) {
  const nlohmann::json* j = &s;
  for (const char* k : path) j = &j->at(k);
  return j->get<double>();
}

/// Two cadence traces of the same test, compared from sample `from` on.
struct CadenceComparison {
  double mean_a_rpm = 0.0;
  double mean_b_rpm = 0.0;
  double rms_difference_rpm = 0.0;
};

/// Throws std::invalid_argument when the traces differ in length or are too short.
inline CadenceComparison compare_cadence(const std::vector<double>& a, const std::vector<double>& b,
                                         std::size_t from) {
  if (a.size() != b.size() || a.size() <= from) {
    throw std::invalid_argument("compare_cadence: traces of " + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + " samples, from sample " + std::to_string(from));
  }
  double sum_a = 0.0, sum_b = 0.0, sum_d2 = 0.0;
  for (std::size_t i = from; i < a.size(); ++i) {
    sum_a += a[i];
    sum_b += b[i];
    sum_d2 += (a[i] - b[i]) * (a[i] - b[i]);
  }
  const double n = static_cast<double>(a.size() - from);
  return {sum_a / n, sum_b / n, std::sqrt(sum_d2 / n)};
}

}  // namespace fesctl::sessions::test_support
