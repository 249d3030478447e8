#include "fesctl/devices/sm1_codec.hpp"

namespace fesctl::devices::sm1 {
namespace {

// Packs fields MSB first into 7-bit groups; byte 0 gets the marker bit 7.
class BitWriter {
 public:
  explicit BitWriter(std::span<std::uint8_t> out) noexcept : out_(out) {}
  void put(unsigned value, int bits) noexcept {
    for (int i = bits - 1; i >= 0; --i) {
      const std::size_t byte = bit_ / 7;
      const int pos = 6 - static_cast<int>(bit_ % 7);
      if (bit_ % 7 == 0) out_[byte] = byte == 0 ? 0x80 : 0x00;
      if ((value >> i) & 1u) out_[byte] = static_cast<std::uint8_t>(out_[byte] | (1u << pos));
      ++bit_;
    }
  }
  std::size_t bytes() const noexcept { return (bit_ + 6) / 7; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t bit_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> in) noexcept : in_(in) {}
  unsigned get(int bits) noexcept {
    unsigned v = 0;
    for (int i = 0; i < bits; ++i) {
      const std::size_t byte = bit_ / 7;
      const int pos = 6 - static_cast<int>(bit_ % 7);
      v = (v << 1) | ((in_[byte] >> pos) & 1u);
      ++bit_;
    }
    return v;
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t bit_ = 0;
};

constexpr bool fits(unsigned v, int bits) noexcept { return v < (1u << bits); }

unsigned init_check(const Init& i) noexcept {
  return (i.n_factor + i.channel_stim + i.channel_lf + i.group_time_code + i.main_time_code) % 8u;
}
unsigned update_check(const Update& u) noexcept {
  unsigned sum = 0;
  for (std::size_t c = 0; c < u.count; ++c) {
    sum += u.channels[c].mode + u.channels[c].pulse_width_us + u.channels[c].current_mA;
  }
  return sum % 32u;
}
unsigned pulse_check(const SinglePulse& p) noexcept {
  return (p.channel_index + p.pulse_width_us + p.current_mA) % 32u;
}

int popcount8(std::uint8_t v) noexcept {
  int n = 0;
  for (int i = 0; i < 8; ++i) n += (v >> i) & 1;
  return n;
}

}  // namespace

std::size_t encode(const Init& init, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kInitBytes || !fits(init.n_factor, 3) || !fits(init.group_time_code, 5) ||
      !fits(init.main_time_code, 11)) {
    return 0;
  }
  BitWriter w(out);
  w.put(static_cast<unsigned>(Ident::init), 2);
  w.put(init_check(init), 3);
  w.put(init.n_factor, 3);
  w.put(init.channel_stim, 8);
  w.put(init.channel_lf, 8);
  w.put(0, 2);
  w.put(init.group_time_code, 5);
  w.put(init.main_time_code, 11);
  return w.bytes();
}

std::size_t encode(const Update& update, std::span<std::uint8_t> out) noexcept {
  if (update.count > kMaxStimChannels || out.size() < 1 + 3 * std::size_t{update.count}) return 0;
  for (std::size_t c = 0; c < update.count; ++c) {
    const ChannelUpdate& ch = update.channels[c];
    if (ch.mode > 2 || !fits(ch.pulse_width_us, 9) || !fits(ch.current_mA, 7)) return 0;
  }
  BitWriter w(out);
  w.put(static_cast<unsigned>(Ident::update), 2);
  w.put(update_check(update), 5);
  for (std::size_t c = 0; c < update.count; ++c) {
    const ChannelUpdate& ch = update.channels[c];
    w.put(ch.mode, 2);
    w.put(0, 3);
    w.put(ch.pulse_width_us, 9);
    w.put(ch.current_mA, 7);
  }
  return w.bytes();
}

std::size_t encode(const SinglePulse& pulse, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kSinglePulseBytes || !fits(pulse.channel_index, 3) ||
      !fits(pulse.pulse_width_us, 9) || !fits(pulse.current_mA, 7)) {
    return 0;
  }
  BitWriter w(out);
  w.put(static_cast<unsigned>(Ident::single_pulse), 2);
  w.put(pulse_check(pulse), 5);
  w.put(pulse.channel_index, 3);
  w.put(0, 2);
  w.put(pulse.pulse_width_us, 9);
  w.put(pulse.current_mA, 7);
  return w.bytes();
}

std::size_t encode_stop(std::span<std::uint8_t> out) noexcept {
  if (out.empty()) return 0;
  out[0] = kStopByte;
  return 1;
}

