// Fuzzes the ScienceMode2 message layer: input byte 0 = packet number, byte 1 = command
// id, the rest = command data. Invariant: a frame that decodes without error re-encodes
// (encode(decode(frame))) to exactly the same command and data bytes.
#include <cstddef>
#include <cstdint>

#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/sm2_messages.hpp"

using namespace fesctl::devices::sm2;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2 || size - 2 > kMaxDataBytes) return 0;
  Frame f;
  f.packet_number = data[0];
  f.command = data[1];
  f.size = size - 2;
  for (std::size_t i = 0; i < f.size; ++i) f.data[i] = data[i + 2];
  const Decoded d = decode(f);
  if (d.error != DecodeError::none) return 0;
  std::uint8_t buf[kMaxFrameBytes];
  const std::size_t n = encode(d.packet_number, d.message, buf);
  if (n == 0) __builtin_trap();
  FrameDecoder dec;
  bool got = false;
  for (std::size_t k = 0; k < n; ++k) got = dec.push(buf[k]);
  if (!got) __builtin_trap();
  const Frame& g = dec.frame();
  if (g.command != f.command || g.packet_number != f.packet_number || g.size != f.size) {
    __builtin_trap();
  }
  for (std::size_t k = 0; k < f.size; ++k) {
    if (g.data[k] != f.data[k]) __builtin_trap();
  }
  return 0;
}
