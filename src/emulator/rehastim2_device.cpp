#include "fesctl/emulator/rehastim2_device.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fesctl::emulator {

namespace sm2 = devices::sm2;
using sm2::Command;
using sm2::Result;

namespace {
int popcount8(std::uint8_t v) {
  int n = 0;
  for (int i = 0; i < 8; ++i) n += (v >> i) & 1;
  return n;
}
// MOTOmed modes (GetMotomedModeAck).
constexpr std::int8_t kMmStart = 0, kMmPhaseInit = 1, kMmPhaseStarted = 2, kMmPhaseBreak = 3,
                      kMmBasicStarted = 4, kMmBasicPaused = 5;
}  // namespace

Rehastim2Device::Rehastim2Device(Rehastim2DeviceOptions options)
    : options_(options),
      crank_(options.crank_model ? options.crank_model
                                 : std::shared_ptr<CrankModel>(make_crank_model(
                                       options.rider, options.crank, options.gear_resistance_Nms,
                                       options.initial_cadence_rpm, options.seed))) {
  stats_.rx_gaps.limit_ms = options_.watchdog_timeout_ms;
}

std::vector<std::uint8_t> Rehastim2Device::take_output() {
  std::vector<std::uint8_t> out;
  out.swap(out_);
  return out;
}

