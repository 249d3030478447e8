#include "fesctl/devices/arduino_dial/arduino_dial_driver.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/arduino_dial/analog_line_codec.hpp"

namespace fesctl::devices {

void ArduinoDialOptions::validate() const {
  SerialSettings s;
  s.baud = baud;
  try {
    s.validate();
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(fmt::format("baud = {}: not a serial speed", baud));
  }
  if (full_scale < 1 || full_scale > 1'000'000) {
    throw std::invalid_argument(fmt::format("full_scale = {}: must be in [1, 1000000]", full_scale));
  }
  if (!(stale_ms > 0.0 && stale_ms <= 10'000.0)) {
    throw std::invalid_argument(fmt::format("stale_ms = {}: must be in (0, 10000]", stale_ms));
  }
}

ArduinoDial::ArduinoDial(const std::string& port, const ArduinoDialOptions& options)
    : options_(options), epoch_(std::chrono::steady_clock::now()) {
  options_.validate();
  SerialSettings s;
  s.baud = options_.baud;
  s.parity = Parity::none;  // 8N1, no handshake
  reader_ = std::make_unique<SerialLineReader>(port, s, static_cast<LineSink&>(*this));
}

ArduinoDial::~ArduinoDial() { reader_.reset(); }

double ArduinoDial::now_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

void ArduinoDial::on_line(std::string_view line) noexcept {
  const std::optional<int> v = decode_analog_line(line, options_.full_scale);
  if (!v) {
    bad_lines_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  fraction_.store(static_cast<double>(*v) / options_.full_scale, std::memory_order_relaxed);
  received_s_.store(now_s(), std::memory_order_relaxed);
  readings_.fetch_add(1, std::memory_order_release);
}

bool ArduinoDial::fresh() const noexcept {
  return readings_.load(std::memory_order_acquire) > 0 &&
         (now_s() - received_s_.load(std::memory_order_relaxed)) * 1000.0 <= options_.stale_ms;
}

bool ArduinoDial::faulted() const noexcept { return !reader_->ok() || (readings() > 0 && !fresh()); }

double ArduinoDial::intensity() const noexcept {
  if (!reader_->ok() || !fresh()) return 0.0;  // a silent dial stimulates nothing
  return fraction_.load(std::memory_order_relaxed);
}

}  // namespace fesctl::devices