std::uint8_t encode_ack(Ack ack) noexcept {
  return static_cast<std::uint8_t>((static_cast<unsigned>(ack.ident) << 6) | (ack.ok ? 1u : 0u));
}

bool decode_ack(std::uint8_t byte, Ack& ack) noexcept {
  if ((byte & 0x3Eu) != 0) return false;
  ack.ident = static_cast<Ident>(byte >> 6);
  ack.ok = (byte & 1u) != 0;
  return true;
}

void CommandDecoder::set_update_channels(int count) noexcept {
  update_channels_ = count < 0 ? 0 : (count > kMaxStimChannels ? kMaxStimChannels : count);
}

bool CommandDecoder::checksum_failed(Ident& ident) const noexcept {
  if (!last_failed_) return false;
  ident = last_failed_ident_;
  return true;
}

bool CommandDecoder::push(std::uint8_t byte) noexcept {
  last_failed_ = false;
  if ((byte & 0x80u) != 0) {
    if (size_ != 0) ++counters_.aborted_commands;
    size_ = 0;
    buf_[size_++] = byte;
    switch (static_cast<Ident>((byte >> 5) & 3u)) {
      case Ident::init: expected_ = kInitBytes; break;
      case Ident::update:
        if (update_channels_ == 0) {
          ++counters_.format_errors;  // no channel list initialised: length unknown
          size_ = 0;
          return false;
        }
        expected_ = 1 + 3 * static_cast<std::size_t>(update_channels_);
        break;
      case Ident::stop: expected_ = 1; break;
      case Ident::single_pulse: expected_ = kSinglePulseBytes; break;
    }
  } else {
    if (size_ == 0) {
      ++counters_.stray_bytes;
      return false;
    }
    buf_[size_++] = byte;
  }
  if (size_ < expected_) return false;
  size_ = 0;
  return finish();
}

bool CommandDecoder::finish() noexcept {
  const std::span<const std::uint8_t> in(buf_.data(), expected_);
  BitReader r(in);
  const Ident ident = static_cast<Ident>(r.get(2));
  const unsigned check = r.get(ident == Ident::init ? 3 : 5);
  Command c;
  c.ident = ident;
  unsigned expected_check = 0;
  switch (ident) {
    case Ident::init:
      c.init.n_factor = static_cast<std::uint8_t>(r.get(3));
      c.init.channel_stim = static_cast<std::uint8_t>(r.get(8));
      c.init.channel_lf = static_cast<std::uint8_t>(r.get(8));
      (void)r.get(2);
      c.init.group_time_code = static_cast<std::uint8_t>(r.get(5));
      c.init.main_time_code = static_cast<std::uint16_t>(r.get(11));
      expected_check = init_check(c.init);
      break;
    case Ident::update:
      c.update.count = static_cast<std::uint8_t>(update_channels_);
      for (std::size_t i = 0; i < c.update.count; ++i) {
        ChannelUpdate& ch = c.update.channels[i];
        ch.mode = static_cast<std::uint8_t>(r.get(2));
        (void)r.get(3);
        ch.pulse_width_us = static_cast<std::uint16_t>(r.get(9));
        ch.current_mA = static_cast<std::uint8_t>(r.get(7));
      }
      expected_check = update_check(c.update);
      break;
    case Ident::stop:
      if (check != 0) {
        ++counters_.format_errors;
        return false;
      }
      break;
    case Ident::single_pulse:
      c.single_pulse.channel_index = static_cast<std::uint8_t>(r.get(3));
      (void)r.get(2);
      c.single_pulse.pulse_width_us = static_cast<std::uint16_t>(r.get(9));
      c.single_pulse.current_mA = static_cast<std::uint8_t>(r.get(7));
      expected_check = pulse_check(c.single_pulse);
      break;
  }
  if (check != expected_check) {
    ++counters_.checksum_errors;
    last_failed_ = true;
    last_failed_ident_ = ident;
    return false;
  }
  if (ident == Ident::init) set_update_channels(popcount8(c.init.channel_stim));
  command_ = c;
  ++counters_.commands;
  return true;
}

std::string_view to_string(Ident ident) noexcept {
  switch (ident) {
    case Ident::init: return "channel-list init";
    case Ident::update: return "channel-list update";
    case Ident::stop: return "channel-list stop";
    case Ident::single_pulse: return "single pulse";
  }
  return "unknown";
}

}  // namespace fesctl::devices::sm1
