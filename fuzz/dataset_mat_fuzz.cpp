// Fuzzes the MAT dataset reader (src/ident/dataset_mat.hpp, matio underneath) with hostile
// files: the input is the file's bytes, written to a file of this process (matio reads
// paths). Invariants: the only exception is std::invalid_argument naming the file; a
// dataset that loads holds finite samples, equally many inputs and outputs, and a
// positive sample time.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fesctl/ident/dataset_mat.hpp"

using namespace fesctl::ident;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/fesctl_fuzz_mat_" + std::to_string(::getpid()) + ".mat";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  const bool written = std::fwrite(data, 1, size, f) == size;
  std::fclose(f);
  if (!written) return 0;
  for (const bool given_Ts : {false, true}) {
    MatVariables variables;
    if (given_Ts) variables.Ts_s = 0.05;
    try {
      const Dataset d = read_mat(path, variables);
      if (d.u().size() != d.y().size() || !(d.Ts_s() > 0.0) || !std::isfinite(d.Ts_s())) __builtin_trap();
      for (std::size_t k = 0; k < d.u().size(); ++k) {
        if (!std::isfinite(d.u()[k]) || !std::isfinite(d.y()[k])) __builtin_trap();
      }
    } catch (const std::invalid_argument& e) {
      if (std::strstr(e.what(), path.c_str()) == nullptr) __builtin_trap();
    }
  }
  return 0;
}
