// Fuzzes the ScienceMode2 streaming frame decoder and the message decoder with arbitrary
// byte streams. Invariants: no crash/UB, every delivered frame re-encodes to a frame that
// decodes to the same packet number, command and data.
#include <cstddef>
#include <cstdint>

#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/sm2_messages.hpp"

using namespace fesctl::devices::sm2;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder dec;
  for (std::size_t i = 0; i < size; ++i) {
    if (!dec.push(data[i])) continue;
    const Frame f = dec.frame();
    if (f.size > kMaxDataBytes) __builtin_trap();
    (void)decode(f);
    std::uint8_t buf[kMaxFrameBytes];
    const std::size_t n = encode_frame(f.packet_number, f.command, f.payload(), buf);
    if (n == 0) __builtin_trap();
    FrameDecoder again;
    bool got = false;
    for (std::size_t k = 0; k < n; ++k) got = again.push(buf[k]);
    if (!got || again.frame().command != f.command ||
        again.frame().packet_number != f.packet_number || again.frame().size != f.size) {
      __builtin_trap();
    }
    for (std::size_t k = 0; k < f.size; ++k) {
      if (again.frame().data[k] != f.data[k]) __builtin_trap();
    }
  }
  const DecoderCounters& c = dec.counters();
  if (c.frames > size) __builtin_trap();
  return 0;
}
