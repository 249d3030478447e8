// ScienceMode2 codec: byte-exact vectors, round trips, decoder robustness.
//
// Vectors marked "§1.14" are the protocol digest's test vectors (computed from the
// ScienceMode2 v1.24 rules, cross-checked there with an independent implementation).
// Vectors marked "ref.py" were produced by a 20-line Python reference written directly
// from the protocol text (crc8 bit loop, stuff F0/0F/81, header escapes), independent of
// this C++ code.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/sm2_messages.hpp"

namespace fesctl::devices::sm2 {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes enc(std::uint8_t pn, const Message& m) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  const std::size_t n = encode(pn, m, buf);
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

std::string hex(const Bytes& b) {
  std::string s;
  char tmp[4];
  for (std::size_t i = 0; i < b.size(); ++i) {
    std::snprintf(tmp, sizeof tmp, i ? " %02X" : "%02X", b[i]);
    s += tmp;
  }
  return s;
}

// (push_back loop: g++ 12 warns falsely on vector::insert with -O3 -Warray-bounds)
void append(Bytes& to, const Bytes& from) {
  for (std::uint8_t b : from) to.push_back(b);
}

// Decodes a byte stream, returning every decoded message.
std::vector<Decoded> decode_all(const Bytes& stream, FrameDecoder& dec) {
  std::vector<Decoded> out;
  for (std::uint8_t b : stream) {
    if (dec.push(b)) out.push_back(decode(dec.frame()));
  }
  return out;
}

TEST(Sm2Crc, CheckValueOf123456789) {
  const std::string s = "123456789";
  const Bytes b(s.begin(), s.end());
  EXPECT_EQ(crc8(b), 0xF4);  // CRC-8/SMBUS check value (§1.4)
}

TEST(Sm2Vectors, DigestSection1_14) {
  EXPECT_EQ(hex(enc(0, EmptyCommand{Command::watchdog})), "F0 81 49 81 57 00 04 0F");
  EXPECT_EQ(hex(enc(0, ResultPacket{Command::init_ack, Result::ok})),
            "F0 81 7F 81 56 00 02 00 0F");
  EXPECT_EQ(hex(enc(1, EmptyCommand{Command::get_stimulation_mode})),
            "F0 81 76 81 57 01 0A 0F");
  // LF 0, channels 1+2, no LF channels, t2 = 8 ms (code 13), t1 = 25 ms (code 48).
  EXPECT_EQ(hex(enc(2, InitChannelList{0, 0x03, 0x00, 13, 48, 0})),
            "F0 81 1E 81 5C 02 1E 00 03 00 0D 00 30 00 0F");
  StartChannelList start;
  start.count = 2;
  start.channels[0] = {0, 250, 20};
  start.channels[1] = {0, 300, 25};
  EXPECT_EQ(hex(enc(3, start)), "F0 81 09 81 5F 03 20 00 00 FA 14 00 01 2C 19 0F");
  EXPECT_EQ(hex(enc(4, EmptyCommand{Command::stop_channel_list_mode})),
            "F0 81 EF 81 57 04 22 0F");
  // current 15 = 0x0F is stuffed, length counts stuffed bytes (7 -> 0x52).
  EXPECT_EQ(hex(enc(5, SinglePulse{0, 200, 15})), "F0 81 9E 81 52 05 24 00 00 C8 81 5A 0F");
  // §1.14 "spec-conformant" 10 mA case: 0x0A is not special and is not escaped.
  StartChannelList ten;
  ten.count = 1;
  ten.channels[0] = {0, 250, 10};
  EXPECT_EQ(hex(enc(6, ten)), "F0 81 67 81 53 06 20 00 00 FA 0A 0F");
}

TEST(Sm2Vectors, DeviceToPcPacketsAgainstPythonReference) {
  // ref.py: ActualValues pn 7, 270 deg, -35 rpm, 123 dNm.
  EXPECT_EQ(hex(enc(7, ActualValues{270, -35, 123})),
            "F0 81 B3 81 5D 07 3C 01 0E FF DD 00 7B 0F");
  // ref.py: StimulationError pn 0x20, electrode error (-2).
  EXPECT_EQ(hex(enc(0x20, ResultPacket{Command::stimulation_error, kElectrodeError})),
            "F0 81 32 81 56 20 26 FE 0F");
  // ref.py: Init with a special packet number 0xF0 -> escaped in the body.
  EXPECT_EQ(hex(enc(0xF0, ByteCommand{Command::init, 1})), "F0 81 E8 81 51 81 A5 01 01 0F");
  EXPECT_EQ(hex(enc(1, StimulationModeAck{Result::ok, StimulationMode::started})),
            "F0 81 A1 81 51 01 0B 00 02 0F");
  // ref.py: PhaseResult with two special bytes in the work field (0x0F81).
  EXPECT_EQ(hex(enc(9, PhaseResult{3, 1234, 15, 40, 120, 600, 300, 0x0F81, 95, -12, 8})),
            "F0 81 CD 81 40 09 3A 03 04 D2 00 81 5A 28 78 02 58 01 2C 81 5A 81 D4 5F F4 08 0F");
  EXPECT_EQ(hex(enc(12, StartPhase{0, 30, 5, 1, 50, 1, 0, 0})),
            "F0 81 24 81 5F 0C 34 00 1E 05 01 32 01 00 00 0F");
}

// Every message shape with every command id it can carry, round-tripped through the
// streaming decoder (property: decode(encode(m)) == m).
std::vector<Message> all_messages() {
  std::vector<Message> ms;
  for (Command c : {Command::watchdog, Command::get_stimulation_mode, Command::get_motomed_mode,
                    Command::stop_channel_list_mode, Command::pause_phase,
                    Command::stop_phase_training, Command::pause_basic_training,
                    Command::continue_basic_training, Command::stop_basic_training}) {
    ms.emplace_back(EmptyCommand{c});
  }
  std::uint8_t v = 0;
  for (Command c : {Command::init, Command::unknown_command, Command::init_phase_training,
                    Command::set_rotation_direction, Command::set_speed, Command::set_gear,
                    Command::set_keyboard_lock, Command::start_basic_training}) {
    ms.emplace_back(ByteCommand{c, static_cast<std::uint8_t>(0x0F + 0x39 * v++)});
  }
  for (Command c :
       {Command::init_ack, Command::init_channel_list_mode_ack,
        Command::start_channel_list_mode_ack, Command::stop_channel_list_mode_ack,
        Command::single_pulse_ack, Command::stimulation_error, Command::init_phase_training_ack,
        Command::start_phase_ack, Command::pause_phase_ack, Command::stop_phase_training_ack,
        Command::set_rotation_direction_ack, Command::set_speed_ack, Command::set_gear_ack,
        Command::set_keyboard_lock_ack, Command::start_basic_training_ack,
        Command::pause_basic_training_ack, Command::continue_basic_training_ack,
        Command::stop_basic_training_ack, Command::motomed_command_done,
        Command::motomed_error}) {
    ms.emplace_back(ResultPacket{c, static_cast<Result>(-static_cast<int>(v++ % 9))});
  }
  ms.emplace_back(StimulationModeAck{Result::ok, StimulationMode::initialised});
  ms.emplace_back(StimulationModeAck{Result::busy, StimulationMode::start});
  ms.emplace_back(MotomedModeAck{Result::ok, -1});
  ms.emplace_back(MotomedModeAck{Result::ok, 5});
  ms.emplace_back(MotomedModeAck{Result::motomed_connection_error, 0});
  ms.emplace_back(InitChannelList{7, 0xFF, 0x81, 0xF0, 2048, 0});
  ms.emplace_back(InitChannelList{0, 0x0F, 0x00, 13, 0, 1});
  StartChannelList full;
  full.count = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    full.channels[i] = {static_cast<std::uint8_t>(i % 3),
                        static_cast<std::uint16_t>(0x0F0 + 17 * i),
                        static_cast<std::uint8_t>(0x81 - i)};
  }
  ms.emplace_back(full);
  ms.emplace_back(SinglePulse{7, 500, 130});
  ms.emplace_back(StartPhase{3, 90, 20, 0, 100, 2, 2, 1});
  ms.emplace_back(PhaseResult{255, 65535, 0, 1, 2, 3, 4, 5, 100, -128, 255});
  ms.emplace_back(ActualValues{359, -32768, 32767});
  ms.emplace_back(ActualValues{0x0F0F, 0x0081, -0x0F10});
  return ms;
}

