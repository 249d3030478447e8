// The emulated RehaStim2/MOTOmed model, driven with explicit time (no threads, no pty).
// Expected behaviour is the protocol document's (ScienceMode2 v1.24): Init every 500 ms,
// 1200 ms watchdog, result codes of §5.1, ActualValues every 20 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/sm2_messages.hpp"
#include "fesctl/emulator/rehastim2_device.hpp"

namespace fesctl::emulator {
namespace {

namespace sm2 = devices::sm2;
using sm2::Command;
using sm2::Result;

struct Pc {
  sm2::FrameDecoder dec;
  std::uint8_t pn = 0;
  std::vector<sm2::Decoded> read(Rehastim2Device& dev) {
    std::vector<sm2::Decoded> out;
    for (std::uint8_t b : dev.take_output()) {
      if (dec.push(b)) out.push_back(sm2::decode(dec.frame()));
    }
    return out;
  }
  void send(Rehastim2Device& dev, const sm2::Message& m, double t, std::uint8_t packet) {
    std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
    const std::size_t n = sm2::encode(packet, m, buf);
    dev.receive(std::span<const std::uint8_t>(buf.data(), n), t);
  }
  void send(Rehastim2Device& dev, const sm2::Message& m, double t) { send(dev, m, t, ++pn); }
  // Handshake at time t; returns the device's answer list (empty on success).
  void connect(Rehastim2Device& dev, double t) {
    dev.tick(t);
    const std::vector<sm2::Decoded> got = read(dev);
    ASSERT_FALSE(got.empty());
    send(dev, sm2::ResultPacket{Command::init_ack, Result::ok}, t, got.back().packet_number);
    ASSERT_TRUE(dev.connected());
  }
};

Result result_of(const sm2::Decoded& d) { return std::get<sm2::ResultPacket>(d.message).result; }

TEST(Rehastim2Device, SendsInitEvery500msUntilAcknowledged) {
  Rehastim2Device dev;
  Pc pc;
  int inits = 0;
  for (double t = 0.0; t < 2.2; t += 0.01) {
    dev.tick(t);
    for (const sm2::Decoded& d : pc.read(dev)) {
      const auto* b = std::get_if<sm2::ByteCommand>(&d.message);
      ASSERT_NE(b, nullptr);
      EXPECT_EQ(b->command, Command::init);
      EXPECT_EQ(b->value, sm2::kProtocolVersion);
      ++inits;
    }
  }
  EXPECT_EQ(inits, 5);  // t = 0, 0.5, 1.0, 1.5, 2.0
  // An InitAck with a stale packet number does not count; the right one does.
  pc.send(dev, sm2::ResultPacket{Command::init_ack, Result::ok}, 2.2, 0);
  EXPECT_FALSE(dev.connected());
  pc.send(dev, sm2::ResultPacket{Command::init_ack, Result::ok}, 2.2, 4);
  EXPECT_TRUE(dev.connected());
  EXPECT_EQ(dev.stats().handshakes, 1u);
}

TEST(Rehastim2Device, WatchdogExpiryStopsStimulationAndRestartsHandshake) {
  Rehastim2Device dev;
  Pc pc;
  pc.connect(dev, 0.0);
  pc.send(dev, sm2::InitChannelList{0, 0x01, 0, 13, 98, 0}, 0.1);  // t1 = 50 ms
  sm2::StartChannelList s;
  s.count = 1;
  s.channels[0] = {0, 300, 40};
  pc.send(dev, s, 0.2);
  EXPECT_EQ(dev.mode(), sm2::StimulationMode::started);
  // Watchdogs every 1.0 s keep it alive (< 1.2 s) ...
  for (double t = 1.2; t < 3.3; t += 1.0) {
    dev.tick(t);
    pc.send(dev, sm2::EmptyCommand{Command::watchdog}, t);
  }
  EXPECT_EQ(dev.mode(), sm2::StimulationMode::started);
  EXPECT_EQ(dev.stats().watchdog_expiries, 0u);
  (void)pc.read(dev);
  // ... 1.21 s of silence does not.
  dev.tick(3.2 + 1.21);
  EXPECT_EQ(dev.mode(), sm2::StimulationMode::start);
  EXPECT_FALSE(dev.connected());
  EXPECT_EQ(dev.stats().watchdog_expiries, 1u);
  EXPECT_NE(dev.stats().last_stop_reason.find("watchdog"), std::string::npos);
  const std::vector<sm2::Decoded> got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::get<sm2::ByteCommand>(got[0].message).command, Command::init);
}

TEST(Rehastim2Device, ModeAndRangeChecksAnswerTheDocumentedCodes) {
  Rehastim2Device dev;
  Pc pc;
  pc.connect(dev, 0.0);
  (void)pc.read(dev);
  sm2::StartChannelList s;
  s.count = 2;
  s.channels[0] = {0, 300, 40};
  s.channels[1] = {0, 300, 40};
  pc.send(dev, s, 0.01);  // not initialised
  std::vector<sm2::Decoded> got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(result_of(got[0]), Result::wrong_mode);
  EXPECT_EQ(got[0].packet_number, pc.pn);  // ack echoes our packet number
  pc.send(dev, sm2::InitChannelList{0, 0x03, 0, 12, 98, 0}, 0.02);  // t2 = 7.5 ms < 8
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::parameter_error);
  pc.send(dev, sm2::InitChannelList{0, 0x03, 0x04, 13, 98, 0}, 0.03);  // LF channel inactive
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::parameter_error);
  pc.send(dev, sm2::InitChannelList{0, 0x03, 0, 13, 98, 0}, 0.04);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::ok);
  pc.send(dev, sm2::InitChannelList{0, 0x03, 0, 13, 98, 0}, 0.05);  // again: wrong mode
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::wrong_mode);
  s.channels[1].current_mA = 131;
  pc.send(dev, s, 0.06);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::parameter_error);
  s.channels[1].current_mA = 40;
  s.count = 1;  // channel count differs from the init
  pc.send(dev, s, 0.07);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::parameter_error);
  s.count = 2;
  pc.send(dev, s, 0.08);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::ok);
  pc.send(dev, sm2::SinglePulse{0, 200, 20}, 0.09);  // single pulse only from start mode
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::wrong_mode);
  pc.send(dev, sm2::EmptyCommand{Command::stop_channel_list_mode}, 0.1);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::ok);
  pc.send(dev, sm2::SinglePulse{8, 200, 20}, 0.11);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::parameter_error);
  // Unknown id -> UnknownCommand echoing it; a MOTOmed command without MOTOmed -> -4.
  std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
  const std::size_t n = sm2::encode_frame(77, 99, {}, buf);
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 0.12);
  got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::get<sm2::ByteCommand>(got[0].message).command, Command::unknown_command);
  EXPECT_EQ(std::get<sm2::ByteCommand>(got[0].message).value, 99);
  pc.send(dev, sm2::ByteCommand{Command::set_gear, 3}, 0.13);
  EXPECT_EQ(result_of(pc.read(dev).at(0)), Result::motomed_connection_error);
  pc.send(dev, sm2::EmptyCommand{Command::get_stimulation_mode}, 0.14);
  got = pc.read(dev);
  EXPECT_EQ(std::get<sm2::StimulationModeAck>(got.at(0).message).mode, sm2::StimulationMode::start);
}

