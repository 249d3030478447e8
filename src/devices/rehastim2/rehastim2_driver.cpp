#include "fesctl/devices/rehastim2/rehastim2_driver.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/base/realtime_thread.hpp"

namespace fesctl::devices {
namespace {

using std::chrono::duration;
using std::chrono::microseconds;
using Ms = duration<double, std::milli>;

constexpr double kPi = 3.14159265358979323846;

std::chrono::steady_clock::duration to_duration(double ms) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(Ms(ms));
}

// The mode a stimulation command leaves the device in (what a mode query must show).
std::optional<sm2::StimulationMode> mode_after(sm2::Command c) {
  switch (c) {
    case sm2::Command::init_channel_list_mode: return sm2::StimulationMode::initialised;
    case sm2::Command::start_channel_list_mode: return sm2::StimulationMode::started;
    case sm2::Command::stop_channel_list_mode: return sm2::StimulationMode::start;
    default: return std::nullopt;
  }
}

bool is_motomed_command(sm2::Command c) {
  const int id = static_cast<int>(c);
  return id >= 50 && id <= 87;
}

}  // namespace

void Rehastim2Options::validate() const {
  if (!(watchdog_period_ms >= 20.0 && watchdog_period_ms <= 1000.0)) {
    throw std::invalid_argument(fmt::format(
        "Rehastim2Options: watchdog_period_ms = {} outside 20..1000 (device timeout 1200 ms)",
        watchdog_period_ms));
  }
  if (!(ack_timeout_ms >= 5.0 && ack_timeout_ms <= 2000.0)) {
    throw std::invalid_argument(
        fmt::format("Rehastim2Options: ack_timeout_ms = {} outside 5..2000", ack_timeout_ms));
  }
  if (max_retries < 0 || max_retries > 10) {
    throw std::invalid_argument(
        fmt::format("Rehastim2Options: max_retries = {} outside 0..10", max_retries));
  }
  if (!(handshake_timeout_ms > 0.0)) {
    throw std::invalid_argument(fmt::format("Rehastim2Options: handshake_timeout_ms = {}",
                                            handshake_timeout_ms));
  }
  if (realtime_priority < 0 || realtime_priority > 99) {
    throw std::invalid_argument(fmt::format(
        "Rehastim2Options: realtime_priority = {} outside 0..99", realtime_priority));
  }
  if (motomed_trainer != 0 && motomed_trainer != 1) {
    throw std::invalid_argument(
        fmt::format("Rehastim2Options: motomed_trainer = {} (0 legs, 1 arms)", motomed_trainer));
  }
}

Rehastim2Driver::Rehastim2Driver(const std::string& port, Rehastim2Options options)
    : options_(options) {
  options_.validate();
  port_ = std::make_unique<SerialPort>(port, SerialSettings::sciencemode2());
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error("Rehastim2Driver: eventfd failed");
  diag_.low_latency = port_->low_latency_enabled();
  diag_.tx_gaps.limit_ms = options_.watchdog_period_ms;
  opened_at_ = Clock::now();
  thread_ = std::thread([this] {
    const bool rt = base::make_current_thread_realtime(options_.realtime_priority);
    {
      std::lock_guard lock(mutex_);
      diag_.realtime = rt;
    }
    run();
  });
}

Rehastim2Driver::~Rehastim2Driver() {
  stop();
  // Give the port thread a moment to get StopChannelListMode out and acknowledged.
  {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(300), [&] {
      return !connected_ || port_lost_ ||
             (mode_ == sm2::StimulationMode::start && pending_.phase == Phase::none);
    });
  }
  quit_ = true;
  wake();
  thread_.join();
  ::close(wake_fd_);
}

void Rehastim2Driver::wake() noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = ::write(wake_fd_, &one, sizeof one);
}

bool Rehastim2Driver::wait_connected(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return connected_ || port_lost_; }) && connected_;
}