bool same(const Message& a, const Message& b) {
  // Compare by re-encoding with the same packet number: the wire bytes are the identity.
  return enc(42, a) == enc(42, b);
}

TEST(Sm2RoundTrip, EveryCommandAndPacket) {
  FrameDecoder dec;
  std::uint8_t pn = 0;
  for (const Message& m : all_messages()) {
    const Bytes wire = enc(pn, m);
    ASSERT_FALSE(wire.empty()) << "shape " << m.index();
    const std::vector<Decoded> got = decode_all(wire, dec);
    ASSERT_EQ(got.size(), 1u) << hex(wire);
    EXPECT_EQ(got[0].error, DecodeError::none) << hex(wire);
    EXPECT_EQ(got[0].packet_number, pn);
    EXPECT_EQ(got[0].message.index(), m.index());
    EXPECT_TRUE(same(got[0].message, m)) << hex(wire);
    EXPECT_EQ(command_of(got[0].message), command_of(m));
    pn = static_cast<std::uint8_t>(pn + 37);  // covers special packet numbers too
  }
  EXPECT_EQ(dec.counters().errors(), 0u);
  EXPECT_EQ(dec.counters().garbage_bytes, 0u);
}

TEST(Sm2RoundTrip, AllPacketNumbersIncludingSpecialBytes) {
  FrameDecoder dec;
  for (int pn = 0; pn < 256; ++pn) {
    const Bytes wire = enc(static_cast<std::uint8_t>(pn), SinglePulse{2, 0x0F81, 0xF0});
    const std::vector<Decoded> got = decode_all(wire, dec);
    ASSERT_EQ(got.size(), 1u) << pn;
    EXPECT_EQ(got[0].packet_number, pn);
  }
  EXPECT_EQ(dec.counters().frames, 256u);
}

