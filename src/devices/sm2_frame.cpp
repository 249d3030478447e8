#include "fesctl/devices/sm2_frame.hpp"

namespace fesctl::devices::sm2 {
namespace {

constexpr std::uint8_t crc8_step(std::uint8_t crc, std::uint8_t byte) noexcept {
  crc = static_cast<std::uint8_t>(crc ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x80u) != 0 ? static_cast<std::uint8_t>((crc << 1) ^ 0x07u)
                             : static_cast<std::uint8_t>(crc << 1);
  }
  return crc;
}

// The body may hold 255 stuffed bytes at most (one length byte).
constexpr std::size_t kMaxRawBody = 2 * (2 + kMaxDataBytes);

}  // namespace

std::uint8_t crc8(std::span<const std::uint8_t> bytes) noexcept {
  std::uint8_t crc = 0;
  for (std::uint8_t b : bytes) crc = crc8_step(crc, b);
  return crc;
}

std::size_t encode_frame(std::uint8_t packet_number, std::uint8_t command,
                         std::span<const std::uint8_t> data,
                         std::span<std::uint8_t> out) noexcept {
  if (data.size() > kMaxDataBytes) return 0;
  // Worst case needs 6 + 2 * (2 + n) bytes; demand that much so no bounds check is needed.
  const std::size_t worst = 6 + 2 * (2 + data.size());
  if (out.size() < worst) return 0;
  std::size_t n = 5;
  auto put = [&](std::uint8_t b) {
    if (is_special_byte(b)) {
      out[n++] = kStuffingByte;
      out[n++] = static_cast<std::uint8_t>(b ^ kStuffingKey);
    } else {
      out[n++] = b;
    }
  };
  put(packet_number);
  put(command);
  for (std::uint8_t b : data) put(b);
  const std::size_t body_length = n - 5;
  const std::uint8_t crc = crc8(out.subspan(5, body_length));
  out[0] = kStartByte;
  out[1] = kStuffingByte;
  out[2] = static_cast<std::uint8_t>(crc ^ kStuffingKey);
  out[3] = kStuffingByte;
  out[4] = static_cast<std::uint8_t>(static_cast<std::uint8_t>(body_length) ^ kStuffingKey);
  out[n++] = kStopByte;
  return n;
}

void FrameDecoder::reset() noexcept {
  state_ = State::idle;
  body_size_ = 0;
  raw_length_ = 0;
}

void FrameDecoder::begin_frame() noexcept {
  state_ = State::escape_crc;
  body_size_ = 0;
  raw_length_ = 0;
  running_crc_ = 0;
}

bool FrameDecoder::finish_frame() noexcept {
  state_ = State::idle;
  const bool length_ok = raw_length_ == expected_length_;
  if (!length_ok || running_crc_ != expected_crc_) {
    ++(length_ok ? counters_.crc_errors : counters_.length_errors);
    if (body_size_ >= 2) {
      rejected_ = {body_[0], body_[1]};
      rejected_transfer_ = true;
    }
    return false;
  }
  if (body_size_ < 2) {
    ++counters_.short_frames;
    return false;
  }
  frame_.packet_number = body_[0];
  frame_.command = body_[1];
  frame_.size = body_size_ - 2;
  for (std::size_t i = 0; i < frame_.size; ++i) frame_.data[i] = body_[i + 2];
  ++counters_.frames;
  return true;
}

bool FrameDecoder::push(std::uint8_t byte) noexcept {
  rejected_transfer_ = false;
  switch (state_) {
    case State::idle:
      if (byte == kStartByte) {
        begin_frame();
      } else {
        ++counters_.garbage_bytes;
      }
      return false;
    case State::escape_crc:
    case State::escape_length:
      if (byte != kStuffingByte) {
        ++counters_.header_errors;
        if (byte == kStartByte) {
          begin_frame();
        } else {
          state_ = State::idle;
        }
        return false;
      }
      state_ = state_ == State::escape_crc ? State::crc : State::length;
      return false;
    case State::crc:
      // Any byte is valid here, even F0/0F: crc^55 is always sent after an escape.
      expected_crc_ = static_cast<std::uint8_t>(byte ^ kStuffingKey);
      state_ = State::escape_length;
      return false;
    case State::length:
      expected_length_ = static_cast<std::uint8_t>(byte ^ kStuffingKey);
      state_ = State::body;
      return false;
    case State::body:
      if (byte == kStartByte) {
        ++counters_.aborted_frames;
        begin_frame();
        return false;
      }
      if (byte == kStopByte) return finish_frame();
      break;
    case State::body_escaped:
      if (byte == kStartByte) {
        ++counters_.bad_escapes;
        begin_frame();
        return false;
      }
      break;
  }
  // A body byte (raw, still stuffed): it counts for crc and length.
  if (raw_length_ >= kMaxRawBody) {
    ++counters_.overlong_frames;
    state_ = State::idle;
    return false;
  }
  running_crc_ = crc8_step(running_crc_, byte);
  ++raw_length_;
  if (state_ == State::body && byte == kStuffingByte) {
    state_ = State::body_escaped;
    return false;
  }
  std::uint8_t value = byte;
  if (state_ == State::body_escaped) {
    value = static_cast<std::uint8_t>(byte ^ kStuffingKey);
    state_ = State::body;
  }
  if (body_size_ >= body_.size()) {
    ++counters_.overlong_frames;
    state_ = State::idle;
    return false;
  }
  body_[body_size_++] = value;
  return false;
}

}  // namespace fesctl::devices::sm2