void Rehastim2Driver::run() noexcept {
  std::array<std::uint8_t, 512> buf{};
  while (!quit_) {
    Clock::time_point deadline;
    bool lost = false;
    {
      std::lock_guard lock(mutex_);
      deadline = next_deadline(Clock::now());
      lost = port_lost_;
    }
    if (lost) {  // nothing more to do on this port: idle until destruction
      pollfd p{wake_fd_, POLLIN, 0};
      ::poll(&p, 1, 100);
      std::uint64_t v = 0;
      [[maybe_unused]] const ssize_t r = ::read(wake_fd_, &v, sizeof v);
      continue;
    }
    const auto wait = std::chrono::duration_cast<microseconds>(deadline - Clock::now());
    const long n = port_->read_some(buf, std::max(wait, microseconds(0)), wake_fd_);
    std::uint64_t drained = 0;
    [[maybe_unused]] const ssize_t r = ::read(wake_fd_, &drained, sizeof drained);
    const Clock::time_point now = Clock::now();
    std::lock_guard lock(mutex_);
    if (n < 0) {
      port_lost_ = true;
      connected_ = false;
      latch(StimulatorFault::link_lost, "%s", port_->error());
      fail_start(port_->error());
      motomed_fault_ = true;
      apply_loop_inputs();
      publish();
      cv_.notify_all();
      continue;
    }
    for (long i = 0; i < n; ++i) {
      if (decoder_.push(buf[static_cast<std::size_t>(i)])) {
        handle(sm2::decode(decoder_.frame()), now);
      }
    }
    apply_loop_inputs();
    if (connected_) {
      check_pending(now);
      service(now);
    }
    publish();
  }
}

void Rehastim2Driver::apply_loop_inputs() noexcept {
  if (const char* detail = loop_.take_fault()) latch(StimulatorFault::limit_violation, "%s", detail);
  if (loop_.take_stop()) {
    status_.running = false;
    pulses_dirty_ = false;
    init_request_.reset();
    if (connected_ && (mode_ != sm2::StimulationMode::start ||
                       (pending_.phase != Phase::none && mode_after(pending_.command)))) {
      // Abandon a pending stimulation command and stop at once.
      if (pending_.phase != Phase::none && !is_motomed_command(pending_.command)) {
        pending_.phase = Phase::none;
        pending_.attempts = 0;
      }
      stop_request_ = true;
    }
  }
  // Pulses: the newest wins (they were sent at most once per main period before as well).
  sm2::StartChannelList next;
  while (loop_.pop(next)) {
    if (status_.running) {
      pulses_ = next;
      pulses_dirty_ = true;
    }
  }
  if (motomed_in_.writes() != motomed_writes_seen_) {
    motomed_writes_seen_ = motomed_in_.writes();
    motomed_desired_ = motomed_in_.read();
  }
}

void Rehastim2Driver::publish() noexcept {
  loop_.publish(status_);
  motomed_fault_out_.store(motomed_fault_, std::memory_order_release);
}

Rehastim2Driver::Clock::time_point Rehastim2Driver::next_deadline(
    Clock::time_point now) const noexcept {
  Clock::time_point t = now + std::chrono::milliseconds(50);
  if (!connected_) return t;
  if (any_tx_) t = std::min(t, last_tx_ + to_duration(0.9 * options_.watchdog_period_ms));
  if (pending_.phase != Phase::none) t = std::min(t, pending_.deadline);
  if (pulses_dirty_ && pending_.phase == Phase::none) {
    t = std::min(t, last_update_tx_ + to_duration(main_period_ms_));
  }
  return t;
}

std::uint8_t Rehastim2Driver::next_packet_number() noexcept {
  // Skip packet numbers that are special bytes: correct devices unstuff them, but some
  // client implementations corrupt them, so we never rely on it.
  do {
    packet_number_ = static_cast<std::uint8_t>(packet_number_ + 1);
  } while (sm2::is_special_byte(packet_number_));
  return packet_number_;
}