TEST(Sm2Encode, RejectsInconsistentMessages) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  EXPECT_EQ(encode(0, EmptyCommand{Command::init}, buf), 0u);  // Init carries a byte
  EXPECT_EQ(encode(0, ByteCommand{Command::watchdog, 1}, buf), 0u);
  EXPECT_EQ(encode(0, ResultPacket{Command::set_gear, Result::ok}, buf), 0u);
  StartChannelList too_many;
  too_many.count = 9;
  EXPECT_EQ(encode(0, too_many, buf), 0u);
  std::array<std::uint8_t, 8> small{};
  EXPECT_EQ(encode(0, SinglePulse{}, small), 0u);  // buffer too small: nothing written
}

TEST(Sm2Decoder, ResynchronisesOnGarbageAndCountsEveryErrorKind) {
  const Bytes good = enc(3, ActualValues{90, 40, -20});
  Bytes stream = {0x00, 0x12, 0x0F, 0x55};  // 4 garbage bytes
  append(stream, good);
  Bytes bad_crc = good;
  bad_crc[2] ^= 0x01;
  append(stream, bad_crc);
  Bytes bad_len = good;
  bad_len[4] ^= 0x01;
  append(stream, bad_len);
  Bytes truncated(good.begin(), good.begin() + 8);  // aborted by the next start byte
  append(stream, truncated);
  append(stream, good);
  Bytes no_escape = {0xF0, 0x12};  // header error, then idle garbage until next F0
  append(stream, no_escape);
  Bytes bad_escape = {0xF0, 0x81, 0x00, 0x81, 0x00, 0x01, 0x81};
  append(stream, bad_escape);
  append(stream, good);
  Bytes short_frame = enc(0, EmptyCommand{Command::watchdog});
  // Rebuild a frame whose body is a single byte (valid crc and length).
  short_frame = {0xF0, 0x81, static_cast<std::uint8_t>(crc8(Bytes{0x04}) ^ 0x55), 0x81,
                 static_cast<std::uint8_t>(1 ^ 0x55), 0x04, 0x0F};
  append(stream, short_frame);
  Bytes overlong = {0xF0, 0x81, 0x00, 0x81, 0x00};
  overlong.insert(overlong.end(), 300, 0x11);
  append(stream, overlong);
  append(stream, good);

  FrameDecoder dec;
  const std::vector<Decoded> got = decode_all(stream, dec);
  ASSERT_EQ(got.size(), 4u);
  for (const Decoded& d : got) {
    const auto* av = std::get_if<ActualValues>(&d.message);
    ASSERT_NE(av, nullptr);
    EXPECT_EQ(av->angle_deg, 90);
    EXPECT_EQ(av->speed_rpm, 40);
    EXPECT_EQ(av->torque_dNm, -20);
  }
  const DecoderCounters& c = dec.counters();
  EXPECT_EQ(c.frames, 4u);
  EXPECT_EQ(c.crc_errors, 1u);
  EXPECT_EQ(c.length_errors, 1u);
  EXPECT_EQ(c.aborted_frames, 1u);
  EXPECT_EQ(c.header_errors, 1u);
  EXPECT_EQ(c.bad_escapes, 1u);
  EXPECT_EQ(c.short_frames, 1u);
  EXPECT_EQ(c.overlong_frames, 1u);
  EXPECT_GE(c.garbage_bytes, 4u);
}

