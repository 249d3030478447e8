#pragma once
// RehaStim2 driver (ScienceMode2), with the MOTOmed that hangs off the stimulator.
//
// One thread owns the serial port. It answers the device's Init (sent every 500 ms until
// acknowledged) with InitAck, keeps the link alive with a Watchdog whenever it has sent
// nothing for 0.9 * watchdog_period_ms (the device stops after 1200 ms of silence),
// matches every acknowledge to its command by packet number, and recovers from a missing
// acknowledge as the protocol document prescribes: after ack_timeout_ms (MaxResponseTime,
// 100 ms) it queries the stimulation mode and resends the command if it did not take
// effect, up to max_retries times. The driver mirrors the device's stimulation state
// machine (start -> initialised -> started) so that no command is sent in a mode where
// the device would refuse it. Channel-list updates are sent at most once per main period
// t1 (faster updates would be overwritten by the device), with currents rounded to the
// device's 2 mA resolution. A device error (StimulationError, a refused command,
// MotomedError), a renewed Init (the device's watchdog expired), an unanswered command or
// a vanished port latch a StimulatorFault with a text saying why; stimulation is stopped
// and stays off until start() is called again.
//
// Threads: the loop-facing calls -- update(), stop(), status(), crank(), set_motomed*(),
// motomed_faulted() -- take no lock and never wait for the port thread, which may be
// inside a write to the port (up to ack_timeout_ms on a stalled link) holding its own
// mutex. Pulses go out through a lock-free ring (base/spsc_ring.hpp; a full ring drops the
// update and counts it in Rehastim2Diagnostics::updates_dropped -- the next one supersedes
// it), stop() and a limit violation through atomic flags, the MOTOmed settings through a
// latest-value buffer; the port thread publishes the stimulator status and the crank sample
// through latest-value buffers (base/latest_value.hpp) that the loop reads without waiting.
// These calls are for one control thread (the loop's): each buffer has one reader and one
// writer. start(), query_stimulation_mode(), wait_connected() and diagnostics() do take
// the port thread's mutex and may wait; they are not for the loop's steady state.
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>

#include "fesctl/base/latest_value.hpp"
#include "fesctl/base/pi_mutex.hpp"
#include "fesctl/base/spsc_ring.hpp"
#include "fesctl/devices/ergometer.hpp"
#include "fesctl/devices/gap_statistics.hpp"
#include "fesctl/devices/rehastim2/sm2_frame.hpp"
#include "fesctl/devices/rehastim2/sm2_messages.hpp"
#include "fesctl/devices/serial_port.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/devices/stimulator_handoff.hpp"

namespace fesctl::devices {

struct Rehastim2Options {
  double watchdog_period_ms = 200.0;  ///< longest silence we allow (device timeout 1200 ms)
  double ack_timeout_ms = 100.0;      ///< MaxResponseTime of the protocol
  int max_retries = 2;                ///< resends after a lost / refused-busy command
  double handshake_timeout_ms = 2500.0;
  int motomed_trainer = 0;            ///< 0 legs, 1 arms (InitPhaseTraining)
  /// SCHED_FIFO priority of the port thread (0 = normal scheduling); falls back to normal
  /// scheduling when not permitted (Rehastim2Diagnostics::realtime says which).
  int realtime_priority = 40;
  void validate() const;              ///< throws std::invalid_argument naming the field
};

struct Rehastim2Diagnostics {
  bool connected = false;
  std::uint8_t protocol_version = 0;
  double handshake_ms = -1.0;            ///< open -> InitAck sent
  sm2::StimulationMode mode = sm2::StimulationMode::start;  ///< mirrored device mode
  sm2::DecoderCounters decoder{};
  GapStatistics tx_gaps{};               ///< gaps between packets we sent, after handshake
  std::uint64_t packets_sent = 0;
  std::uint64_t watchdogs_sent = 0;
  std::uint64_t updates_sent = 0;
  std::uint64_t inits_received = 0;
  std::uint64_t ack_timeouts = 0;
  std::uint64_t resends = 0;
  std::uint64_t stale_acks = 0;
  std::uint64_t actual_values = 0;
  std::uint64_t updates_dropped = 0;  ///< update() found the loop -> port ring full
  bool low_latency = false;
  bool realtime = false;  ///< the port thread runs SCHED_FIFO
};

class Rehastim2Driver {
 public:
  /// Opens `port` (460800 8E1) and starts the port thread; throws std::runtime_error when
  /// the port cannot be opened.
  Rehastim2Driver(const std::string& port, Rehastim2Options options = {});
  ~Rehastim2Driver();
  Rehastim2Driver(const Rehastim2Driver&) = delete;
  Rehastim2Driver& operator=(const Rehastim2Driver&) = delete;