bool Rehastim2Driver::send(const sm2::Message& m, Clock::time_point now, bool expect_ack) noexcept {
  std::array<std::uint8_t, sm2::kMaxFrameBytes> frame{};
  const std::uint8_t pn = next_packet_number();
  const std::size_t n = sm2::encode(pn, m, frame);
  if (n == 0) return false;
  if (!port_->write_all(std::span<const std::uint8_t>(frame.data(), n))) return false;
  if (any_tx_) diag_.tx_gaps.add(Ms(now - last_tx_).count());
  any_tx_ = true;
  last_tx_ = now;
  ++diag_.packets_sent;
  if (expect_ack) {
    pending_.packet_number = pn;
    pending_.deadline = now + to_duration(options_.ack_timeout_ms);
  }
  return true;
}

bool Rehastim2Driver::send_command(const sm2::Message& m, Clock::time_point now) noexcept {
  pending_.phase = Phase::await_ack;
  pending_.command = sm2::command_of(m);
  pending_.message = m;
  if (!send(m, now, true)) {
    pending_.phase = Phase::none;
    return false;
  }
  return true;
}

void Rehastim2Driver::latch(StimulatorFault fault, const char* format, ...) noexcept {
  const bool was_running = status_.running;
  status_.running = false;
  pulses_dirty_ = false;
  ++status_.errors;
  if (status_.fault == StimulatorFault::none) {
    status_.fault = fault;
    std::va_list args;
    va_start(args, format);
    std::vsnprintf(status_.fault_detail.data(), status_.fault_detail.size(), format, args);
    va_end(args);
  }
  // Stop now: abandon whatever is pending (its late ack is ignored as stale).
  if (connected_ && !port_lost_ && (was_running || mode_ != sm2::StimulationMode::start)) {
    pending_.phase = Phase::none;
    pending_.attempts = 0;
    stop_request_ = true;
    wake();  // the port thread sends StopChannelListMode at once
  }
  cv_.notify_all();
}

void Rehastim2Driver::fail_start(const char* text) noexcept {
  if (start_state_ != StartState::pending) return;
  start_state_ = StartState::failed;
  try {
    start_error_ = text;
  } catch (...) {
  }
  init_request_.reset();
  cv_.notify_all();
}