// A device answers a frame with a checksum or length mismatch with a transfer-error Ack
// (protocol §5.2), so the decoder names the packet number and command of such a frame on
// the stop byte that closes it, and only then.
TEST(Sm2Decoder, NamesThePacketOfAFrameWithATransferError) {
  FrameDecoder dec;
  const auto feed = [&dec](const Bytes& bytes) {
    int rejected_on = -1;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      EXPECT_FALSE(dec.push(bytes[i]));
      if (dec.rejected_transfer()) rejected_on = static_cast<int>(i);
    }
    return rejected_on;
  };
  Bytes bad_crc = enc(0x81, EmptyCommand{Command::get_stimulation_mode});  // pn stuffed
  bad_crc[2] ^= 0x01;
  EXPECT_EQ(feed(bad_crc), static_cast<int>(bad_crc.size()) - 1);
  EXPECT_EQ(dec.rejected().packet_number, 0x81);
  EXPECT_EQ(dec.rejected().command, static_cast<std::uint8_t>(Command::get_stimulation_mode));
  Bytes bad_len = enc(7, InitChannelList{0, 0x03, 0, 13, 48, 0});
  bad_len[4] ^= 0x01;
  EXPECT_EQ(feed(bad_len), static_cast<int>(bad_len.size()) - 1);
  EXPECT_EQ(dec.rejected().packet_number, 7);
  EXPECT_EQ(dec.rejected().command, static_cast<std::uint8_t>(Command::init_channel_list_mode));
  // Aborted by a new start byte, or too short to hold a command: nothing to answer.
  Bytes aborted(bad_len.begin(), bad_len.begin() + 8);
  EXPECT_EQ(feed(aborted), -1);
  const Bytes one_byte_body = {0xF0, 0x81, 0x55, 0x81, static_cast<std::uint8_t>(1 ^ 0x55),
                               0x04, 0x0F};  // crc deliberately wrong
  EXPECT_EQ(feed(one_byte_body), -1);
  EXPECT_EQ(dec.counters().crc_errors, 2u);
  EXPECT_EQ(dec.counters().length_errors, 1u);
}

TEST(Sm2Decoder, ReportsUnknownCommandsAndBadPayloads) {
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  FrameDecoder dec;
  const std::uint8_t data[3] = {1, 2, 3};
  std::size_t n = encode_frame(1, 99, data, buf);
  Decoded d{};
  for (std::size_t i = 0; i < n; ++i) {
    if (dec.push(buf[i])) d = decode(dec.frame());
  }
  EXPECT_EQ(d.error, DecodeError::unknown_command);
  n = encode_frame(2, static_cast<std::uint8_t>(Command::actual_values), data, buf);
  for (std::size_t i = 0; i < n; ++i) {
    if (dec.push(buf[i])) d = decode(dec.frame());
  }
  EXPECT_EQ(d.error, DecodeError::bad_payload_size);
  n = encode_frame(3, static_cast<std::uint8_t>(Command::start_channel_list_mode),
                   std::span<const std::uint8_t>(data, 3), buf);
  for (std::size_t i = 0; i < n; ++i) {
    if (dec.push(buf[i])) d = decode(dec.frame());
  }
  EXPECT_EQ(d.error, DecodeError::bad_payload_size);
}

TEST(Sm2Decoder, RandomNoiseNeverYieldsUnverifiedFrames) {
  std::mt19937 rng(12345);  // fixed seed
  FrameDecoder dec;
  std::uint64_t delivered = 0;
  for (int i = 0; i < 200000; ++i) {
    if (dec.push(static_cast<std::uint8_t>(rng()))) {
      ++delivered;
      EXPECT_LE(dec.frame().size, kMaxDataBytes);
    }
  }
  // Random data may pass the 8-bit CRC and the length check by chance, but rarely.
  EXPECT_LT(delivered, 200u);
  EXPECT_GT(dec.counters().garbage_bytes, 100000u);
}

TEST(Sm2RealTime, EncodeAndDecodeAllocateNothing) {
  const std::vector<Message> ms = all_messages();
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  FrameDecoder dec;
  std::size_t frames = 0;
  fesctl::testing::AllocationCounter counter;
  for (const Message& m : ms) {
    const std::size_t n = encode(17, m, buf);
    for (std::size_t i = 0; i < n; ++i) {
      if (dec.push(buf[i])) {
        const Decoded d = decode(dec.frame());
        frames += d.error == DecodeError::none ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(frames, ms.size());
}

}  // namespace
}  // namespace fesctl::devices::sm2
