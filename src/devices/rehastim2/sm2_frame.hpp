#pragma once
// ScienceMode2 (RehaStim2) framing: start/stop bytes, byte stuffing, CRC-8 and length.
//
// Wire layout (HASOMED "ScienceMode2 - Description and Protocol" v1.24, §3):
//
//   F0 | 81 crc^55 | 81 len^55 | body... | 0F
//
// body = packet number, command id, command data, each byte that equals a special value
// (F0 start, 0F stop, 81 stuffing byte) replaced by 81 followed by value^55.
// crc = CRC-8 (poly 0x07, init 0, unreflected, no final XOR) over the *stuffed* body and
// len = number of stuffed body bytes; both are always sent as an escape pair.
//
// Everything here is allocation-free and noexcept: encode into caller buffers, decode one
// byte at a time.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace fesctl::devices::sm2 {

inline constexpr std::uint8_t kStartByte = 0xF0;
inline constexpr std::uint8_t kStopByte = 0x0F;
inline constexpr std::uint8_t kStuffingByte = 0x81;
inline constexpr std::uint8_t kStuffingKey = 0x55;
/// The protocol allows < 61 data bytes; the decoder accepts up to 64.
inline constexpr std::size_t kMaxDataBytes = 64;
/// Worst case on the wire: 6 header/trailer bytes plus a fully stuffed body.
inline constexpr std::size_t kMaxFrameBytes = 6 + 2 * (2 + kMaxDataBytes);

/// True for the bytes that must be escaped inside the body (F0, 0F, 81).
constexpr bool is_special_byte(std::uint8_t b) noexcept {
  return b == kStartByte || b == kStopByte || b == kStuffingByte;
}

/// CRC-8, polynomial x^8+x^2+x+1 (0x07), init 0x00, no reflection, no final XOR.
/// Check value: crc8("123456789") = 0xF4.
std::uint8_t crc8(std::span<const std::uint8_t> bytes) noexcept;

/// Encodes one frame into `out`. Returns the number of bytes written, or 0 when
/// `data` exceeds kMaxDataBytes or `out` is too small (use kMaxFrameBytes).
std::size_t encode_frame(std::uint8_t packet_number, std::uint8_t command,
                         std::span<const std::uint8_t> data,
                         std::span<std::uint8_t> out) noexcept;

/// One verified frame, unstuffed.
struct Frame {
  std::uint8_t packet_number = 0;
  std::uint8_t command = 0;
  std::array<std::uint8_t, kMaxDataBytes> data{};
  std::size_t size = 0;  ///< number of valid bytes in data
  std::span<const std::uint8_t> payload() const noexcept { return {data.data(), size}; }
};

/// Every kind of reception error, counted (never thrown).
struct DecoderCounters {
  std::uint64_t frames = 0;          ///< verified frames delivered
  std::uint64_t garbage_bytes = 0;   ///< bytes outside any frame
  std::uint64_t header_errors = 0;   ///< F0 not followed by the 81-escaped crc/length
  std::uint64_t crc_errors = 0;      ///< checksum mismatch
  std::uint64_t length_errors = 0;   ///< length byte differs from the stuffed body size
  std::uint64_t aborted_frames = 0;  ///< a new start byte arrived before the stop byte
  std::uint64_t overlong_frames = 0; ///< body longer than the protocol allows
  std::uint64_t bad_escapes = 0;     ///< 81 followed by a start byte inside the body
  std::uint64_t short_frames = 0;    ///< body without packet number and command
  std::uint64_t errors() const noexcept {
    return header_errors + crc_errors + length_errors + aborted_frames + overlong_frames +
           bad_escapes + short_frames;
  }
};

/// Packet number and command id of a complete frame dropped for a checksum or length
/// mismatch (ScienceMode2 §5.2: the device answers such a frame with a transfer-error Ack).
struct RejectedFrame {
  std::uint8_t packet_number = 0;
  std::uint8_t command = 0;
};

/// Streaming decoder: feed bytes as they arrive; it resynchronises on the next start byte
/// after any error.
class FrameDecoder {
 public:
  /// Returns true when `byte` completed a verified frame (then read frame()).
  bool push(std::uint8_t byte) noexcept;
  const Frame& frame() const noexcept { return frame_; }
  const DecoderCounters& counters() const noexcept { return counters_; }
  /// True when the last push() closed a frame that failed its checksum or length check but
  /// still held a packet number and command id (then read rejected()).
  bool rejected_transfer() const noexcept { return rejected_transfer_; }
  const RejectedFrame& rejected() const noexcept { return rejected_; }
  void reset() noexcept;

 private:
  enum class State : std::uint8_t { idle, escape_crc, crc, escape_length, length, body, body_escaped };
  void begin_frame() noexcept;
  bool finish_frame() noexcept;

  State state_ = State::idle;
  std::uint8_t expected_crc_ = 0;
  std::uint8_t expected_length_ = 0;
  std::uint8_t running_crc_ = 0;
  std::size_t raw_length_ = 0;
  std::array<std::uint8_t, 2 + kMaxDataBytes> body_{};
  std::size_t body_size_ = 0;
  Frame frame_{};
  RejectedFrame rejected_{};
  bool rejected_transfer_ = false;
  DecoderCounters counters_{};
};

}  // namespace fesctl::devices::sm2
