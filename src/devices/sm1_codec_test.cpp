// ScienceMode1 codec and channel-list timing (thesis (5.30)-(5.31)).
//
// "PDF example" vectors are the worked examples of the ScienceMode (RehaStim) protocol
// document; "sm1ref.py" vectors come from a 15-line Python bit packer written from the
// document's field tables (fields MSB first, 7 bits per byte, marker bit on byte 0).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/devices/sm1_codec.hpp"

namespace fesctl::devices::sm1 {
namespace {

using Bytes = std::vector<std::uint8_t>;

template <class T>
std::string hex_of(const T& cmd) {
  std::array<std::uint8_t, kMaxCommandBytes> buf{};
  const std::size_t n = encode(cmd, buf);
  std::string s;
  char tmp[4];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(tmp, sizeof tmp, i ? " %02X" : "%02X", buf[i]);
    s += tmp;
  }
  return s;
}

TEST(Sm1Vectors, PdfInitExample) {
  // MT 98 (50 ms), GT 7 (5 ms), N 1, channels 1, 2, 5 with 5 low-frequency.
  EXPECT_EQ(hex_of(Init{1, 0x13, 0x10, 7, 98}), "94 44 62 00 70 62");
}

TEST(Sm1Vectors, PdfSinglePulseExampleAndAcks) {
  // channel 3 (index 2), 200 us, 120 mA; check = (2 + 200 + 120) mod 32 = 2.
  EXPECT_EQ(hex_of(SinglePulse{2, 200, 120}), "E2 21 48 78");
  EXPECT_EQ(encode_ack({Ident::single_pulse, true}), 0xC1);
  EXPECT_EQ(encode_ack({Ident::single_pulse, false}), 0xC0);
  std::array<std::uint8_t, 1> stop{};
  ASSERT_EQ(encode_stop(stop), 1u);
  EXPECT_EQ(stop[0], 0xC0);
}

TEST(Sm1Vectors, AgainstPythonReference) {
  Update u;
  u.count = 3;
  u.channels[0] = {0, 250, 20};
  u.channels[1] = {1, 300, 40};
  u.channels[2] = {2, 500, 126};
  EXPECT_EQ(hex_of(u), "B7 01 7A 14 22 2C 28 43 74 7E");  // check 23
  EXPECT_EQ(hex_of(Init{0, 0x0F, 0, 9, 98}), "88 03 60 01 10 62");
  EXPECT_EQ(hex_of(SinglePulse{7, 500, 126}), "F9 73 74 7E");
}

TEST(Sm1Encode, RejectsFieldsWiderThanTheirBits) {
  std::array<std::uint8_t, kMaxCommandBytes> buf{};
  EXPECT_EQ(encode(Init{8, 0, 0, 0, 0}, buf), 0u);
  EXPECT_EQ(encode(Init{0, 0, 0, 32, 0}, buf), 0u);
  EXPECT_EQ(encode(Init{0, 0, 0, 0, 2048}, buf), 0u);
  EXPECT_EQ(encode(SinglePulse{8, 0, 0}, buf), 0u);
  EXPECT_EQ(encode(SinglePulse{0, 512, 0}, buf), 0u);
  EXPECT_EQ(encode(SinglePulse{0, 0, 128}, buf), 0u);
  Update u;
  u.count = 1;
  u.channels[0] = {3, 0, 0};
  EXPECT_EQ(encode(u, buf), 0u);
}

TEST(Sm1Ack, DecodeEveryIdent) {
  for (int id = 0; id < 4; ++id) {
    for (bool ok : {false, true}) {
      Ack a{static_cast<Ident>(id), ok};
      Ack back;
      ASSERT_TRUE(decode_ack(encode_ack(a), back));
      EXPECT_EQ(back.ident, a.ident);
      EXPECT_EQ(back.ok, ok);
    }
  }
  Ack dummy;
  EXPECT_FALSE(decode_ack(0x94, dummy));  // an Init first byte is no ack
}

TEST(Sm1RoundTrip, EveryCommandThroughTheStreamingDecoder) {
  CommandDecoder dec;
  std::array<std::uint8_t, kMaxCommandBytes> buf{};
  auto feed = [&](std::size_t n) {
    int done = 0;
    for (std::size_t i = 0; i < n; ++i) done += dec.push(buf[i]) ? 1 : 0;
    return done;
  };
  // Init with all field extremes sets the update length (8 channels).
  const Init init{7, 0xFF, 0xA5, 31, 2047};
  ASSERT_EQ(feed(encode(init, buf)), 1);
  EXPECT_EQ(dec.command().ident, Ident::init);
  EXPECT_EQ(dec.command().init.n_factor, 7);
  EXPECT_EQ(dec.command().init.channel_stim, 0xFF);
  EXPECT_EQ(dec.command().init.channel_lf, 0xA5);
  EXPECT_EQ(dec.command().init.group_time_code, 31);
  EXPECT_EQ(dec.command().init.main_time_code, 2047);
  Update u;
  u.count = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    u.channels[i] = {static_cast<std::uint8_t>(i % 3), static_cast<std::uint16_t>(60 * i + 11),
                     static_cast<std::uint8_t>(15 * i + 2)};
  }
  ASSERT_EQ(feed(encode(u, buf)), 1);
  ASSERT_EQ(dec.command().ident, Ident::update);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(dec.command().update.channels[i].mode, u.channels[i].mode);
    EXPECT_EQ(dec.command().update.channels[i].pulse_width_us, u.channels[i].pulse_width_us);
    EXPECT_EQ(dec.command().update.channels[i].current_mA, u.channels[i].current_mA);
  }
  for (std::uint8_t ch = 0; ch < 8; ++ch) {
    const SinglePulse p{ch, static_cast<std::uint16_t>(511 - ch), static_cast<std::uint8_t>(127 - ch)};
    ASSERT_EQ(feed(encode(p, buf)), 1);
    EXPECT_EQ(dec.command().single_pulse.channel_index, ch);
    EXPECT_EQ(dec.command().single_pulse.pulse_width_us, p.pulse_width_us);
    EXPECT_EQ(dec.command().single_pulse.current_mA, p.current_mA);
  }
  ASSERT_EQ(feed(encode_stop(buf)), 1);
  EXPECT_EQ(dec.command().ident, Ident::stop);
  EXPECT_EQ(dec.counters().errors(), 0u);
}

