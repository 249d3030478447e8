#include "fesctl/runtime/clock.hpp"

#include <thread>

namespace fesctl::runtime {

SteadyClock::SteadyClock() : epoch_(std::chrono::steady_clock::now()) {}

double SteadyClock::now_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

void SteadyClock::sleep_until(double t_s) noexcept {
  const auto deadline =
      epoch_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(t_s));
  std::this_thread::sleep_until(deadline);
}

}  // namespace fesctl::runtime
