// Fuzzes the ScienceMode1 command decoder: input byte 0 selects the update channel count
// (0..8), the rest is the byte stream. Invariant: a command with a valid checksum
// re-encodes to a command that decodes to the same fields; ack decoding never crashes.
#include <array>
#include <cstddef>
#include <cstdint>

#include "fesctl/devices/sm1_codec.hpp"

using namespace fesctl::devices::sm1;

namespace {
bool same(const Command& a, const Command& b) {
  if (a.ident != b.ident) return false;
  switch (a.ident) {
    case Ident::init:
      return a.init.n_factor == b.init.n_factor && a.init.channel_stim == b.init.channel_stim &&
             a.init.channel_lf == b.init.channel_lf &&
             a.init.group_time_code == b.init.group_time_code &&
             a.init.main_time_code == b.init.main_time_code;
    case Ident::update:
      if (a.update.count != b.update.count) return false;
      for (std::size_t i = 0; i < a.update.count; ++i) {
        const ChannelUpdate& x = a.update.channels[i];
        const ChannelUpdate& y = b.update.channels[i];
        if (x.mode != y.mode || x.pulse_width_us != y.pulse_width_us ||
            x.current_mA != y.current_mA) {
          return false;
        }
      }
      return true;
    case Ident::stop: return true;
    case Ident::single_pulse:
      return a.single_pulse.channel_index == b.single_pulse.channel_index &&
             a.single_pulse.pulse_width_us == b.single_pulse.pulse_width_us &&
             a.single_pulse.current_mA == b.single_pulse.current_mA;
  }
  return false;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  CommandDecoder dec;
  dec.set_update_channels(data[0] % 9);
  for (std::size_t i = 1; i < size; ++i) {
    Ack ack;
    (void)decode_ack(data[i], ack);
    if (!dec.push(data[i])) continue;
    const Command c = dec.command();
    std::array<std::uint8_t, kMaxCommandBytes> buf{};
    std::size_t n = 0;
    switch (c.ident) {
      case Ident::init: n = encode(c.init, buf); break;
      case Ident::update:
        // Mode 3 is representable in the bits but invalid; the encoder refuses it.
        n = encode(c.update, buf);
        if (n == 0) continue;
        break;
      case Ident::stop: n = encode_stop(buf); break;
      case Ident::single_pulse: n = encode(c.single_pulse, buf); break;
    }
    if (n == 0) __builtin_trap();
    CommandDecoder again;
    again.set_update_channels(c.update.count);
    bool got = false;
    for (std::size_t k = 0; k < n; ++k) got = again.push(buf[k]);
    if (!got || !same(c, again.command())) __builtin_trap();
  }
  return 0;
}