void Rehastim2Device::send(std::uint8_t pn, const sm2::Message& m) {
  std::array<std::uint8_t, sm2::kMaxFrameBytes> buf{};
  const std::size_t n = sm2::encode(pn, m, buf);
  out_.insert(out_.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

void Rehastim2Device::send_unsolicited(const sm2::Message& m) {
  send(counter_, m);
  counter_ = static_cast<std::uint8_t>(counter_ + 1);
}

void Rehastim2Device::ack(std::uint8_t pn, Command command, Result r) {
  // The two mode queries have their own Ack layouts (result, then the mode only when 0);
  // a plain ResultPacket with their Ack id does not encode and would send nothing.
  if (command == Command::get_stimulation_mode) {
    send(pn, sm2::StimulationModeAck{r, mode_});
  } else if (command == Command::get_motomed_mode) {
    send(pn, sm2::MotomedModeAck{r, motomed_mode_});
  } else {
    send(pn, sm2::ResultPacket{static_cast<Command>(static_cast<int>(command) + 1), r});
  }
  ++stats_.acks_sent;
  if (r != Result::ok) ++stats_.errors_answered;
}

void Rehastim2Device::stop_stimulation(double t_s, const char* reason) {
  if (mode_ != sm2::StimulationMode::start) {
    stats_.stimulation_stopped_t_s = t_s;
    stats_.last_stop_reason = reason;
  }
  mode_ = sm2::StimulationMode::start;
  pulses_ = sm2::StartChannelList{};
}

void Rehastim2Device::reset_to_handshake(double t_s, const char* reason) {
  stop_stimulation(t_s, reason);
  stats_.last_stop_reason = reason;
  motomed_mode_ = kMmStart;
  motomed_done_s_ = -1.0;
  passive_phase_ = false;
  crank_->set_passive(false, 0.0);
  connected_ = false;
  next_init_s_ = t_s;
}

void Rehastim2Device::receive(std::span<const std::uint8_t> bytes, double t_s) {
  // Bytes first, timers second: bytes that waited in the line while the emulator was
  // not scheduled arrived before t_s (a real device timestamps them on arrival), so
  // they must feed the watchdog before it is checked.
  if (!deaf_) {
    for (std::uint8_t b : bytes) {
      if (decoder_.push(b)) {
        handle(decoder_.frame(), t_s);
      } else if (decoder_.rejected_transfer()) {
        answer_transfer_error(decoder_.rejected());
      }
    }
  }
  tick(t_s);
}

void Rehastim2Device::answer_transfer_error(const sm2::RejectedFrame& frame) {
  // §5.2: a checksum or length error is answered with the command's Ack and result -1
  // (the PC resends). Such a frame is not "valid", so it does not feed the watchdog, and
  // before the handshake, or for ids without an Ack (InitAck, Watchdog, device-to-PC ids,
  // unknown ids), there is nothing to answer.
  const int id = frame.command;
  if (!connected_ || id < 10 || id % 2 != 0 || !sm2::is_known_command(frame.command) ||
      !sm2::is_known_command(static_cast<std::uint8_t>(id + 1))) {
    return;
  }
  ack(frame.packet_number, static_cast<Command>(id), Result::transfer_error);
}

void Rehastim2Device::handle(const sm2::Frame& frame, double t_s) {
  ++stats_.frames_received;
  const sm2::Decoded d = sm2::decode(frame);
  const std::uint8_t pn = frame.packet_number;
  if (!connected_) {
    // Before the handshake only InitAck to our last Init counts.
    const auto* r = std::get_if<sm2::ResultPacket>(&d.message);
    if (d.error == sm2::DecodeError::none && r != nullptr && r->command == Command::init_ack &&
        pn == last_init_pn_ && r->result == Result::ok) {
      connected_ = true;
      ++stats_.handshakes;
      last_rx_s_ = t_s;
      any_rx_ = true;
    }
    return;
  }
  if (any_rx_) stats_.rx_gaps.add((t_s - last_rx_s_) * 1000.0);
  any_rx_ = true;
  last_rx_s_ = t_s;  // any valid packet feeds the watchdog
  if (d.error == sm2::DecodeError::unknown_command) {
    ++stats_.unknown_commands;
    send(pn, sm2::ByteCommand{Command::unknown_command, frame.command});
    return;
  }
  const Command c = static_cast<Command>(frame.command);
  if (d.error == sm2::DecodeError::bad_payload_size) {
    // Too many / too few parameters. Device-to-PC ids have no ack: answer UnknownCommand.
    if (sm2::is_known_command(static_cast<std::uint8_t>(static_cast<int>(c) + 1)) &&
        static_cast<int>(c) % 2 == 0) {
      ack(pn, c, Result::parameter_error);
    } else {
      send(pn, sm2::ByteCommand{Command::unknown_command, frame.command});
    }
    return;
  }
  const int id = static_cast<int>(c);
  if (id >= 50 && id <= 87) {
    handle_motomed(d, t_s);
    return;
  }
  switch (c) {
    case Command::watchdog: return;
    case Command::get_stimulation_mode:
      send(pn, sm2::StimulationModeAck{Result::ok, mode_});
      ++stats_.acks_sent;
      return;
    case Command::get_motomed_mode:
      if (!options_.motomed) {
        send(pn, sm2::MotomedModeAck{Result::motomed_connection_error, 0});
      } else {
        send(pn, sm2::MotomedModeAck{Result::ok, motomed_done_s_ >= 0 ? std::int8_t{6}
                                                                       : motomed_mode_});
      }
      ++stats_.acks_sent;
      return;
    case Command::init_channel_list_mode: {
      const auto& m = std::get<sm2::InitChannelList>(d.message);
      if (mode_ != sm2::StimulationMode::start) return ack(pn, c, Result::wrong_mode);
      const bool ok = m.low_frequency_factor <= 7 && m.active_channels != 0 &&
                      m.inter_pulse_ms() >= 8.0 && m.main_interval_code <= 2048 &&
                      (m.main_interval_code == 0 || m.main_interval_ms() >= 8.0) &&
                      m.channel_execution <= 1 &&
                      (m.low_frequency_channels & ~m.active_channels) == 0;
      if (!ok) return ack(pn, c, Result::parameter_error);
      list_ = m;
      mode_ = sm2::StimulationMode::initialised;
      return ack(pn, c, Result::ok);
    }
    case Command::start_channel_list_mode: {
      const auto& m = std::get<sm2::StartChannelList>(d.message);
      if (mode_ == sm2::StimulationMode::start) return ack(pn, c, Result::wrong_mode);
      if (m.count != popcount8(list_.active_channels)) return ack(pn, c, Result::parameter_error);
      for (std::size_t i = 0; i < m.count; ++i) {
        const sm2::ChannelEntry& e = m.channels[i];
        if (e.mode > 2 || e.pulse_width_us > sm2::kMaxPulseWidth_us ||
            e.current_mA > sm2::kMaxCurrent_mA) {
          return ack(pn, c, Result::parameter_error);
        }
        // A pulse group must fit into the main period: t1 >= n_pg * t2.
        if (list_.main_interval_code != 0 &&
            (e.mode + 1) * list_.inter_pulse_ms() > list_.main_interval_ms()) {
          return ack(pn, c, Result::parameter_error);
        }
      }
      pulses_ = m;
      const bool was_started = mode_ == sm2::StimulationMode::started;
      mode_ = sm2::StimulationMode::started;
      ack(pn, c, Result::ok);
      if (list_.main_interval_code == 0) {
        list_pass(t_s);  // one-shot: exactly one pass per command
      } else if (!was_started) {
        next_pass_s_ = t_s;  // continuous: first pass now, then every t1
        pass_index_ = 0;
      }
      return;
    }
    case Command::stop_channel_list_mode:
      stop_stimulation(t_s, "StopChannelListMode");
      return ack(pn, c, Result::ok);
    case Command::single_pulse: {
      const auto& m = std::get<sm2::SinglePulse>(d.message);
      if (mode_ != sm2::StimulationMode::start) return ack(pn, c, Result::wrong_mode);
      if (m.channel_index > 7 || m.pulse_width_us > sm2::kMaxPulseWidth_us ||
          m.current_mA > sm2::kMaxCurrent_mA) {
        return ack(pn, c, Result::parameter_error);
      }
      advance_crank(t_s);
      crank_->deliver(m.channel_index,
                      devices::ChannelPulse{static_cast<double>(m.current_mA),
                                            std::max<double>(m.pulse_width_us, m.pulse_width_us ? 20.0 : 0.0),
                                            devices::PulseMode::single});
      ++stats_.single_pulses;
      if (m.current_mA > 0 && m.pulse_width_us > 0) stats_.last_pulse_t_s = t_s;
      return ack(pn, c, Result::ok);
    }
    case Command::init_ack:
      return;  // a repeated InitAck: harmless
    default:
      // Device-to-PC packets sent to the device: not commands it knows.
      ++stats_.unknown_commands;
      send(pn, sm2::ByteCommand{Command::unknown_command, frame.command});
      return;
  }
}

void Rehastim2Device::handle_motomed(const sm2::Decoded& d, double t_s) {
  const std::uint8_t pn = d.packet_number;
  const Command c = sm2::command_of(d.message);
  if (static_cast<int>(c) % 2 == 1) {  // an ack id sent to us
    send(pn, sm2::ByteCommand{Command::unknown_command, static_cast<std::uint8_t>(c)});
    return;
  }
  if (!options_.motomed) return ack(pn, c, Result::motomed_connection_error);
  if (motomed_done_s_ >= 0.0 && c != Command::set_keyboard_lock) {
    return ack(pn, c, Result::motomed_busy);
  }
  const std::int8_t m = motomed_mode_;
  const bool phase_running = m == kMmPhaseStarted || m == kMmPhaseBreak;
  const bool basic_running = m == kMmBasicStarted || m == kMmBasicPaused;
  auto value = [&]() -> int {
    const auto* b = std::get_if<sm2::ByteCommand>(&d.message);
    return b ? b->value : -1;
  };
  Result r = Result::ok;
  std::int8_t next = m;
  switch (c) {
    case Command::init_phase_training:
    case Command::start_basic_training:
      if (m != kMmStart) {
        r = Result::wrong_mode;
      } else if (value() > 1) {
        r = Result::invalid_trainer;
      } else {
        next = c == Command::init_phase_training ? kMmPhaseInit : kMmBasicStarted;
      }
      break;
    case Command::start_phase: {
      const auto& p = std::get<sm2::StartPhase>(d.message);
      if (m != kMmPhaseInit && !phase_running) {
        r = Result::wrong_mode;
      } else if (p.variant > 3 || p.passive_speed_rpm > 60 || p.gear > 20 || p.direction > 1 ||
                 p.flywheel > 100 || p.spasm_detection > 2 || p.training_side > 2 ||
                 p.crank_orientation > 1) {
        r = Result::parameter_error;
      } else {
        if (m == kMmPhaseStarted || m == kMmPhaseBreak) {
          // Changing phase: report the finished one.
          sm2::PhaseResult pr;
          pr.phase_counter = phase_counter_++;
          send_unsolicited(pr);
        }
        next = kMmPhaseStarted;
        crank_->set_gear(p.gear);
        passive_phase_ = p.variant == 1;
        crank_->set_passive(passive_phase_, (p.direction ? 1.0 : -1.0) * p.passive_speed_rpm);
      }
      break;
    }
    case Command::pause_phase:
      if (m != kMmPhaseStarted) r = Result::wrong_mode; else next = kMmPhaseBreak;
      if (r == Result::ok) {
        passive_phase_ = false;
        crank_->set_passive(false, 0.0);
      }
      break;
    case Command::stop_phase_training:
      if (m != kMmPhaseInit && !phase_running) {
        r = Result::wrong_mode;
      } else {
        next = kMmStart;
        passive_phase_ = false;
        crank_->set_passive(false, 0.0);
        sm2::PhaseResult pr;
        pr.phase_counter = phase_counter_++;
        send_unsolicited(pr);
      }
      break;
    case Command::set_rotation_direction:
      if (!phase_running && !basic_running) r = Result::wrong_mode;
      else if (value() > 1) r = Result::parameter_error;
      break;
    case Command::set_speed:
      if (!phase_running && !basic_running) r = Result::wrong_mode;
      else if (value() > 60) r = Result::parameter_error;
      // the motor speed: it drives the crank in a passive phase (and in basic training);
      // an active phase keeps the rider free
      else if (basic_running || passive_phase_) crank_->set_passive(true, value());
      break;
    case Command::set_gear:
      if (!phase_running && !basic_running) r = Result::wrong_mode;
      else if (value() > 20) r = Result::parameter_error;
      else crank_->set_gear(value());
      break;
    case Command::set_keyboard_lock:
      if (value() > 1) r = Result::parameter_error;
      break;
    case Command::pause_basic_training:
      if (m != kMmBasicStarted) r = Result::wrong_mode; else next = kMmBasicPaused;
      break;
    case Command::continue_basic_training:
      if (m != kMmBasicPaused) r = Result::wrong_mode; else next = kMmBasicStarted;
      break;
    case Command::stop_basic_training:
      if (!basic_running) r = Result::wrong_mode; else next = kMmStart;
      break;
    default:
      r = Result::parameter_error;
      break;
  }
  ack(pn, c, r);
  if (r == Result::ok) {
    motomed_mode_ = next;
    motomed_done_s_ = t_s + options_.motomed_done_delay_ms / 1000.0;
  }
}

void Rehastim2Device::list_pass(double t_s) {
  ++stats_.list_passes;
  advance_crank(t_s);
  bool any = false;
  // Low-frequency channels only every (n+1)-th pass.
  const bool lf_pass = list_.low_frequency_factor == 0 ||
                       pass_index_ % (list_.low_frequency_factor + 1u) == 0;
  std::size_t slot = 0;
  for (int ch = 0; ch < 8; ++ch) {
    if ((list_.active_channels & (1u << ch)) == 0) continue;
    const sm2::ChannelEntry& e = pulses_.channels[slot++];
    if ((list_.low_frequency_channels & (1u << ch)) != 0 && !lf_pass) continue;
    if (e.current_mA == 0 || e.pulse_width_us == 0) continue;
    const double pw = std::max<double>(e.pulse_width_us, 20.0);  // firmware clamps < 20 us
    crank_->deliver(ch, devices::ChannelPulse{static_cast<double>(e.current_mA), pw,
                                              static_cast<devices::PulseMode>(e.mode)});
    any = true;
  }
  ++pass_index_;
  if (any) stats_.last_pulse_t_s = t_s;
}

void Rehastim2Device::advance_crank(double t_s) { crank_->advance_to(t_s); }

double Rehastim2Device::next_event_s() const noexcept {
  double t = std::numeric_limits<double>::infinity();
  if (!connected_) return next_init_s_;
  t = std::min(t, last_rx_s_ + options_.watchdog_timeout_ms / 1000.0);
  if (mode_ == sm2::StimulationMode::started && list_.main_interval_code != 0) {
    t = std::min(t, next_pass_s_);
  }
  if (options_.motomed) t = std::min(t, next_actual_values_s_);
  if (motomed_done_s_ >= 0.0) t = std::min(t, motomed_done_s_);
  return t;
}

void Rehastim2Device::tick(double t_s) {
  if (!connected_) {
    if (t_s >= next_init_s_) {
      last_init_pn_ = counter_;
      send_unsolicited(sm2::ByteCommand{Command::init, sm2::kProtocolVersion});
      ++stats_.inits_sent;
      next_init_s_ = t_s + options_.init_repetition_ms / 1000.0;
    }
  } else if (t_s - last_rx_s_ > options_.watchdog_timeout_ms / 1000.0) {
    ++stats_.watchdog_expiries;
    reset_to_handshake(t_s, "watchdog expired (no valid packet for 1200 ms)");
    tick(t_s);
    return;
  }
  if (connected_ && mode_ == sm2::StimulationMode::started && list_.main_interval_code != 0) {
    const double t1 = list_.main_interval_ms() / 1000.0;
    // Catch up pass by pass (a late tick delivers the missed passes at once).
    int guard = 0;
    while (next_pass_s_ <= t_s && guard++ < 1000) {
      list_pass(next_pass_s_);
      next_pass_s_ += t1;
    }
  }
  if (motomed_done_s_ >= 0.0 && t_s >= motomed_done_s_) {
    motomed_done_s_ = -1.0;
    if (connected_) send_unsolicited(sm2::ResultPacket{Command::motomed_command_done, Result::ok});
  }
  if (options_.motomed && connected_ && t_s >= next_actual_values_s_) {
    advance_crank(t_s);
    sm2::ActualValues av;
    av.angle_deg = static_cast<std::uint16_t>(std::lround(crank_->angle_deg()) % 360);
    av.speed_rpm = static_cast<std::int16_t>(std::lround(crank_->speed_rpm()));
    av.torque_dNm = static_cast<std::int16_t>(std::lround(crank_->torque_Nm() * 10.0));
    send_unsolicited(av);
    ++stats_.actual_values_sent;
    const double dt = options_.actual_values_interval_ms / 1000.0;
    next_actual_values_s_ = std::max(next_actual_values_s_ + dt, t_s - dt);
  }
}

void Rehastim2Device::inject_stimulation_error(Result code, double t_s) {
  stop_stimulation(t_s, "StimulationError injected");
  if (connected_) send_unsolicited(sm2::ResultPacket{Command::stimulation_error, code});
}

void Rehastim2Device::inject_motomed_error(Result code, double t_s) {
  (void)t_s;
  motomed_mode_ = kMmStart;
  passive_phase_ = false;
  crank_->set_passive(false, 0.0);
  if (connected_) send_unsolicited(sm2::ResultPacket{Command::motomed_error, code});
}

}  // namespace fesctl::emulator