  /// Waits until the Init/InitAck handshake is done.
  bool wait_connected(std::chrono::milliseconds timeout);

  // ---- stimulation (Stimulator semantics) ----
  void start(const ChannelListConfig& config);
  void update(std::span<const ChannelPulse> pulses) noexcept;
  void stop() noexcept;
  StimulatorStatus status() const noexcept;
  /// Asks the device for its stimulation mode (GetStimulationMode); nullopt on timeout.
  std::optional<sm2::StimulationMode> query_stimulation_mode(std::chrono::milliseconds timeout);

  // ---- MOTOmed ----
  CrankSample crank() const noexcept;
  void set_motomed(ErgometerMode mode, int gear, int passive_speed_rpm) noexcept;
  void set_motomed_gear(int gear) noexcept;
  void set_motomed_mode(ErgometerMode mode) noexcept;
  void set_motomed_speed(int passive_speed_rpm) noexcept;
  bool motomed_faulted() const noexcept;

  Rehastim2Diagnostics diagnostics() const;

 private:
  friend struct Rehastim2DriverTestAccess;  // holds mutex_ to stand for a blocked port thread
  using Clock = std::chrono::steady_clock;
  enum class Phase : std::uint8_t { none, await_ack, await_mode };
  struct Pending {
    Phase phase = Phase::none;
    sm2::Command command = sm2::Command::watchdog;
    std::uint8_t packet_number = 0;
    std::uint8_t query_packet_number = 0;
    Clock::time_point deadline{};
    int attempts = 0;
    sm2::Message message{};
  };
  enum class StartState : std::uint8_t { idle, pending, ok, failed };
  struct MotomedState {
    bool requested = false;  ///< set_motomed* has been called
    ErgometerMode mode = ErgometerMode::isotonic;
    int gear = 0;
    int speed_rpm = 0;
  };

  void run() noexcept;
  void wake() noexcept;
  void apply_loop_inputs() noexcept;  ///< under mutex_: what the loop handed over
  void publish() noexcept;            ///< under mutex_: status for the loop
  void handle(const sm2::Decoded& d, Clock::time_point now) noexcept;
  void handle_ack(const sm2::ResultPacket& ack, std::uint8_t pn, Clock::time_point now) noexcept;
  void command_done(Clock::time_point now) noexcept;
  void service(Clock::time_point now) noexcept;
  void check_pending(Clock::time_point now) noexcept;
  bool send(const sm2::Message& m, Clock::time_point now, bool expect_ack) noexcept;
  bool send_command(const sm2::Message& m, Clock::time_point now) noexcept;
  void send_pulses(Clock::time_point now) noexcept;
  bool service_motomed(Clock::time_point now) noexcept;
  void latch(StimulatorFault fault, const char* fmt, ...) noexcept;
  void fail_start(const char* text) noexcept;
  std::uint8_t next_packet_number() noexcept;
  Clock::time_point next_deadline(Clock::time_point now) const noexcept;

  Rehastim2Options options_;
  std::unique_ptr<SerialPort> port_;
  int wake_fd_ = -1;
  std::thread thread_;
  std::atomic<bool> quit_{false};
  Clock::time_point opened_at_;

