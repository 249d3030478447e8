#pragma once
// A text stream on a serial port, one line at a time (the Razor IMU's "#YPR=" lines, the
// Arduino potentiometer's numbers): a thread reads the port and hands each complete line
// (without CR/LF) to a LineSink. A line longer than the buffer is dropped whole and
// counted. The thread allocates nothing after construction; the sink is called on it.
#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "fesctl/devices/serial_port.hpp"

namespace fesctl::devices {

class LineSink {
 public:
  virtual ~LineSink() = default;
  /// One line, without its end; called on the reader's thread.
  virtual void on_line(std::string_view line) noexcept = 0;
};

class SerialLineReader {
 public:
  static constexpr std::size_t kMaxLine = 120;
  /// Opens the port (std::runtime_error naming it) and starts the thread.
  SerialLineReader(const std::string& path, const SerialSettings& settings, LineSink& sink);
  ~SerialLineReader();
  SerialLineReader(const SerialLineReader&) = delete;
  SerialLineReader& operator=(const SerialLineReader&) = delete;

  /// False once the port is gone (cable pulled).
  bool ok() const noexcept { return ok_.load(std::memory_order_acquire); }
  std::size_t overlong_lines() const noexcept { return overlong_.load(std::memory_order_relaxed); }
  /// Bytes to the device (e.g. a request); false when the port is gone.
  bool write(std::string_view text) noexcept;

 private:
  void run() noexcept;
  std::unique_ptr<SerialPort> port_;
  LineSink& sink_;
  std::array<char, kMaxLine> line_{};
  std::size_t length_ = 0;
  bool overflow_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ok_{true};
  std::atomic<std::size_t> overlong_{0};
  std::thread thread_;
};

}  // namespace fesctl::devices
