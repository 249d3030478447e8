#include "fesctl/devices/sm2_messages.hpp"

namespace fesctl::devices::sm2 {
namespace {

enum class Shape : std::uint8_t {
  unknown, empty, byte, result, stimulation_mode_ack, motomed_mode_ack, init_channel_list,
  start_channel_list, single_pulse, start_phase, phase_result, actual_values
};

Shape shape_of(std::uint8_t id) noexcept {
  switch (static_cast<Command>(id)) {
    case Command::watchdog:
    case Command::get_stimulation_mode:
    case Command::get_motomed_mode:
    case Command::stop_channel_list_mode:
    case Command::pause_phase:
    case Command::stop_phase_training:
    case Command::pause_basic_training:
    case Command::continue_basic_training:
    case Command::stop_basic_training:
      return Shape::empty;
    case Command::init:
    case Command::unknown_command:
    case Command::init_phase_training:
    case Command::set_rotation_direction:
    case Command::set_speed:
    case Command::set_gear:
    case Command::set_keyboard_lock:
    case Command::start_basic_training:
      return Shape::byte;
    case Command::init_ack:
    case Command::init_channel_list_mode_ack:
    case Command::start_channel_list_mode_ack:
    case Command::stop_channel_list_mode_ack:
    case Command::single_pulse_ack:
    case Command::stimulation_error:
    case Command::init_phase_training_ack:
    case Command::start_phase_ack:
    case Command::pause_phase_ack:
    case Command::stop_phase_training_ack:
    case Command::set_rotation_direction_ack:
    case Command::set_speed_ack:
    case Command::set_gear_ack:
    case Command::set_keyboard_lock_ack:
    case Command::start_basic_training_ack:
    case Command::pause_basic_training_ack:
    case Command::continue_basic_training_ack:
    case Command::stop_basic_training_ack:
    case Command::motomed_command_done:
    case Command::motomed_error:
      return Shape::result;
    case Command::get_stimulation_mode_ack: return Shape::stimulation_mode_ack;
    case Command::get_motomed_mode_ack: return Shape::motomed_mode_ack;
    case Command::init_channel_list_mode: return Shape::init_channel_list;
    case Command::start_channel_list_mode: return Shape::start_channel_list;
    case Command::single_pulse: return Shape::single_pulse;
    case Command::start_phase: return Shape::start_phase;
    case Command::phase_result: return Shape::phase_result;
    case Command::actual_values: return Shape::actual_values;
  }
  return Shape::unknown;
}

std::uint8_t u8(Result r) noexcept { return static_cast<std::uint8_t>(static_cast<std::int8_t>(r)); }
std::uint8_t hi(unsigned v) noexcept { return static_cast<std::uint8_t>((v >> 8) & 0xFFu); }
std::uint8_t lo(unsigned v) noexcept { return static_cast<std::uint8_t>(v & 0xFFu); }
std::uint8_t hi_s(int v) noexcept { return hi(static_cast<unsigned>(static_cast<std::uint16_t>(v))); }
std::uint8_t lo_s(int v) noexcept { return lo(static_cast<unsigned>(static_cast<std::uint16_t>(v))); }
std::uint16_t be16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::int16_t be16s(const std::uint8_t* p) noexcept { return static_cast<std::int16_t>(be16(p)); }
Result result_of(std::uint8_t b) noexcept { return static_cast<Result>(static_cast<std::int8_t>(b)); }

// Fills `data` for a message; returns the data size or -1 on an inconsistent message.
struct Writer {
  std::array<std::uint8_t, kMaxDataBytes>& d;
  std::uint8_t& command;