TEST(Rehastim2Device, ContinuousListRunsAtT1AndOneShotOncePerCommand) {
  Rehastim2Device dev;
  Pc pc;
  pc.connect(dev, 0.0);
  pc.send(dev, sm2::InitChannelList{0, 0x01, 0, 13, 98, 0}, 0.0);  // t1 = 50 ms
  sm2::StartChannelList s;
  s.count = 1;
  s.channels[0] = {1, 300, 40};  // doublets: 2 * 8 ms <= 50 ms
  pc.send(dev, s, 0.0);
  for (double t = 0.0; t <= 1.0 + 1e-9; t += 0.001) {
    dev.tick(t);
    if (static_cast<int>(t * 1000) % 500 == 0) pc.send(dev, sm2::EmptyCommand{Command::watchdog}, t);
  }
  EXPECT_EQ(dev.stats().list_passes, 21u);  // passes at 0, 50, ..., 1000 ms
  // Charge: 21 passes x 2 pulses x 40 mA x 300 us = 504 uC.
  EXPECT_NEAR(dev.crank().total_charge_uC(), 21 * 2 * 40 * 300e-3, 1e-9);
  pc.send(dev, sm2::EmptyCommand{Command::stop_channel_list_mode}, 1.0);
  pc.send(dev, sm2::InitChannelList{0, 0x01, 0, 13, 0, 0}, 1.0);  // one-shot
  for (int k = 0; k < 3; ++k) pc.send(dev, s, 1.0 + 0.1 * k);
  dev.tick(1.5);
  EXPECT_EQ(dev.stats().list_passes, 24u);
}