TEST(Sm1Decoder, CountsChecksumStrayAndAbortedBytes) {
  CommandDecoder dec;
  std::array<std::uint8_t, kMaxCommandBytes> buf{};
  std::size_t n = encode(SinglePulse{2, 200, 120}, buf);
  buf[3] ^= 0x01;  // corrupt the current field
  for (std::size_t i = 0; i < n; ++i) EXPECT_FALSE(dec.push(buf[i]));
  Ident failed;
  ASSERT_TRUE(dec.checksum_failed(failed));
  EXPECT_EQ(failed, Ident::single_pulse);
  EXPECT_EQ(dec.counters().checksum_errors, 1u);
  EXPECT_FALSE(dec.push(0x11));  // continuation byte outside a command
  EXPECT_EQ(dec.counters().stray_bytes, 1u);
  n = encode(SinglePulse{2, 200, 120}, buf);
  EXPECT_FALSE(dec.push(buf[0]));
  EXPECT_FALSE(dec.push(buf[1]));
  for (std::size_t i = 0; i < n; ++i) dec.push(buf[i]);  // restarts: previous one aborted
  EXPECT_EQ(dec.counters().aborted_commands, 1u);
  EXPECT_EQ(dec.counters().commands, 1u);
  EXPECT_FALSE(dec.push(0xA0));  // an update before any init has no known length
  EXPECT_EQ(dec.counters().format_errors, 1u);
}

TEST(Sm1RealTime, EncodeAllocatesNothing) {
  std::array<std::uint8_t, kMaxCommandBytes> buf{};
  Update u;
  u.count = 4;
  std::size_t total = 0;
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    u.channels[k % 4].pulse_width_us = static_cast<std::uint16_t>(k * 5);
    total += encode(u, buf);
    total += encode(SinglePulse{1, 100, 20}, buf);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(total, 100u * (13u + 4u));
}

