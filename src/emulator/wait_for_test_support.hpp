#pragma once
// Tests that talk to an emulator over a pty: poll a condition until it holds or a
// timeout passes (the driver and the emulated device run in their own threads).
#include <chrono>
#include <thread>

namespace fesctl::emulator::test_support {

/// True as soon as pred() holds; pred() once more after the timeout.
template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

}  // namespace fesctl::emulator::test_support