  int operator()(const EmptyCommand& m) const noexcept {
    if (shape_of(static_cast<std::uint8_t>(m.command)) != Shape::empty) return -1;
    command = static_cast<std::uint8_t>(m.command);
    return 0;
  }
  int operator()(const ByteCommand& m) const noexcept {
    if (shape_of(static_cast<std::uint8_t>(m.command)) != Shape::byte) return -1;
    command = static_cast<std::uint8_t>(m.command);
    d[0] = m.value;
    return 1;
  }
  int operator()(const ResultPacket& m) const noexcept {
    if (shape_of(static_cast<std::uint8_t>(m.command)) != Shape::result) return -1;
    command = static_cast<std::uint8_t>(m.command);
    d[0] = u8(m.result);
    return 1;
  }
  int operator()(const StimulationModeAck& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::get_stimulation_mode_ack);
    d[0] = u8(m.result);
    if (m.result != Result::ok) return 1;
    d[1] = static_cast<std::uint8_t>(m.mode);
    return 2;
  }
  int operator()(const MotomedModeAck& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::get_motomed_mode_ack);
    d[0] = u8(m.result);
    if (m.result != Result::ok) return 1;
    d[1] = static_cast<std::uint8_t>(m.mode);
    return 2;
  }
  int operator()(const InitChannelList& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::init_channel_list_mode);
    d[0] = m.low_frequency_factor;
    d[1] = m.active_channels;
    d[2] = m.low_frequency_channels;
    d[3] = m.inter_pulse_code;
    d[4] = hi(m.main_interval_code);
    d[5] = lo(m.main_interval_code);
    d[6] = m.channel_execution;
    return 7;
  }
  int operator()(const StartChannelList& m) const noexcept {
    if (m.count > kMaxStimChannels) return -1;
    command = static_cast<std::uint8_t>(Command::start_channel_list_mode);
    for (std::size_t i = 0; i < m.count; ++i) {
      const ChannelEntry& c = m.channels[i];
      d[4 * i] = c.mode;
      d[4 * i + 1] = hi(c.pulse_width_us);
      d[4 * i + 2] = lo(c.pulse_width_us);
      d[4 * i + 3] = c.current_mA;
    }
    return 4 * m.count;
  }
  int operator()(const SinglePulse& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::single_pulse);
    d[0] = m.channel_index;
    d[1] = hi(m.pulse_width_us);
    d[2] = lo(m.pulse_width_us);
    d[3] = m.current_mA;
    return 4;
  }
  int operator()(const StartPhase& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::start_phase);
    d[0] = m.variant;
    d[1] = m.passive_speed_rpm;
    d[2] = m.gear;
    d[3] = m.direction;
    d[4] = m.flywheel;
    d[5] = m.spasm_detection;
    d[6] = m.training_side;
    d[7] = m.crank_orientation;
    return 8;
  }
  int operator()(const PhaseResult& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::phase_result);
    d[0] = m.phase_counter;
    d[1] = hi(m.passive_distance_10m);
    d[2] = lo(m.passive_distance_10m);
    d[3] = hi(m.active_distance_10m);
    d[4] = lo(m.active_distance_10m);
    d[5] = m.average_power_W;
    d[6] = m.maximum_power_W;
    d[7] = hi(m.duration_s);
    d[8] = lo(m.duration_s);
    d[9] = hi(m.active_duration_s);
    d[10] = lo(m.active_duration_s);
    d[11] = hi(m.work_J);
    d[12] = lo(m.work_J);
    d[13] = m.success_percent;
    d[14] = static_cast<std::uint8_t>(m.symmetry_left_percent);
    d[15] = m.average_muscle_tone_dNm;
    return 16;
  }
  int operator()(const ActualValues& m) const noexcept {
    command = static_cast<std::uint8_t>(Command::actual_values);
    d[0] = hi(m.angle_deg);
    d[1] = lo(m.angle_deg);
    d[2] = hi_s(m.speed_rpm);
    d[3] = lo_s(m.speed_rpm);
    d[4] = hi_s(m.torque_dNm);
    d[5] = lo_s(m.torque_dNm);
    return 6;
  }
};

}  // namespace

bool is_known_command(std::uint8_t id) noexcept { return shape_of(id) != Shape::unknown; }

Command command_of(const Message& message) noexcept {
  std::array<std::uint8_t, kMaxDataBytes> scratch{};
  std::uint8_t command = 0;
  std::visit(Writer{scratch, command}, message);
  return static_cast<Command>(command);
}