void Rehastim2Driver::handle(const sm2::Decoded& d, Clock::time_point now) noexcept {
  if (d.error != sm2::DecodeError::none) {
    ++status_.errors;
    return;
  }
  if (const auto* b = std::get_if<sm2::ByteCommand>(&d.message)) {
    if (b->command == sm2::Command::init) {
      ++diag_.inits_received;
      diag_.protocol_version = b->value;
      const bool was_active = connected_ && (status_.running ||
                                             mode_ != sm2::StimulationMode::start ||
                                             start_state_ == StartState::pending);
      // InitAck echoes the Init's packet number (it is the answer to that packet).
      std::array<std::uint8_t, sm2::kMaxFrameBytes> frame{};
      const std::size_t n =
          sm2::encode(d.packet_number, sm2::ResultPacket{sm2::Command::init_ack, sm2::Result::ok},
                      frame);
      if (port_->write_all(std::span<const std::uint8_t>(frame.data(), n))) {
        if (any_tx_ && connected_) diag_.tx_gaps.add(Ms(now - last_tx_).count());
        any_tx_ = true;
        last_tx_ = now;
        ++diag_.packets_sent;
      }
      mode_ = sm2::StimulationMode::start;
      pending_.phase = Phase::none;
      motomed_phase_ = 0;
      motomed_ready_ = true;
      motomed_applied_ = MotomedState{};
      if (!connected_) diag_.handshake_ms = Ms(now - opened_at_).count();
      connected_ = true;
      if (was_active) {
        connected_ = true;
        stop_request_ = false;
        latch(StimulatorFault::link_lost,
              "device restarted the handshake (its 1200 ms watchdog expired or it was reset)");
        fail_start("device restarted the handshake during start()");
      }
      cv_.notify_all();
      return;
    }
    if (b->command == sm2::Command::unknown_command) {
      latch(StimulatorFault::protocol_error, "device does not know command %u",
            static_cast<unsigned>(b->value));
      fail_start("device answered UnknownCommand");
      return;
    }
    return;
  }
  if (const auto* r = std::get_if<sm2::ResultPacket>(&d.message)) {
    switch (r->command) {
      case sm2::Command::stimulation_error:
        mode_ = sm2::StimulationMode::start;  // the device resets to start mode
        if (pending_.phase != Phase::none && !is_motomed_command(pending_.command)) {
          pending_.phase = Phase::none;
        }
        latch(StimulatorFault::device_error, "StimulationError: %s",
              sm2::stimulation_error_text(r->result).data());
        fail_start("StimulationError during start()");
        return;
      case sm2::Command::motomed_error:
        motomed_fault_ = true;
        latch(StimulatorFault::device_error, "MotomedError: %s", sm2::to_string(r->result).data());
        return;
      case sm2::Command::motomed_command_done:
        motomed_ready_ = true;
        return;
      default:
        handle_ack(*r, d.packet_number, now);
        return;
    }
  }
  if (const auto* m = std::get_if<sm2::StimulationModeAck>(&d.message)) {
    const bool for_pending =
        pending_.phase == Phase::await_mode && d.packet_number == pending_.query_packet_number;
    const bool for_query = pending_.phase == Phase::await_ack &&
                           pending_.command == sm2::Command::get_stimulation_mode &&
                           d.packet_number == pending_.packet_number;
    if (!for_pending && !for_query) {
      ++diag_.stale_acks;
      return;
    }
    if (m->result != sm2::Result::ok) {
      // Cannot learn the mode now; treat like a lost answer (retry logic in check_pending).
      pending_.deadline = now;
      return;
    }
    mode_ = m->mode;
    if (for_query) {
      query_answer_ = m->mode;
      ++query_serial_;
      pending_.phase = Phase::none;
      cv_.notify_all();
      return;
    }
    // Recovery: did the lost command take effect?
    const std::optional<sm2::StimulationMode> want = mode_after(pending_.command);
    if (want && *want == m->mode) {
      command_done(now);
      return;
    }
    if (++pending_.attempts > options_.max_retries) {
      const sm2::Command c = pending_.command;
      pending_.phase = Phase::none;
      latch(StimulatorFault::link_lost, "%s not acknowledged after %d attempts (device mode %s)",
            sm2::to_string(c).data(), pending_.attempts, sm2::to_string(m->mode).data());
      fail_start("InitChannelListMode was not acknowledged");
      return;
    }
    ++diag_.resends;
    const sm2::Message again = pending_.message;
    const int attempts = pending_.attempts;
    send_command(again, now);
    pending_.attempts = attempts;
    return;
  }
  if (const auto* av = std::get_if<sm2::ActualValues>(&d.message)) {
    ++diag_.actual_values;
    // MOTOmed angle: left crank from 12 o'clock; ours: right crank at top = 0, so +180 deg.
    double a = std::fmod((static_cast<double>(av->angle_deg) + 180.0) * kPi / 180.0, 2.0 * kPi);
    if (a < 0) a += 2.0 * kPi;
    crank_.t_s = duration<double>(now - opened_at_).count();
    crank_.angle_rad = a;
    crank_.cadence_rpm = av->speed_rpm;
    crank_.torque_Nm = av->torque_dNm / 10.0;
    crank_.power_W = crank_.torque_Nm * av->speed_rpm * 2.0 * kPi / 60.0;
    crank_.valid = true;
    ++crank_.sequence;
    crank_out_.write(crank_);
    return;
  }
  if (std::get_if<sm2::MotomedModeAck>(&d.message) != nullptr) return;
  if (std::get_if<sm2::PhaseResult>(&d.message) != nullptr) return;
}

