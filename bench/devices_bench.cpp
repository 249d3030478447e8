// Protocol codec costs: what one stimulation period's encoding and one received packet's
// decoding take (ScienceMode2 StartChannelListMode for 8 channels, ActualValues; SM1 update).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

#include "fesctl/devices/sm1_codec.hpp"
#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/sm2_messages.hpp"

namespace sm2 = fesctl::devices::sm2;
namespace sm1 = fesctl::devices::sm1;

static void BM_Sm2EncodeStartChannelList8(benchmark::State& state) {
  sm2::StartChannelList m;
  m.count = 8;
  for (std::uint8_t i = 0; i < 8; ++i) m.channels[i] = {0, static_cast<std::uint16_t>(200 + i), 40};
  std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
  std::uint8_t pn = 0;
  for (auto _ : state) {
    m.channels[0].pulse_width_us = static_cast<std::uint16_t>(100 + pn);
    benchmark::DoNotOptimize(sm2::encode(pn++, m, buf));
  }
}
BENCHMARK(BM_Sm2EncodeStartChannelList8);

static void BM_Sm2DecodeActualValuesStream(benchmark::State& state) {
  std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
  const std::size_t n = sm2::encode(7, sm2::ActualValues{270, -35, 123}, buf);
  sm2::FrameDecoder dec;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      if (dec.push(buf[i])) benchmark::DoNotOptimize(sm2::decode(dec.frame()));
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_Sm2DecodeActualValuesStream);

static void BM_Sm1EncodeUpdate8(benchmark::State& state) {
  sm1::Update u;
  u.count = 8;
  for (std::uint8_t i = 0; i < 8; ++i) u.channels[i] = {0, static_cast<std::uint16_t>(200 + i), 40};
  std::array<std::uint8_t, sm1::kMaxCommandBytes> buf{};
  for (auto _ : state) {
    u.channels[0].current_mA = static_cast<std::uint8_t>(u.channels[0].current_mA ^ 2);
    benchmark::DoNotOptimize(sm1::encode(u, buf));
  }
}
BENCHMARK(BM_Sm1EncodeUpdate8);