std::size_t encode(std::uint8_t packet_number, const Message& message,
                   std::span<std::uint8_t> out) noexcept {
  std::array<std::uint8_t, kMaxDataBytes> data{};
  std::uint8_t command = 0;
  const int size = std::visit(Writer{data, command}, message);
  if (size < 0) return 0;
  return encode_frame(packet_number, command,
                      std::span<const std::uint8_t>(data.data(), static_cast<std::size_t>(size)),
                      out);
}

Decoded decode(const Frame& frame) noexcept {
  Decoded out;
  out.packet_number = frame.packet_number;
  const std::uint8_t* d = frame.data.data();
  const std::size_t n = frame.size;
  const Command command = static_cast<Command>(frame.command);
  auto bad_size = [&]() {
    out.error = DecodeError::bad_payload_size;
    return out;
  };
  switch (shape_of(frame.command)) {
    case Shape::unknown:
      out.error = DecodeError::unknown_command;
      return out;
    case Shape::empty:
      if (n != 0) return bad_size();
      out.message = EmptyCommand{command};
      return out;
    case Shape::byte:
      if (n != 1) return bad_size();
      out.message = ByteCommand{command, d[0]};
      return out;
    case Shape::result:
      if (n != 1) return bad_size();
      out.message = ResultPacket{command, result_of(d[0])};
      return out;
    case Shape::stimulation_mode_ack: {
      if (n < 1 || n > 2) return bad_size();
      StimulationModeAck m{result_of(d[0]), StimulationMode::start};
      if ((m.result == Result::ok) != (n == 2)) return bad_size();
      if (n == 2) m.mode = static_cast<StimulationMode>(d[1]);
      out.message = m;
      return out;
    }
    case Shape::motomed_mode_ack: {
      if (n < 1 || n > 2) return bad_size();
      MotomedModeAck m{result_of(d[0]), 0};
      if ((m.result == Result::ok) != (n == 2)) return bad_size();
      if (n == 2) m.mode = static_cast<std::int8_t>(d[1]);
      out.message = m;
      return out;
    }
    case Shape::init_channel_list:
      if (n != 7) return bad_size();
      out.message = InitChannelList{d[0], d[1], d[2], d[3], be16(d + 4), d[6]};
      return out;
    case Shape::start_channel_list: {
      if (n == 0 || n % 4 != 0 || n > 4 * kMaxStimChannels) return bad_size();
      StartChannelList m;
      m.count = static_cast<std::uint8_t>(n / 4);
      for (std::size_t i = 0; i < m.count; ++i) {
        m.channels[i] = ChannelEntry{d[4 * i], be16(d + 4 * i + 1), d[4 * i + 3]};
      }
      out.message = m;
      return out;
    }
    case Shape::single_pulse:
      if (n != 4) return bad_size();
      out.message = SinglePulse{d[0], be16(d + 1), d[3]};
      return out;
    case Shape::start_phase:
      if (n != 8) return bad_size();
      out.message = StartPhase{d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]};
      return out;
    case Shape::phase_result:
      if (n != 16) return bad_size();
      out.message = PhaseResult{d[0],        be16(d + 1), be16(d + 3),
                                d[5],        d[6],        be16(d + 7),
                                be16(d + 9), be16(d + 11), d[13],
                                static_cast<std::int8_t>(d[14]), d[15]};
      return out;
    case Shape::actual_values:
      if (n != 6) return bad_size();
      out.message = ActualValues{be16(d), be16s(d + 2), be16s(d + 4)};
      return out;
  }
  out.error = DecodeError::unknown_command;
  return out;
}