void Rehastim2Driver::handle_ack(const sm2::ResultPacket& ack, std::uint8_t pn,
                                 Clock::time_point now) noexcept {
  const bool matches = pending_.phase == Phase::await_ack && pn == pending_.packet_number &&
                       static_cast<int>(ack.command) == static_cast<int>(pending_.command) + 1;
  if (!matches) {
    ++diag_.stale_acks;
    return;
  }
  if (ack.result == sm2::Result::ok) {
    command_done(now);
    return;
  }
  const sm2::Command c = pending_.command;
  const bool retryable = ack.result == sm2::Result::busy ||
                         ack.result == sm2::Result::transfer_error ||
                         ack.result == sm2::Result::motomed_busy;
  if (retryable && pending_.attempts < options_.max_retries) {
    // Resend after a short pause (the device is still busy with the last command).
    ++pending_.attempts;
    ++diag_.resends;
    pending_.phase = Phase::await_ack;
    pending_.deadline = now + std::chrono::milliseconds(10);
    pending_.query_packet_number = 0xFF;  // marker: resend at deadline, no mode query
    return;
  }
  pending_.phase = Phase::none;
  if (is_motomed_command(c)) {
    motomed_fault_ = true;
    latch(StimulatorFault::device_error, "MOTOmed refused %s: %s", sm2::to_string(c).data(),
          sm2::to_string(ack.result).data());
    return;
  }
  if (c == sm2::Command::init_channel_list_mode && start_state_ == StartState::pending) {
    char text[128];
    std::snprintf(text, sizeof text, "RehaStim2 refused InitChannelListMode: %s",
                  sm2::to_string(ack.result).data());
    fail_start(text);
    return;
  }
  latch(StimulatorFault::device_error, "RehaStim2 refused %s: %s", sm2::to_string(c).data(),
        sm2::to_string(ack.result).data());
}

void Rehastim2Driver::command_done(Clock::time_point now) noexcept {
  (void)now;
  const sm2::Command c = pending_.command;
  pending_.phase = Phase::none;
  pending_.attempts = 0;
  switch (c) {
    case sm2::Command::init_channel_list_mode:
      mode_ = sm2::StimulationMode::initialised;
      if (start_state_ == StartState::pending) {
        start_state_ = StartState::ok;
        status_.running = true;
        cv_.notify_all();
      }
      return;
    case sm2::Command::start_channel_list_mode:
      mode_ = sm2::StimulationMode::started;
      return;
    case sm2::Command::stop_channel_list_mode:
      mode_ = sm2::StimulationMode::start;
      cv_.notify_all();
      return;
    case sm2::Command::init_phase_training:
      motomed_phase_ = 1;
      motomed_ready_ = false;
      return;
    case sm2::Command::start_phase:
      motomed_phase_ = 2;
      motomed_applied_.mode = motomed_desired_.mode;
      motomed_applied_.gear = motomed_desired_.gear;
      motomed_applied_.speed_rpm = motomed_desired_.speed_rpm;
      motomed_applied_.requested = true;
      motomed_ready_ = false;
      return;
    case sm2::Command::set_gear:
      if (const auto* b = std::get_if<sm2::ByteCommand>(&pending_.message)) {
        motomed_applied_.gear = b->value;
      }
      motomed_ready_ = false;
      return;
    case sm2::Command::set_speed:
      if (const auto* b = std::get_if<sm2::ByteCommand>(&pending_.message)) {
        motomed_applied_.speed_rpm = b->value;
      }
      motomed_ready_ = false;
      return;
    default:
      if (is_motomed_command(c)) motomed_ready_ = false;
      return;
  }
}

