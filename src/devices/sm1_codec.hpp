#pragma once
// ScienceMode1 (RehaStim, the stimulator generation of the thesis, §5.5) codec.
//
// No framing bytes, no stuffing, no packet numbers: the first byte of a command has bit 7
// set, every following byte has bit 7 clear and carries 7 payload bits; fields are packed
// MSB first across byte boundaries ("ScienceMode - RehaStim Stimulation Device,
// Description and Protocol", 2009). Bit layouts after the marker bit:
//
//   Init (6 bytes)         Ident 00 | Check(3) | N(3) | Stim(8) | Lf(8) | x(2) | GT(5) | MT(11)
//   Update (1+3n bytes)    Ident 01 | Check(5) | n x [ Mode(2) | x(3) | PW(9) | I(7) ]
//   Stop (1 byte)          Ident 10 | 00000                                  -> C0
//   Single pulse (4 bytes) Ident 11 | Check(5) | Ch(3) | x(2) | PW(9) | I(7)
//
// Check = sum of the field values mod 8 (init) or mod 32 (update, single pulse).
// t2 = GT * 0.5 ms + 1.5 ms, t1 = MT * 0.5 ms + 1 ms. The acknowledge is one byte:
// bits 7-6 = Ident of the acknowledged command, bit 0 = 1 ok / 0 error.
// All functions are allocation-free and noexcept.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices::sm1 {

enum class Ident : std::uint8_t { init = 0, update = 1, stop = 2, single_pulse = 3 };
std::string_view to_string(Ident ident) noexcept;

inline constexpr std::size_t kInitBytes = 6;
inline constexpr std::size_t kSinglePulseBytes = 4;
inline constexpr std::size_t kMaxCommandBytes = 1 + 3 * kMaxStimChannels;
inline constexpr std::uint8_t kStopByte = 0xC0;

// Device ranges (document §2; thesis §5.5.1).
inline constexpr int kMaxCurrent_mA = 126;     ///< 0..126 mA in 2 mA steps
inline constexpr int kMaxPulseWidth_us = 500;  ///< 0 or 10..500 us
inline constexpr int kMinPulseWidth_us = 10;

struct Init {
  std::uint8_t n_factor = 0;          ///< 3 bits: LF channels skip n periods
  std::uint8_t channel_stim = 0;      ///< bit0 = channel 1
  std::uint8_t channel_lf = 0;        ///< bit0 = channel 1 (only where also in Stim)
  std::uint8_t group_time_code = 0;   ///< 5 bits, t2 = GT * 0.5 ms + 1.5 ms
  std::uint16_t main_time_code = 0;   ///< 11 bits, t1 = MT * 0.5 ms + 1 ms
};

struct ChannelUpdate {
  std::uint8_t mode = 0;  ///< 0 single, 1 doublet, 2 triplet
  std::uint16_t pulse_width_us = 0;  ///< 9 bits
  std::uint8_t current_mA = 0;       ///< 7 bits
};

struct Update {
  std::uint8_t count = 0;  ///< active channels, ascending channel order
  std::array<ChannelUpdate, kMaxStimChannels> channels{};
};

struct SinglePulse {
  std::uint8_t channel_index = 0;  ///< 0 = channel 1 ... 7 = channel 8
  std::uint16_t pulse_width_us = 0;
  std::uint8_t current_mA = 0;
};

/// Encoders return the bytes written, 0 when a field does not fit its bit width or `out`
/// is too small.
std::size_t encode(const Init& init, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const Update& update, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const SinglePulse& pulse, std::span<std::uint8_t> out) noexcept;
std::size_t encode_stop(std::span<std::uint8_t> out) noexcept;

struct Ack {
  Ident ident = Ident::init;
  bool ok = false;
};
std::uint8_t encode_ack(Ack ack) noexcept;
/// False when `byte` is not an acknowledge (bits 5-1 must be clear).
bool decode_ack(std::uint8_t byte, Ack& ack) noexcept;

/// One decoded command (device side).
struct Command {
  Ident ident = Ident::stop;
  Init init{};
  Update update{};
  SinglePulse single_pulse{};
};

struct DecoderCounters {
  std::uint64_t commands = 0;        ///< commands with a valid checksum
  std::uint64_t checksum_errors = 0;
  std::uint64_t stray_bytes = 0;     ///< continuation bytes outside a command
  std::uint64_t aborted_commands = 0;///< a new first byte before the command was complete
  std::uint64_t format_errors = 0;   ///< non-zero check bits in Stop, update without init
  std::uint64_t errors() const noexcept {
    return checksum_errors + aborted_commands + format_errors;
  }
};

/// Streaming command decoder. An Update's length depends on the channel count of the last
/// Init, so the device side tells the decoder (set_update_channels) after accepting one.
class CommandDecoder {
 public:
  void set_update_channels(int count) noexcept;
  /// Returns true when `byte` completed a command with a valid checksum.
  /// A completed command with a bad checksum is reported through `checksum_failed()`.
  bool push(std::uint8_t byte) noexcept;
  const Command& command() const noexcept { return command_; }
  /// The Ident of the last command that completed with a checksum error (to NACK it).
  bool checksum_failed(Ident& ident) const noexcept;
  const DecoderCounters& counters() const noexcept { return counters_; }

 private:
  bool finish() noexcept;
  std::array<std::uint8_t, kMaxCommandBytes> buf_{};
  std::size_t size_ = 0;
  std::size_t expected_ = 0;
  int update_channels_ = 0;
  bool last_failed_ = false;
  Ident last_failed_ident_ = Ident::init;
  Command command_{};
  DecoderCounters counters_{};
};

}  // namespace fesctl::devices::sm1