ChannelListConfig config(std::initializer_list<int> channels, double t1, double t2,
                         PulseMode n_pg = PulseMode::single) {
  ChannelListConfig c;
  for (int ch : channels) c.active[ch] = true;
  c.main_period_ms = t1;
  c.group_period_ms = t2;
  c.max_pulse_mode = n_pg;
  return c;
}

std::string message_of(const ChannelListConfig& c, bool sm1) {
  try {
    if (sm1) {
      check_sm1_channel_list(c);
    } else {
      check_sm2_channel_list(c);
    }
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ChannelListTiming, Sm1ThesisLimits) {
  // Thesis §5.5.1: all 8 channels -> t2 = 6 ms is the minimum (1.5 * 4);
  // doublets at t2 = 6 ms -> t1 >= 2 * 6 + 1.5 = 13.5 ms (74.1 Hz).
  const ChannelListCodes ok =
      check_sm1_channel_list(config({0, 1, 2, 3, 4, 5, 6, 7}, 13.5, 6.0, PulseMode::doublet));
  EXPECT_EQ(ok.main_time_code, 25);  // (13.5 - 1) / 0.5
  EXPECT_EQ(ok.group_time_code, 9);  // (6 - 1.5) / 0.5
  EXPECT_EQ(ok.active_mask, 0xFF);
  const std::string m530 =
      message_of(config({0, 1, 2, 3, 4, 5, 6, 7}, 50.0, 5.5), true);
  EXPECT_NE(m530.find("(5.30)"), std::string::npos) << m530;
  EXPECT_NE(m530.find("t2 = 5.5"), std::string::npos) << m530;
  const std::string m531 =
      message_of(config({0, 1, 2, 3, 4, 5, 6, 7}, 13.0, 6.0, PulseMode::doublet), true);
  EXPECT_NE(m531.find("(5.31)"), std::string::npos) << m531;
  EXPECT_NE(m531.find("13.5"), std::string::npos) << m531;
  // Module B alone with 3 channels: t2 >= 4.5 ms.
  EXPECT_EQ(message_of(config({4, 5, 6}, 20.0, 4.5), true), "");
  EXPECT_NE(message_of(config({4, 5, 6}, 20.0, 4.0), true).find("(5.30)"), std::string::npos);
  EXPECT_NE(message_of(config({0}, 20.25, 5.0), true).find("0.5 ms grid"), std::string::npos);
  EXPECT_NE(message_of(config({}, 20.0, 5.0), true).find("no active channel"),
            std::string::npos);
}

TEST(ChannelListTiming, Sm2FirmwareLimits) {
  // Digest §1.14: t2 = 8 ms -> code 13, t1 = 25 ms -> code 48.
  const ChannelListCodes c = check_sm2_channel_list(config({0, 1}, 25.0, 8.0, PulseMode::doublet));
  EXPECT_EQ(c.group_time_code, 13);
  EXPECT_EQ(c.main_time_code, 48);
  // Single pulses: t2 unused, sent as 8 ms.
  EXPECT_EQ(check_sm2_channel_list(config({0}, 50.0, 5.0)).group_time_code, 13);
  EXPECT_NE(message_of(config({0}, 50.0, 5.0, PulseMode::doublet), false).find("8..129"),
            std::string::npos);
  EXPECT_NE(message_of(config({0}, 20.0, 8.0, PulseMode::triplet), false).find("n_pg"),
            std::string::npos);
  EXPECT_NE(message_of(config({0}, 7.5, 8.0), false).find("8..1025"), std::string::npos);
  ChannelListConfig one_shot = config({2}, 50.0, 8.0);
  one_shot.one_shot = true;
  EXPECT_EQ(check_sm2_channel_list(one_shot).main_time_code, 0);
}

}  // namespace
}  // namespace fesctl::devices::sm1
