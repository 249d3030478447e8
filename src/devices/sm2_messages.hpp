#pragma once
// ScienceMode2 commands and packets (RehaStim2 stimulation and MOTOmed), typed.
//
// Every command id of the protocol (ScienceMode2 v1.24 §4, ids in sciencemode.md §1.8)
// maps onto one of the message shapes below; encode() produces the wire bytes of a frame
// (sm2_frame.hpp) and decode() turns a verified frame back into the message. Multi-byte
// fields are MSB first on the wire (the document's tables; its prose says "little
// endian", which every field table and every implementation contradicts). Signed fields
// are two's complement. Both directions are here, so the driver and the emulator share
// one codec. encode() and decode() allocate and throw nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>

#include "fesctl/devices/sm2_frame.hpp"
#include "fesctl/devices/stimulator.hpp"

namespace fesctl::devices::sm2 {

enum class Command : std::uint8_t {
  init = 1,
  init_ack = 2,
  unknown_command = 3,
  watchdog = 4,
  get_stimulation_mode = 10,
  get_stimulation_mode_ack = 11,
  get_motomed_mode = 12,
  get_motomed_mode_ack = 13,
  init_channel_list_mode = 30,
  init_channel_list_mode_ack = 31,
  start_channel_list_mode = 32,
  start_channel_list_mode_ack = 33,
  stop_channel_list_mode = 34,
  stop_channel_list_mode_ack = 35,
  single_pulse = 36,
  single_pulse_ack = 37,
  stimulation_error = 38,
  init_phase_training = 50,
  init_phase_training_ack = 51,
  start_phase = 52,
  start_phase_ack = 53,
  pause_phase = 54,
  pause_phase_ack = 55,
  stop_phase_training = 56,
  stop_phase_training_ack = 57,
  phase_result = 58,
  actual_values = 60,
  set_rotation_direction = 70,
  set_rotation_direction_ack = 71,
  set_speed = 72,
  set_speed_ack = 73,
  set_gear = 74,
  set_gear_ack = 75,
  set_keyboard_lock = 76,
  set_keyboard_lock_ack = 77,
  start_basic_training = 80,
  start_basic_training_ack = 81,
  pause_basic_training = 82,
  pause_basic_training_ack = 83,
  continue_basic_training = 84,
  continue_basic_training_ack = 85,
  stop_basic_training = 86,
  stop_basic_training_ack = 87,
  motomed_command_done = 89,
  motomed_error = 90,
};
std::string_view to_string(Command command) noexcept;
/// True when `id` is a command id of the protocol.
bool is_known_command(std::uint8_t id) noexcept;

/// Result / error codes (§5.1), a signed byte on the wire.
enum class Result : std::int8_t {
  ok = 0,
  transfer_error = -1,
  parameter_error = -2,
  wrong_mode = -3,
  motomed_connection_error = -4,
  incompatible_version = -5,
  invalid_trainer = -6,
  motomed_busy = -7,
  busy = -8,
};
std::string_view to_string(Result result) noexcept;

/// StimulationError (38) codes.
inline constexpr Result kEmergencySwitch = Result::transfer_error;   // -1
inline constexpr Result kElectrodeError = Result::parameter_error;   // -2
inline constexpr Result kModuleError = Result::wrong_mode;           // -3
std::string_view stimulation_error_text(Result code) noexcept;

enum class StimulationMode : std::uint8_t { start = 0, initialised = 1, started = 2 };
std::string_view to_string(StimulationMode mode) noexcept;

inline constexpr std::uint8_t kProtocolVersion = 1;

// Ranges of the protocol (§4.3 of the document, sciencemode.md §1.9, §1.11).
inline constexpr int kMaxCurrent_mA = 130;
inline constexpr int kMaxPulseWidth_us = 500;
inline constexpr int kMinFirmwarePeriod_ms = 8;  ///< t1 and t2 firmware minimum
inline constexpr int kMaxMainIntervalCode = 2048;  ///< t1 = code * 0.5 ms + 1 ms
inline constexpr int kMaxLowFrequencyFactor = 7;

// ---- message shapes --------------------------------------------------------------------

/// Commands without data: Watchdog, GetStimulationMode, GetMotomedMode,
/// StopChannelListMode, PausePhase, StopPhaseTraining, Pause/Continue/StopBasicTraining.
struct EmptyCommand {
  Command command = Command::watchdog;
};

/// Commands and packets with one unsigned data byte: Init (protocol version),
/// UnknownCommand (the offending id), InitPhaseTraining and StartBasicTraining (trainer
/// 0 leg / 1 arm), SetRotationDirection (0 backward / 1 forward), SetSpeed (rpm),
/// SetGear (0..20), SetKeyboardLock (0/1).
struct ByteCommand {
  Command command = Command::init;
  std::uint8_t value = 0;
};

/// Packets with one signed result byte: InitAck, every "...Ack" of §1.8 except the two
/// mode acks, StimulationError, MotomedCommandDone, MotomedError.
struct ResultPacket {
  Command command = Command::init_ack;
  Result result = Result::ok;
};

/// GetStimulationModeAck (11): the mode byte is present only when result == ok.
struct StimulationModeAck {
  Result result = Result::ok;
  StimulationMode mode = StimulationMode::start;
};

/// GetMotomedModeAck (13): mode 0 start, 1 phase init, 2 phase started, 3 phase break,
/// 4 basic started, 5 basic pause, 6 busy, -1 connection error.
struct MotomedModeAck {
  Result result = Result::ok;
  std::int8_t mode = 0;
};

/// InitChannelListMode (30), 7 data bytes.
struct InitChannelList {
  std::uint8_t low_frequency_factor = 0;    ///< 0..7
  std::uint8_t active_channels = 0;         ///< bit0 = channel 1
  std::uint8_t low_frequency_channels = 0;  ///< bit0 = channel 1
  std::uint8_t inter_pulse_code = 0;        ///< t2 = code * 0.5 ms + 1.5 ms
  std::uint16_t main_interval_code = 0;     ///< t1 = code * 0.5 ms + 1 ms; 0 = one-shot
  std::uint8_t channel_execution = 0;       ///< 0 = fixed 1.5 ms slots
  double inter_pulse_ms() const noexcept { return inter_pulse_code * 0.5 + 1.5; }
  double main_interval_ms() const noexcept { return main_interval_code * 0.5 + 1.0; }
};

struct ChannelEntry {
  std::uint8_t mode = 0;  ///< 0 single, 1 doublet, 2 triplet
  std::uint16_t pulse_width_us = 0;
  std::uint8_t current_mA = 0;
};

/// StartChannelListMode (32): one entry per active channel, increasing channel order.
struct StartChannelList {
  std::uint8_t count = 0;
  std::array<ChannelEntry, kMaxStimChannels> channels{};
};

/// SinglePulse (36): channel index 0..7 (zero-based).
struct SinglePulse {
  std::uint8_t channel_index = 0;
  std::uint16_t pulse_width_us = 0;
  std::uint8_t current_mA = 0;
};

/// StartPhase (52), 8 data bytes (MOTOmed phase training).
struct StartPhase {
  std::uint8_t variant = 0;            ///< 0 active, 1 passive, 2 symmetry, 3 MOTOmax game
  std::uint8_t passive_speed_rpm = 0;  ///< 0..60 (0..90 Parkinson devices)
  std::uint8_t gear = 0;               ///< 0..20
  std::uint8_t direction = 1;          ///< 0 backward, 1 forward
  std::uint8_t flywheel = 0;           ///< 0..100
  std::uint8_t spasm_detection = 0;    ///< 0 off, 1 on, 2 on with direction restoration
  std::uint8_t training_side = 0;      ///< 0 both, 1 left, 2 right
  std::uint8_t crank_orientation = 0;  ///< 0 diagonal, 1 equal
};

/// PhaseResult (58), 16 data bytes.
struct PhaseResult {
  std::uint8_t phase_counter = 0;
  std::uint16_t passive_distance_10m = 0;
  std::uint16_t active_distance_10m = 0;
  std::uint8_t average_power_W = 0;
  std::uint8_t maximum_power_W = 0;
  std::uint16_t duration_s = 0;
  std::uint16_t active_duration_s = 0;
  std::uint16_t work_J = 0;
  std::uint8_t success_percent = 0;
  std::int8_t symmetry_left_percent = 0;
  std::uint8_t average_muscle_tone_dNm = 0;
};

/// ActualValues (60), every 20 ms: angle of the left crank from 12 o'clock (degrees),
/// speed (rpm, + forward), torque (dNm, + patient drives, - motor drives).
struct ActualValues {
  std::uint16_t angle_deg = 0;
  std::int16_t speed_rpm = 0;
  std::int16_t torque_dNm = 0;
};

using Message = std::variant<EmptyCommand, ByteCommand, ResultPacket, StimulationModeAck,
                             MotomedModeAck, InitChannelList, StartChannelList, SinglePulse,
                             StartPhase, PhaseResult, ActualValues>;

/// The command id a message goes out with.
Command command_of(const Message& message) noexcept;

/// Encodes `message` as a frame with `packet_number`. Returns the frame size, or 0 when
/// the message is inconsistent (a shape used with a command id of another shape, more
/// than 8 channels) or `out` is smaller than kMaxFrameBytes.
std::size_t encode(std::uint8_t packet_number, const Message& message,
                   std::span<std::uint8_t> out) noexcept;

enum class DecodeError : std::uint8_t { none, unknown_command, bad_payload_size };
std::string_view to_string(DecodeError error) noexcept;

struct Decoded {
  std::uint8_t packet_number = 0;
  Message message{};
  DecodeError error = DecodeError::none;
};

/// Interprets a verified frame. UnknownCommand/payload-size problems are reported, never
/// thrown.
Decoded decode(const Frame& frame) noexcept;

}  // namespace fesctl::devices::sm2