  mutable base::PiMutex mutex_;
  std::condition_variable_any cv_;
  // --- guarded by mutex_ ---
  sm2::FrameDecoder decoder_;
  bool connected_ = false;
  bool port_lost_ = false;
  sm2::StimulationMode mode_ = sm2::StimulationMode::start;
  Pending pending_{};
  std::uint8_t packet_number_ = 0;
  Clock::time_point last_tx_{};
  bool any_tx_ = false;
  StimulatorStatus status_{};
  StartState start_state_ = StartState::idle;
  std::string start_error_;
  std::optional<sm2::InitChannelList> init_request_;
  bool stop_request_ = false;
  bool pulses_dirty_ = false;
  bool one_shot_ = false;
  double main_period_ms_ = 50.0;
  std::uint8_t active_mask_ = 0;
  PulseMode max_mode_ = PulseMode::single;
  sm2::StartChannelList pulses_{};
  Clock::time_point last_update_tx_{};
  bool query_request_ = false;
  std::uint64_t query_serial_ = 0;
  std::optional<sm2::StimulationMode> query_answer_;
  // MOTOmed
  MotomedState motomed_desired_{};
  MotomedState motomed_applied_{};
  int motomed_phase_ = 0;  ///< 0 none, 1 initialised, 2 started
  bool motomed_ready_ = true;
  bool motomed_fault_ = false;
  CrankSample crank_{};
  Rehastim2Diagnostics diag_{};
  std::uint64_t motomed_writes_seen_ = 0;

  // --- the lock-free hand-off with the control (loop) thread ---
  StimulatorHandoff<sm2::StartChannelList> loop_;           ///< pulses, stop, limit violation, status
  base::LatestValue<MotomedState> motomed_in_;              ///< loop -> port
  MotomedState motomed_request_{};                          ///< the loop's copy
  mutable base::LatestValue<CrankSample> crank_out_;        ///< port -> loop
  std::atomic<bool> motomed_fault_out_{false};              ///< port -> loop
};

/// devices::Stimulator over a (shared) RehaStim2 driver.
class Rehastim2Stimulator final : public Stimulator {
 public:
  explicit Rehastim2Stimulator(std::shared_ptr<Rehastim2Driver> driver);
  void start(const ChannelListConfig& config) override { driver_->start(config); }
  void update(std::span<const ChannelPulse> pulses) noexcept override { driver_->update(pulses); }
  void stop() noexcept override { driver_->stop(); }
  StimulatorStatus status() const noexcept override { return driver_->status(); }
  /// Continuous list: an update waits for the next pass, t1 / 2 on average, plus its frame
  /// (8 + 4 n bytes of 11 bits at 460800 baud); one-shot: the frame only.
  double delivery_latency_s(const ChannelListConfig& config) const noexcept override;
  Rehastim2Driver& driver() noexcept { return *driver_; }

 private:
  std::shared_ptr<Rehastim2Driver> driver_;
};

/// The MOTOmed motor's speed range (StartPhase / SetSpeed, 0..60 rpm).
inline constexpr double kMotomedMaxSpeed_rpm = 60.0;

/// devices::Ergometer for a MOTOmed connected to the RehaStim2. Resistance level = MOTOmed
/// gear 0..20; isotonic = "standard active" phase, isokinetic/passive = "standard passive"
/// phase at the motor cadence (0..60 rpm).
class MotomedErgometer final : public Ergometer {
 public:
  explicit MotomedErgometer(std::shared_ptr<Rehastim2Driver> driver);
  CrankSample read() noexcept override { return driver_->crank(); }
  /// ActualValues every 20 ms: 10 ms on average, plus the frame (~1/3 ms at 460800 baud).
  double sample_age_s() const noexcept override;
  void set_resistance(double level) noexcept override;
  void set_mode(ErgometerMode mode) noexcept override { driver_->set_motomed_mode(mode); }
  void set_motor_cadence_rpm(double cadence_rpm) noexcept override;
  bool faulted() const noexcept override { return driver_->motomed_faulted(); }

 private:
  std::shared_ptr<Rehastim2Driver> driver_;
};

}  // namespace fesctl::devices
