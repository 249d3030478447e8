#include "fesctl/devices/serial_line_reader.hpp"

#include <chrono>
#include <cstdint>
#include <span>

namespace fesctl::devices {

SerialLineReader::SerialLineReader(const std::string& path, const SerialSettings& settings, LineSink& sink)
    : port_(std::make_unique<SerialPort>(path, settings)), sink_(sink), thread_([this] { run(); }) {}

SerialLineReader::~SerialLineReader() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();  // the read waits at most 20 ms
}

bool SerialLineReader::write(std::string_view text) noexcept {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  return port_->write_all(std::span<const std::uint8_t>(bytes, text.size()));
}

void SerialLineReader::run() noexcept {
  std::array<std::uint8_t, 256> buffer{};
  while (!stop_.load(std::memory_order_acquire)) {
    const long n = port_->read_some(buffer, std::chrono::milliseconds(20));
    if (n < 0) {
      ok_.store(false, std::memory_order_release);
      return;
    }
    for (long i = 0; i < n; ++i) {
      const char c = static_cast<char>(buffer[static_cast<std::size_t>(i)]);
      if (c == '\n' || c == '\r') {
        if (overflow_) {
          overlong_.fetch_add(1, std::memory_order_relaxed);
        } else if (length_ > 0) {
          sink_.on_line(std::string_view(line_.data(), length_));
        }
        length_ = 0;
        overflow_ = false;
      } else if (length_ < line_.size()) {
        line_[length_++] = c;
      } else {
        overflow_ = true;  // dropped whole at its end
      }
    }
  }
}

}  // namespace fesctl::devices
