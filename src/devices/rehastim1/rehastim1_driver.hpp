#pragma once
// RehaStim (ScienceMode1) driver: the stimulator of the thesis (§5.5).
//
// One thread owns the port (115200 8N2, RTS/CTS). start() checks the channel-list timing
// (5.30)-(5.31) before anything is sent, then sends the channel-list Init and waits for
// its one-byte acknowledge. update() stores the newest pulses; the thread sends a
// channel-list Update at most once per main period t1 and waits for each acknowledge.
// ScienceMode1 has no watchdog and no status packets, so the driver probes the link by
// repeating the last Update every keepalive_ms when nothing changed (the device applies it
// from the next list pass, i.e. it is harmless) and latches link_lost after
// max_missed_acks unanswered commands; a NACK (bit 0 clear) latches device_error.
// NOTE: the device itself keeps stimulating when the PC stops talking to it; the driver
// sends Stop on stop(), on any fault and on destruction.
//
// Threads: update(), stop() and status() take no lock and never wait for the port thread
// (which holds its mutex while it writes to the port): pulses go out through a lock-free
// ring (a full ring drops the update and counts it in Rehastim1Diagnostics::updates_dropped),
// stop() and a limit violation through atomic flags, and the port thread publishes the
// status through a latest-value buffer. They are for one control thread (the loop's).
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>

#include "fesctl/base/latest_value.hpp"
#include "fesctl/base/pi_mutex.hpp"
#include "fesctl/base/spsc_ring.hpp"
#include "fesctl/devices/gap_statistics.hpp"
#include "fesctl/devices/rehastim1/sm1_codec.hpp"
#include "fesctl/devices/serial_port.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/devices/stimulator_handoff.hpp"

namespace fesctl::devices {

struct Rehastim1Options {
  double ack_timeout_ms = 100.0;
  int max_missed_acks = 3;
  double keepalive_ms = 250.0;
  int realtime_priority = 40;  ///< SCHED_FIFO priority of the port thread (0 = normal)
  void validate() const;
};

struct Rehastim1Diagnostics {
  std::uint64_t commands_sent = 0;
  std::uint64_t acks = 0;
  std::uint64_t nacks = 0;
  std::uint64_t missed_acks = 0;
  std::uint64_t stray_bytes = 0;
  std::uint64_t updates_dropped = 0;  ///< update() found the loop -> port ring full
  GapStatistics tx_gaps{};
  bool low_latency = false;
  bool realtime = false;
};

class Rehastim1Stimulator final : public Stimulator {
 public:
  Rehastim1Stimulator(const std::string& port, Rehastim1Options options = {});
  ~Rehastim1Stimulator() override;
  void start(const ChannelListConfig& config) override;
  void update(std::span<const ChannelPulse> pulses) noexcept override;
  void stop() noexcept override;
  StimulatorStatus status() const noexcept override;
  /// t1 / 2 (the next pass) plus the update's bytes at 115200 baud, 12 bits each (8N2).
  double delivery_latency_s(const ChannelListConfig& config) const noexcept override;
  Rehastim1Diagnostics diagnostics() const;

 private:
  friend struct Rehastim1StimulatorTestAccess;  // holds mutex_ to stand for a blocked port thread
  using Clock = std::chrono::steady_clock;
  enum class Wait : std::uint8_t { none, init, update, stop };
  void run() noexcept;
  void wake() noexcept;
  void apply_loop_inputs() noexcept;  ///< under mutex_: what the loop handed over
  void service(Clock::time_point now) noexcept;
  void on_byte(std::uint8_t b) noexcept;
  bool send(std::span<const std::uint8_t> bytes, Wait wait, Clock::time_point now) noexcept;
  void latch(StimulatorFault fault, const char* text) noexcept;

  Rehastim1Options options_;
  std::unique_ptr<SerialPort> port_;
  int wake_fd_ = -1;
  std::thread thread_;
  std::atomic<bool> quit_{false};

  mutable base::PiMutex mutex_;
  std::condition_variable_any cv_;
  StimulatorStatus status_{};
  bool port_lost_ = false;
  Wait waiting_ = Wait::none;
  Clock::time_point deadline_{};
  int missed_ = 0;
  bool init_pending_ = false;
  bool init_done_ = false;
  bool init_failed_ = false;
  sm1::Init init_{};
  bool initialised_ = false;  ///< the device holds a channel list
  bool stop_request_ = false;
  bool dirty_ = false;
  sm1::Update update_{};
  std::uint8_t active_mask_ = 0;
  PulseMode max_mode_ = PulseMode::single;
  double main_period_ms_ = 50.0;
  Clock::time_point last_update_tx_{};
  Clock::time_point last_tx_{};
  bool any_tx_ = false;
  Rehastim1Diagnostics diag_{};

  // --- the lock-free hand-off with the control (loop) thread ---
  StimulatorHandoff<sm1::Update> loop_;
};

}  // namespace fesctl::devices
