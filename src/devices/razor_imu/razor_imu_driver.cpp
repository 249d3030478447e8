#include "fesctl/devices/razor_imu/razor_imu_driver.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/razor_imu/razor_ypr_codec.hpp"

namespace fesctl::devices {

namespace {
// Non-sample lines in a row after which the stream counts as faulted (a board in binary
// or calibration output): one second at 50 Hz.
constexpr std::uint32_t kBadLinesFault = 50;
}  // namespace

void RazorImuOptions::validate() const {
  SerialSettings s;
  s.baud = baud;
  try {
    s.validate();
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(fmt::format("baud = {}: not a serial speed", baud));
  }
  if (!(stale_ms > 0.0 && stale_ms <= 10'000.0)) {
    throw std::invalid_argument(fmt::format("stale_ms = {}: must be in (0, 10000]", stale_ms));
  }
}

RazorImuPitchSensor::RazorImuPitchSensor(const std::string& port, const RazorImuOptions& options)
    : options_(options), epoch_(std::chrono::steady_clock::now()) {
  options_.validate();
  SerialSettings s;
  s.baud = options_.baud;
  s.parity = Parity::none;  // 8N1, no handshake
  reader_ = std::make_unique<SerialLineReader>(port, s, static_cast<LineSink&>(*this));
  if (!reader_->write(kRazorStartCommands)) {
    throw std::runtime_error(fmt::format("razor_imu {}: cannot send the start commands", port));
  }
}

RazorImuPitchSensor::~RazorImuPitchSensor() { reader_.reset(); }

double RazorImuPitchSensor::now_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

void RazorImuPitchSensor::on_line(std::string_view line) noexcept {
  const std::optional<RazorYpr> ypr = decode_razor_ypr(line);
  if (!ypr) {
    bad_lines_.fetch_add(1, std::memory_order_relaxed);
    bad_in_a_row_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  bad_in_a_row_.store(0, std::memory_order_relaxed);
  pitch_deg_.store(options_.use_roll ? ypr->roll_deg : ypr->pitch_deg, std::memory_order_relaxed);
  received_s_.store(now_s(), std::memory_order_relaxed);
  sequence_.fetch_add(1, std::memory_order_release);
}

PitchSample RazorImuPitchSensor::read() noexcept {
  PitchSample s;
  s.sequence = sequence_.load(std::memory_order_acquire);
  s.pitch_deg = pitch_deg_.load(std::memory_order_relaxed);
  s.t_s = received_s_.load(std::memory_order_relaxed);
  s.valid = s.sequence > 0 && !faulted() && (now_s() - s.t_s) * 1000.0 <= options_.stale_ms;
  return s;
}

bool RazorImuPitchSensor::faulted() const noexcept {
  return !reader_->ok() || bad_in_a_row_.load(std::memory_order_relaxed) >= kBadLinesFault;
}

}  // namespace fesctl::devices