TEST(Rehastim2Device, MotomedActualValuesAt50HzAndBusyUntilCommandDone) {
  Rehastim2DeviceOptions o;
  o.motomed = true;
  Rehastim2Device dev(o);
  Pc pc;
  pc.connect(dev, 0.0);
  (void)pc.read(dev);
  pc.send(dev, sm2::ByteCommand{Command::init_phase_training, 0}, 0.0);
  pc.send(dev, sm2::ByteCommand{Command::set_gear, 5}, 0.005);  // before MotomedCommandDone
  std::vector<sm2::Decoded> got = pc.read(dev);
  ASSERT_GE(got.size(), 2u);
  int av = 0, done = 0;
  std::vector<Result> acks;
  for (const auto& d : got) {
    if (const auto* r = std::get_if<sm2::ResultPacket>(&d.message)) acks.push_back(r->result);
  }
  ASSERT_EQ(acks.size(), 2u);
  EXPECT_EQ(acks[0], Result::ok);
  EXPECT_EQ(acks[1], Result::motomed_busy);
  sm2::StartPhase passive;
  passive.variant = 1;
  passive.passive_speed_rpm = 30;
  for (double t = 0.0; t <= 2.0 + 1e-9; t += 0.001) {
    dev.tick(t);
    if (std::abs(t - 0.1) < 1e-9) pc.send(dev, passive, t);
    if (static_cast<int>(std::lround(t * 1000)) % 500 == 0) {
      pc.send(dev, sm2::EmptyCommand{Command::watchdog}, t);
    }
    for (const auto& d : pc.read(dev)) {
      if (std::holds_alternative<sm2::ActualValues>(d.message)) ++av;
      if (const auto* r = std::get_if<sm2::ResultPacket>(&d.message)) {
        if (r->command == Command::motomed_command_done) ++done;
      }
    }
  }
  EXPECT_NEAR(av, 100, 2);  // 2 s at 50 Hz
  EXPECT_EQ(done, 2);       // after InitPhaseTraining and after StartPhase
  EXPECT_EQ(dev.motomed_mode(), 2);
  // Passive motor, P control: hand, steady state w = (k w* - M_f) / (k + b) with k = 40,
  // b = 0.8, M_f = 0.3, w* = pi rad/s -> 3.0726 rad/s = 29.34 rpm.
  EXPECT_NEAR(dev.crank().speed_rpm(), 29.34, 0.2);
}

}  // namespace
}  // namespace fesctl::emulator

namespace fesctl::emulator {
namespace {

// Too many parameters (§5.1: -2 covers "too many/too few parameters") on the two mode
// queries: the answer is their own Ack with result -2 and no mode byte. Found by the
// independent client (sm2_independent_client_test.py): the device used to count the
// answer but send nothing, so the PC saw a silent device.
TEST(Rehastim2Device, ModeQueryWithExtraDataIsAnsweredWithParameterError) {
  Rehastim2Device dev;
  Pc pc;
  pc.connect(dev, 0.0);
  (void)pc.read(dev);
  std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
  const std::array<std::uint8_t, 1> extra = {0x00};
  std::size_t n = sm2::encode_frame(21, static_cast<std::uint8_t>(Command::get_stimulation_mode),
                                    extra, buf);
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 0.01);
  std::vector<sm2::Decoded> got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].packet_number, 21);
  EXPECT_EQ(std::get<sm2::StimulationModeAck>(got[0].message).result, Result::parameter_error);
  n = sm2::encode_frame(22, static_cast<std::uint8_t>(Command::get_motomed_mode), extra, buf);
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 0.02);
  got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].packet_number, 22);
  EXPECT_EQ(std::get<sm2::MotomedModeAck>(got[0].message).result, Result::parameter_error);
  EXPECT_EQ(dev.stats().acks_sent, 2u);
  EXPECT_EQ(dev.stats().errors_answered, 2u);
}