std::string_view to_string(Command command) noexcept {
  switch (command) {
    case Command::init: return "Init";
    case Command::init_ack: return "InitAck";
    case Command::unknown_command: return "UnknownCommand";
    case Command::watchdog: return "Watchdog";
    case Command::get_stimulation_mode: return "GetStimulationMode";
    case Command::get_stimulation_mode_ack: return "GetStimulationModeAck";
    case Command::get_motomed_mode: return "GetMotomedMode";
    case Command::get_motomed_mode_ack: return "GetMotomedModeAck";
    case Command::init_channel_list_mode: return "InitChannelListMode";
    case Command::init_channel_list_mode_ack: return "InitChannelListModeAck";
    case Command::start_channel_list_mode: return "StartChannelListMode";
    case Command::start_channel_list_mode_ack: return "StartChannelListModeAck";
    case Command::stop_channel_list_mode: return "StopChannelListMode";
    case Command::stop_channel_list_mode_ack: return "StopChannelListModeAck";
    case Command::single_pulse: return "SinglePulse";
    case Command::single_pulse_ack: return "SinglePulseAck";
    case Command::stimulation_error: return "StimulationError";
    case Command::init_phase_training: return "InitPhaseTraining";
    case Command::init_phase_training_ack: return "InitPhaseTrainingAck";
    case Command::start_phase: return "StartPhase";
    case Command::start_phase_ack: return "StartPhaseAck";
    case Command::pause_phase: return "PausePhase";
    case Command::pause_phase_ack: return "PausePhaseAck";
    case Command::stop_phase_training: return "StopPhaseTraining";
    case Command::stop_phase_training_ack: return "StopPhaseTrainingAck";
    case Command::phase_result: return "PhaseResult";
    case Command::actual_values: return "ActualValues";
    case Command::set_rotation_direction: return "SetRotationDirection";
    case Command::set_rotation_direction_ack: return "SetRotationDirectionAck";
    case Command::set_speed: return "SetSpeed";
    case Command::set_speed_ack: return "SetSpeedAck";
    case Command::set_gear: return "SetGear";
    case Command::set_gear_ack: return "SetGearAck";
    case Command::set_keyboard_lock: return "SetKeyboardLock";
    case Command::set_keyboard_lock_ack: return "SetKeyboardLockAck";
    case Command::start_basic_training: return "StartBasicTraining";
    case Command::start_basic_training_ack: return "StartBasicTrainingAck";
    case Command::pause_basic_training: return "PauseBasicTraining";
    case Command::pause_basic_training_ack: return "PauseBasicTrainingAck";
    case Command::continue_basic_training: return "ContinueBasicTraining";
    case Command::continue_basic_training_ack: return "ContinueBasicTrainingAck";
    case Command::stop_basic_training: return "StopBasicTraining";
    case Command::stop_basic_training_ack: return "StopBasicTrainingAck";
    case Command::motomed_command_done: return "MotomedCommandDone";
    case Command::motomed_error: return "MotomedError";
  }
  return "unknown";
}

std::string_view to_string(Result result) noexcept {
  switch (result) {
    case Result::ok: return "ok";
    case Result::transfer_error: return "transfer error (checksum or length)";
    case Result::parameter_error: return "parameter error";
    case Result::wrong_mode: return "wrong mode";
    case Result::motomed_connection_error: return "MOTOmed connection error";
    case Result::incompatible_version: return "incompatible protocol version";
    case Result::invalid_trainer: return "invalid MOTOmed trainer";
    case Result::motomed_busy: return "MOTOmed busy";
    case Result::busy: return "busy";
  }
  return "unknown result code";
}

std::string_view stimulation_error_text(Result code) noexcept {
  switch (code) {
    case Result::transfer_error: return "emergency switch activated or not connected";
    case Result::parameter_error: return "electrode error";
    case Result::wrong_mode: return "stimulation module error";
    default: return "unknown stimulation error";
  }
}

std::string_view to_string(StimulationMode mode) noexcept {
  switch (mode) {
    case StimulationMode::start: return "start";
    case StimulationMode::initialised: return "initialised";
    case StimulationMode::started: return "started";
  }
  return "unknown";
}

std::string_view to_string(DecodeError error) noexcept {
  switch (error) {
    case DecodeError::none: return "none";
    case DecodeError::unknown_command: return "unknown command";
    case DecodeError::bad_payload_size: return "bad payload size";
  }
  return "unknown";
}

}  // namespace fesctl::devices::sm2
