#pragma once
// Runs an emulated device on a pseudo-terminal in its own thread: bytes from the pty go
// to the device model with the steady-clock time stamp, the model's answers go back.
// with_device() gives tests and the command line synchronised access to the model (fault
// injection, statistics); pull_link() closes the pty as a pulled cable would.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "fesctl/base/pi_mutex.hpp"
#include "fesctl/base/realtime_thread.hpp"
#include "fesctl/emulator/pty_link.hpp"
#include "fesctl/emulator/rehastim1_device.hpp"
#include "fesctl/emulator/rehastim2_device.hpp"

namespace fesctl::emulator {

template <class Device>
class EmulatorRunner {
 public:
  /// Creates the pty (symlinked at `link_path` when not empty) and starts the thread.
  EmulatorRunner(const std::string& link_path, Device device)
      : EmulatorRunner(link_path, std::move(device), std::chrono::steady_clock::now()) {}
  /// As above, with the device's time 0 at `epoch`: two runners whose devices share one
  /// crank model (SharedCrankModel) must stamp their calls on the same clock.
  EmulatorRunner(const std::string& link_path, Device device, std::chrono::steady_clock::time_point epoch)
      : link_(link_path), device_(std::move(device)), epoch_(epoch) {
    thread_ = std::thread([this] {
      // The real device is a microcontroller: keep the emulated one on time as well.
      realtime_ = base::make_current_thread_realtime(45);
      run();
    });
  }
  ~EmulatorRunner() {
    quit_ = true;
    thread_.join();
  }
  EmulatorRunner(const EmulatorRunner&) = delete;
  EmulatorRunner& operator=(const EmulatorRunner&) = delete;

  const std::string& port() const noexcept { return link_.slave_path(); }
  bool realtime() const noexcept { return realtime_; }
  double now_s() const noexcept {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
  }
  template <class F>
  auto with_device(F&& f) {
    std::lock_guard lock(mutex_);
    return f(device_, now_s());
  }
  void pull_link() {
    std::lock_guard lock(mutex_);
    link_.close_master();
  }

 private:
  void run() {
    std::array<std::uint8_t, 512> buf{};
    while (!quit_) {
      const long n = link_.closed() ? -1 : link_.read_some(buf, std::chrono::microseconds(1000));
      if (n < 0) {
        // A pulled cable does not stop the device: its timers (channel list, watchdog)
        // run on and it stimulates until its watchdog expires.
        {
          std::lock_guard lock(mutex_);
          device_.tick(now_s());
          device_.take_output();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      std::lock_guard lock(mutex_);
      const double t = now_s();
      if (n > 0) {
        device_.receive(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), t);
      }
      device_.tick(t);
      const std::vector<std::uint8_t> out = device_.take_output();
      if (!out.empty() && !link_.closed()) link_.write_all(out);
    }
  }

  PtyLink link_;
  Device device_;
  std::chrono::steady_clock::time_point epoch_;
  base::PiMutex mutex_;
  std::atomic<bool> quit_{false};
  std::atomic<bool> realtime_{false};
  std::thread thread_;
};

using Rehastim2Emulator = EmulatorRunner<Rehastim2Device>;
using Rehastim1Emulator = EmulatorRunner<Rehastim1Device>;

}  // namespace fesctl::emulator