// §5.2 / §5.1: a frame whose checksum or length does not match is answered with the
// command's Ack and result -1 (transfer error), echoing its packet number; it changes no
// state and does not feed the watchdog. Found by the independent client: the device used
// to drop such frames silently.
TEST(Rehastim2Device, ChecksumOrLengthErrorIsAnsweredWithTransferError) {
  Rehastim2Device dev;
  Pc pc;
  std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
  // Before the handshake there is nothing to answer.
  std::size_t n = sm2::encode(3, sm2::EmptyCommand{Command::get_stimulation_mode}, buf);
  buf[2] ^= 0x01;
  dev.tick(0.0);
  (void)pc.read(dev);
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 0.0);
  EXPECT_TRUE(pc.read(dev).empty());
  pc.connect(dev, 0.5);
  (void)pc.read(dev);
  n = sm2::encode(30, sm2::InitChannelList{0, 0x03, 0, 13, 48, 0}, buf);
  buf[2] ^= 0x01;  // checksum
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 0.6);
  std::vector<sm2::Decoded> got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].packet_number, 30);
  EXPECT_EQ(std::get<sm2::ResultPacket>(got[0].message).command, Command::init_channel_list_mode_ack);
  EXPECT_EQ(result_of(got[0]), Result::transfer_error);
  EXPECT_EQ(dev.mode(), sm2::StimulationMode::start);
  n = sm2::encode(31, sm2::EmptyCommand{Command::get_stimulation_mode}, buf);
  buf[4] ^= 0x01;  // length
  buf[2] = static_cast<std::uint8_t>(sm2::crc8(std::span<const std::uint8_t>(buf.data() + 5, n - 6)) ^
                                     sm2::kStuffingKey);
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 0.7);
  got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].packet_number, 31);
  EXPECT_EQ(std::get<sm2::StimulationModeAck>(got[0].message).result, Result::transfer_error);
  // A corrupted Watchdog has no Ack, and corrupted frames are not valid packets: with only
  // those after the InitAck at t = 0.5 s the watchdog expires at 0.5 + 1.2 s.
  n = sm2::encode(32, sm2::EmptyCommand{Command::watchdog}, buf);
  buf[2] ^= 0x01;
  dev.receive(std::span<const std::uint8_t>(buf.data(), n), 1.5);
  EXPECT_TRUE(pc.read(dev).empty());
  dev.tick(1.69);
  EXPECT_TRUE(dev.connected());
  dev.tick(1.71);
  EXPECT_FALSE(dev.connected());
  EXPECT_EQ(dev.stats().watchdog_expiries, 1u);
  EXPECT_EQ(dev.decoder_counters().crc_errors, 3u);
  EXPECT_EQ(dev.decoder_counters().length_errors, 1u);
  EXPECT_EQ(dev.stats().errors_answered, 2u);
}

// Bytes that pyScienceMode (a third-party ScienceMode2 client) actually sends, as recorded
// in the protocol digest (§1.14 "divergences observed when running pyScienceMode's
// builder"): it escapes 0x0A as well, which a generically unstuffing device accepts, and
// it sends GetStimulationMode with the command id XOR-ed in place (0x5F), which a device
// can only answer with UnknownCommand.
TEST(Rehastim2Device, UnderstandsPyScienceModeFramingQuirks) {
  Rehastim2Device dev;
  Pc pc;
  pc.connect(dev, 0.0);
  (void)pc.read(dev);
  pc.send(dev, sm2::InitChannelList{0, 0x01, 0, 13, 48, 0}, 0.01, 5);
  ASSERT_EQ(result_of(pc.read(dev).at(0)), Result::ok);
  // StartChannelListMode packet 6, ch1 single 250 us 10 mA, with 0x0A escaped.
  const std::vector<std::uint8_t> start = {0xF0, 0x81, 0x70, 0x81, 0x52, 0x06, 0x20,
                                           0x00, 0x00, 0xFA, 0x81, 0x5F, 0x0F};
  dev.receive(start, 0.02);
  std::vector<sm2::Decoded> got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].packet_number, 6);
  EXPECT_EQ(result_of(got[0]), Result::ok);
  EXPECT_EQ(dev.pulses().channels[0].current_mA, 10);
  EXPECT_EQ(dev.pulses().channels[0].pulse_width_us, 250);
  // pyScienceMode's GetStimulationMode, packet 1.
  const std::vector<std::uint8_t> query = {0xF0, 0x81, 0xDA, 0x81, 0x57, 0x01, 0x5F, 0x0F};
  dev.receive(query, 0.03);
  got = pc.read(dev);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::get<sm2::ByteCommand>(got[0].message).command, Command::unknown_command);
  EXPECT_EQ(std::get<sm2::ByteCommand>(got[0].message).value, 0x5F);
}

}  // namespace
}  // namespace fesctl::emulator

