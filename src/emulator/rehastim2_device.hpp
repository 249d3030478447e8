#pragma once
// The RehaStim2 (ScienceMode2) and MOTOmed as the protocol document describes them,
// byte for byte, driven by explicit time (t_s) so that it can be tested without threads.
//
//  - Init (version 1) every 500 ms with the device's own packet counter until an InitAck
//    with result 0 echoes that Init's packet number.
//  - Any valid packet restarts the 1200 ms watchdog; on expiry stimulation and MOTOmed
//    training stop, all modes reset and the Init loop starts again.
//  - Stimulation state machine start -> initialised -> started (-> start), with the
//    result codes of §5.1: -2 parameter error (ranges, channel count, payload size),
//    -3 wrong mode; UnknownCommand for unknown ids. Frames with CRC/length errors are
//    dropped and counted.
//  - Continuous channel list: one pass every t1 (pulses delivered to the virtual crank);
//    one-shot: one pass per StartChannelListMode.
//  - MOTOmed (optional): ActualValues every 20 ms from the virtual crank, the phase and
//    basic training state machines, MotomedCommandDone 30 ms after each accepted command,
//    -7 "MOTOmed busy" before that, -4 when no MOTOmed is connected.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fesctl/devices/gap_statistics.hpp"
#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/sm2_messages.hpp"
#include "fesctl/emulator/crank_model.hpp"

namespace fesctl::emulator {

struct Rehastim2DeviceOptions {
  bool motomed = false;
  double init_repetition_ms = 500.0;
  double watchdog_timeout_ms = 1200.0;
  double actual_values_interval_ms = 20.0;
  double motomed_done_delay_ms = 30.0;
  VirtualCrankParameters crank{};
  std::string rider = "simple";  ///< crank model: "simple" or a plants preset ("S1", "S2")
  double initial_cadence_rpm = 0.0;   ///< cyclist riders: cadence at power-on
  double gear_resistance_Nms = 0.05;  ///< cyclist riders: trainer resistance per gear
  std::uint64_t seed = 1;             ///< cyclist riders: torque-noise seed (as a session's `seed`)
  /// When set, the device uses this crank instead of building one from rider: a model
  /// shared with another emulated device (a SharedCrankModel, shared_crank_model.hpp --
  /// e.g. the RehaStim whose pulses drive the crank this MOTOmed reports).
  std::shared_ptr<CrankModel> crank_model;
};

struct Rehastim2DeviceStats {
  std::uint64_t frames_received = 0;
  std::uint64_t inits_sent = 0;
  std::uint64_t handshakes = 0;
  std::uint64_t watchdog_expiries = 0;
  std::uint64_t acks_sent = 0;
  std::uint64_t errors_answered = 0;   ///< acks with a non-zero result
  std::uint64_t unknown_commands = 0;
  std::uint64_t list_passes = 0;
  std::uint64_t single_pulses = 0;
  std::uint64_t actual_values_sent = 0;
  devices::GapStatistics rx_gaps{};    ///< gaps between valid packets while connected
  double last_pulse_t_s = -1.0;        ///< time of the last pass with non-zero current
  double stimulation_stopped_t_s = -1.0;
  std::string last_stop_reason;
};

class Rehastim2Device {
 public:
  explicit Rehastim2Device(Rehastim2DeviceOptions options = {});
  /// Bytes from the PC at time t_s.
  void receive(std::span<const std::uint8_t> bytes, double t_s);
  /// Advances timers (Init loop, watchdog, channel list, MOTOmed) to t_s.
  void tick(double t_s);
  /// Bytes for the PC produced since the last call.
  std::vector<std::uint8_t> take_output();
  /// Earliest time at which tick() has something to do.
  double next_event_s() const noexcept;

  // Fault injection (tests, `fesctl emulate` keys).
  void inject_stimulation_error(devices::sm2::Result code, double t_s);
  void inject_motomed_error(devices::sm2::Result code, double t_s);
  /// A device reset (power glitch): stops everything and restarts the Init loop.
  void inject_reset(double t_s) { reset_to_handshake(t_s, "device reset injected"); }
  /// A broken receive line: the device hears nothing (its watchdog will expire).
  void set_deaf(bool deaf) noexcept { deaf_ = deaf; }

  bool connected() const noexcept { return connected_; }
  devices::sm2::StimulationMode mode() const noexcept { return mode_; }
  std::int8_t motomed_mode() const noexcept { return motomed_mode_; }
  const devices::sm2::InitChannelList& channel_list() const noexcept { return list_; }
  const devices::sm2::StartChannelList& pulses() const noexcept { return pulses_; }
  const Rehastim2DeviceStats& stats() const noexcept { return stats_; }
  const devices::sm2::DecoderCounters& decoder_counters() const noexcept {
    return decoder_.counters();
  }
  const CrankModel& crank() const noexcept { return *crank_; }

 private:
  void handle(const devices::sm2::Frame& frame, double t_s);
  void answer_transfer_error(const devices::sm2::RejectedFrame& frame);
  void handle_motomed(const devices::sm2::Decoded& d, double t_s);
  void send(std::uint8_t pn, const devices::sm2::Message& m);
  void send_unsolicited(const devices::sm2::Message& m);
  void ack(std::uint8_t pn, devices::sm2::Command command, devices::sm2::Result r);
  void stop_stimulation(double t_s, const char* reason);
  void reset_to_handshake(double t_s, const char* reason);
  void list_pass(double t_s);
  void advance_crank(double t_s);

  Rehastim2DeviceOptions options_;
  devices::sm2::FrameDecoder decoder_;
  std::vector<std::uint8_t> out_;
  bool deaf_ = false;
  std::uint8_t counter_ = 0;  ///< the device's own packet number
  bool connected_ = false;
  std::uint8_t last_init_pn_ = 0;
  double next_init_s_ = 0.0;
  double last_rx_s_ = 0.0;
  bool any_rx_ = false;
  devices::sm2::StimulationMode mode_ = devices::sm2::StimulationMode::start;
  devices::sm2::InitChannelList list_{};
  devices::sm2::StartChannelList pulses_{};
  double next_pass_s_ = 0.0;
  std::uint64_t pass_index_ = 0;
  std::int8_t motomed_mode_ = 0;
  double motomed_done_s_ = -1.0;
  double next_actual_values_s_ = 0.0;
  std::uint8_t phase_counter_ = 0;
  bool passive_phase_ = false;  ///< the running phase is passive (motor drives the crank)
  std::shared_ptr<CrankModel> crank_;
  Rehastim2DeviceStats stats_{};
};

}  // namespace fesctl::emulator