void Rehastim2Driver::check_pending(Clock::time_point now) noexcept {
  if (pending_.phase == Phase::none || now < pending_.deadline) return;
  if (pending_.phase == Phase::await_ack && pending_.query_packet_number == 0xFF) {
    // Scheduled resend after a "busy" answer.
    const sm2::Message again = pending_.message;
    const int attempts = pending_.attempts;
    send_command(again, now);
    pending_.attempts = attempts;
    pending_.query_packet_number = 0;
    return;
  }
  ++diag_.ack_timeouts;
  const sm2::Command c = pending_.command;
  const bool stimulation = mode_after(c).has_value();
  if (pending_.phase == Phase::await_ack && stimulation) {
    // No (or a corrupted) acknowledge: ask the device which mode it is in.
    pending_.phase = Phase::await_mode;
    send(sm2::EmptyCommand{sm2::Command::get_stimulation_mode}, now, true);
    pending_.query_packet_number = pending_.packet_number;
    return;
  }
  if (++pending_.attempts > options_.max_retries) {
    pending_.phase = Phase::none;
    if (c == sm2::Command::get_stimulation_mode) {
      query_answer_.reset();
      ++query_serial_;
      cv_.notify_all();
    }
    if (is_motomed_command(c)) motomed_fault_ = true;
    latch(StimulatorFault::link_lost, "no answer to %s within %.0f ms (%d attempts)",
          sm2::to_string(c).data(), options_.ack_timeout_ms, pending_.attempts);
    fail_start("no answer to InitChannelListMode");
    return;
  }
  ++diag_.resends;
  const sm2::Message again = pending_.message;
  const int attempts = pending_.attempts;
  send_command(again, now);
  pending_.attempts = attempts;
}

void Rehastim2Driver::send_pulses(Clock::time_point now) noexcept {
  if (send_command(pulses_, now)) {
    last_update_tx_ = now;
    ++status_.updates_sent;
    ++diag_.updates_sent;
  }
  pulses_dirty_ = false;
}

bool Rehastim2Driver::service_motomed(Clock::time_point now) noexcept {
  if (!motomed_desired_.requested || !motomed_ready_ || motomed_fault_) return false;
  const MotomedState& want = motomed_desired_;
  MotomedState& have = motomed_applied_;
  if (motomed_phase_ == 0) {
    return send_command(sm2::ByteCommand{sm2::Command::init_phase_training,
                                         static_cast<std::uint8_t>(options_.motomed_trainer)},
                        now);
  }
  if (motomed_phase_ == 1 || want.mode != have.mode) {
    sm2::StartPhase p;
    p.variant = want.mode == ErgometerMode::isotonic ? 0 : 1;
    p.passive_speed_rpm = static_cast<std::uint8_t>(want.speed_rpm);
    p.gear = static_cast<std::uint8_t>(want.gear);
    p.direction = 1;
    return send_command(p, now);
  }
  if (want.gear != have.gear) {
    return send_command(
        sm2::ByteCommand{sm2::Command::set_gear, static_cast<std::uint8_t>(want.gear)}, now);
  }
  if (want.speed_rpm != have.speed_rpm) {
    return send_command(
        sm2::ByteCommand{sm2::Command::set_speed, static_cast<std::uint8_t>(want.speed_rpm)},
        now);
  }
  return false;
}

void Rehastim2Driver::service(Clock::time_point now) noexcept {
  if (!connected_ || port_lost_ || pending_.phase != Phase::none) return;
  if (stop_request_) {
    stop_request_ = false;
    if (mode_ != sm2::StimulationMode::start) {
      send_command(sm2::EmptyCommand{sm2::Command::stop_channel_list_mode}, now);
      return;
    }
  }
  if (init_request_) {
    const sm2::InitChannelList init = *init_request_;
    init_request_.reset();
    send_command(init, now);
    return;
  }
  if (query_request_) {
    query_request_ = false;
    send_command(sm2::EmptyCommand{sm2::Command::get_stimulation_mode}, now);
    return;
  }
  const bool can_update = status_.running && (mode_ == sm2::StimulationMode::initialised ||
                                              mode_ == sm2::StimulationMode::started);
  if (can_update && pulses_dirty_ && now >= last_update_tx_ + to_duration(main_period_ms_)) {
    send_pulses(now);
    return;
  }
  if (service_motomed(now)) return;
  if (!any_tx_ || now >= last_tx_ + to_duration(0.9 * options_.watchdog_period_ms)) {
    if (send(sm2::EmptyCommand{sm2::Command::watchdog}, now, false)) ++diag_.watchdogs_sent;
  }
}