namespace fesctl::emulator {
namespace {

// The MOTOmed reading a plants virtual cyclist (preset S1): passive phase at 30 rpm, all
// channels stimulated at 100 mA / 500 us, 20 Hz. The reported speed follows the motor and
// the muscles produce torque (values are the model's; the test checks the wiring).
TEST(Rehastim2Device, MotomedReadsThePlantsVirtualCyclist) {
  Rehastim2DeviceOptions o;
  o.motomed = true;
  o.rider = "S1";
  Rehastim2Device dev(o);
  Pc pc;
  pc.connect(dev, 0.0);
  pc.send(dev, sm2::ByteCommand{Command::init_phase_training, 0}, 0.0);
  sm2::StartPhase passive;
  passive.variant = 1;
  passive.passive_speed_rpm = 30;
  pc.send(dev, sm2::InitChannelList{0, 0x3F, 0, 13, 98, 0}, 0.0);
  sm2::StartChannelList s;
  s.count = 6;
  for (std::size_t i = 0; i < 6; ++i) s.channels[i] = {0, 500, 100};
  pc.send(dev, s, 0.0);
  double max_torque = 0.0, last_speed = 0.0;
  for (double t = 0.001; t <= 3.0; t += 0.001) {
    dev.tick(t);
    if (std::abs(t - 0.1) < 1e-9) pc.send(dev, passive, t);
    if (static_cast<int>(std::lround(t * 1000)) % 500 == 0) {
      pc.send(dev, sm2::EmptyCommand{Command::watchdog}, t);
    }
    for (const auto& d : pc.read(dev)) {
      if (const auto* av = std::get_if<sm2::ActualValues>(&d.message)) {
        max_torque = std::max(max_torque, std::abs(av->torque_dNm / 10.0));
        last_speed = av->speed_rpm;
        EXPECT_LT(av->angle_deg, 360);
      }
    }
  }
  EXPECT_NEAR(last_speed, 30.0, 3.0);
  EXPECT_GT(max_torque, 0.5);
  EXPECT_GT(dev.crank().total_charge_uC(), 0.0);
}


// SetSpeed is the motor speed: it drives the crank in a passive phase, while an active
// phase leaves the rider free (the crank, started at 40 rpm with no stimulation, coasts
// down against gear 10). Expected values follow from the phase semantics, not the model.
TEST(Rehastim2Device, SetSpeedDrivesTheCrankOnlyInAPassivePhase) {
  const auto speed_after_set_speed = [](std::uint8_t variant) {
    Rehastim2DeviceOptions o;
    o.motomed = true;
    o.rider = "S1";
    o.initial_cadence_rpm = 40.0;
    Rehastim2Device dev(o);
    Pc pc;
    pc.connect(dev, 0.0);
    pc.send(dev, sm2::ByteCommand{Command::init_phase_training, 0}, 0.0);
    sm2::StartPhase phase;
    phase.variant = variant;
    phase.passive_speed_rpm = 40;
    phase.gear = 10;
    double speed = -1.0;
    for (double t = 0.001; t <= 4.0; t += 0.001) {
      dev.tick(t);
      const int ms = static_cast<int>(std::lround(t * 1000));
      if (ms == 100) pc.send(dev, phase, t);
      if (ms == 200) pc.send(dev, sm2::ByteCommand{Command::set_speed, 30}, t);
      if (ms % 500 == 0) pc.send(dev, sm2::EmptyCommand{Command::watchdog}, t);
      for (const auto& d : pc.read(dev)) {
        if (const auto* av = std::get_if<sm2::ActualValues>(&d.message)) speed = av->speed_rpm;
      }
    }
    return speed;
  };
  EXPECT_NEAR(speed_after_set_speed(1), 30.0, 1.5);  // passive: the motor holds 30 rpm
  EXPECT_LT(speed_after_set_speed(0), 27.0);         // active: coasting, not held at 30
}

}  // namespace
}  // namespace fesctl::emulator