void Rehastim2Driver::start(const ChannelListConfig& config) {
  const ChannelListCodes codes = check_sm2_channel_list(config);
  std::unique_lock lock(mutex_);
  if (!cv_.wait_for(lock, std::chrono::duration_cast<std::chrono::milliseconds>(
                              Ms(options_.handshake_timeout_ms)),
                    [&] { return connected_ || port_lost_; }) ||
      !connected_) {
    throw std::runtime_error(fmt::format(
        "RehaStim2 on {}: no Init received within {} ms (is the device in ScienceMode2?){}{}",
        port_->path(), options_.handshake_timeout_ms, port_->ok() ? "" : "; ", port_->error()));
  }
  // What the loop handed over before this start() (a stop(), old pulses) applies first.
  apply_loop_inputs();
  loop_.rearm();
  // Re-arm: clear a latched fault; bring the device back to start mode first.
  status_.fault = StimulatorFault::none;
  status_.fault_detail[0] = '\0';
  status_.running = false;
  if (mode_ != sm2::StimulationMode::start) stop_request_ = true;
  sm2::InitChannelList init;
  init.low_frequency_factor = static_cast<std::uint8_t>(config.low_frequency_factor);
  init.active_channels = codes.active_mask;
  init.low_frequency_channels = codes.low_frequency_mask;
  init.inter_pulse_code = codes.group_time_code;
  init.main_interval_code = codes.main_time_code;
  init.channel_execution = 0;
  init_request_ = init;
  start_state_ = StartState::pending;
  one_shot_ = config.one_shot;
  main_period_ms_ = config.main_period_ms;
  active_mask_ = codes.active_mask;
  max_mode_ = config.max_pulse_mode;
  loop_.set_channels(codes.active_mask, static_cast<int>(config.max_pulse_mode));
  pulses_ = sm2::StartChannelList{};
  pulses_.count = static_cast<std::uint8_t>(codes.active_count);
  pulses_dirty_ = false;
  last_update_tx_ = Clock::time_point{};
  wake();
  const double budget_ms = (options_.max_retries + 2) * 2.0 * options_.ack_timeout_ms + 500.0;
  cv_.wait_for(lock, std::chrono::duration_cast<std::chrono::milliseconds>(Ms(budget_ms)),
               [&] { return start_state_ != StartState::pending; });
  if (start_state_ == StartState::pending) {
    start_state_ = StartState::failed;
    init_request_.reset();
    start_error_ = "timed out waiting for InitChannelListModeAck";
  }
  publish();
  if (start_state_ != StartState::ok) {
    start_state_ = StartState::idle;
    throw std::runtime_error(fmt::format("RehaStim2 on {}: {}", port_->path(), start_error_));
  }
  start_state_ = StartState::idle;
}

void Rehastim2Driver::update(std::span<const ChannelPulse> pulses) noexcept {
  // Lock-free (stimulator_handoff.hpp): validate and encode here, hand the list to the port thread.
  constexpr PulseLimits limits{sm2::kMaxCurrent_mA, sm2::kMaxPulseWidth_us};
  const bool wake_port = loop_.update(pulses, limits, [](auto& channel, const ChannelPulse& p) {
    // Device resolution: 2 mA current steps, 1 us pulse-width steps.
    channel.current_mA = static_cast<std::uint8_t>(2 * std::lround(p.current_mA / 2.0));
    channel.pulse_width_us = static_cast<std::uint16_t>(std::lround(p.pulse_width_us));
    channel.mode = static_cast<std::uint8_t>(p.mode);
  });
  if (wake_port) wake();
}

void Rehastim2Driver::stop() noexcept {
  loop_.stop();
  wake();
}

StimulatorStatus Rehastim2Driver::status() const noexcept { return loop_.status(); }

std::optional<sm2::StimulationMode> Rehastim2Driver::query_stimulation_mode(
    std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!connected_) return std::nullopt;
  const std::uint64_t serial = query_serial_;
  query_answer_.reset();
  query_request_ = true;
  wake();
  if (!cv_.wait_for(lock, timeout, [&] { return query_serial_ != serial || port_lost_; })) {
    query_request_ = false;
    return std::nullopt;
  }
  return query_answer_;
}

CrankSample Rehastim2Driver::crank() const noexcept { return crank_out_.read(); }

void Rehastim2Driver::set_motomed(ErgometerMode mode, int gear, int speed) noexcept {
  motomed_request_.requested = true;
  motomed_request_.mode = mode;
  motomed_request_.gear = std::clamp(gear, 0, 20);
  motomed_request_.speed_rpm = std::clamp(speed, 0, static_cast<int>(kMotomedMaxSpeed_rpm));
  motomed_in_.write(motomed_request_);
  wake();
}

void Rehastim2Driver::set_motomed_gear(int gear) noexcept {
  motomed_request_.requested = true;
  motomed_request_.gear = std::clamp(gear, 0, 20);
  motomed_in_.write(motomed_request_);
  wake();
}

void Rehastim2Driver::set_motomed_mode(ErgometerMode mode) noexcept {
  motomed_request_.requested = true;
  motomed_request_.mode = mode;
  motomed_in_.write(motomed_request_);
  wake();
}

void Rehastim2Driver::set_motomed_speed(int speed) noexcept {
  motomed_request_.requested = true;
  motomed_request_.speed_rpm = std::clamp(speed, 0, static_cast<int>(kMotomedMaxSpeed_rpm));
  motomed_in_.write(motomed_request_);
  wake();
}

bool Rehastim2Driver::motomed_faulted() const noexcept {
  return motomed_fault_out_.load(std::memory_order_acquire);
}

Rehastim2Diagnostics Rehastim2Driver::diagnostics() const {
  std::lock_guard lock(mutex_);
  Rehastim2Diagnostics d = diag_;
  d.updates_dropped = loop_.dropped();
  d.connected = connected_;
  d.mode = mode_;
  d.decoder = decoder_.counters();
  return d;
}

Rehastim2Stimulator::Rehastim2Stimulator(std::shared_ptr<Rehastim2Driver> driver)
    : driver_(std::move(driver)) {}

namespace {
/// Time on the wire of `bytes` bytes of 11 bits (start, 8 data, even parity, stop).
double sm2_wire_time_s(double bytes) noexcept { return bytes * 11.0 / 460800.0; }
}  // namespace

double Rehastim2Stimulator::delivery_latency_s(const ChannelListConfig& config) const noexcept {
  int n = 0;
  for (bool a : config.active) n += a ? 1 : 0;
  const double frame_s = sm2_wire_time_s(8.0 + 4.0 * n);
  return config.one_shot ? frame_s : frame_s + 0.5e-3 * config.main_period_ms;
}

double MotomedErgometer::sample_age_s() const noexcept {
  // ActualValues: F0, CRC and length pairs, packet number, id, 8 data bytes, 0F
  return 0.5 * 0.020 + sm2_wire_time_s(16.0);
}

MotomedErgometer::MotomedErgometer(std::shared_ptr<Rehastim2Driver> driver)
    : driver_(std::move(driver)) {}

void MotomedErgometer::set_resistance(double level) noexcept {
  driver_->set_motomed_gear(static_cast<int>(std::lround(std::isfinite(level) ? level : 0.0)));
}

void MotomedErgometer::set_motor_cadence_rpm(double cadence_rpm) noexcept {
  driver_->set_motomed_speed(
      static_cast<int>(std::lround(std::isfinite(cadence_rpm) ? std::abs(cadence_rpm) : 0.0)));
}

}  // namespace fesctl::devices
