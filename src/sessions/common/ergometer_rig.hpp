#pragma once
// The rig of the motorised-ergometer sessions (thesis §5.5-5.7): the virtual motorised
// ergometer with its rider (plants/motorised_ergometer.hpp) seen through its device
// interface (simulation::SimulatedMotorisedErgometer, devices::Ergometer), a stimulator
// driven in one-shot channel-list mode, and the 5 ms loop of §5.5.3:
//
//   every tick t_k = 5 ms (in step with the EKF, §5.4.3):
//     1. the devices advance one tick under the pulses sent last tick (one-shot: each
//        update() is one pass of the channel list);
//     2. sense: the serial sample (cadence count, calibrated moment, delta1 when new) and
//        the 8-bit absolute angle (measurement configuration 2, delta2 every tick);
//     3. the crank EKF (5.23)-(5.26); its k_omega goes to the device's cadence set-point
//        conversion (5.17);
//     4. the stimulation pattern decides from the estimated angle and cadence: pulses every
//        n ticks (n x 5 ms), onset ramp (§5.5.2), re-activation inhibited for one period
//        after leaving an interval (§5.5.3);
//     5. every controller_every_ticks (20 ms) the motor controller: the duty cycle from the
//        reference and the down-sampled EKF cadence (thesis Fig. 5.23), or nothing when the
//        built-in controller runs;
//     6. supervision: a non-finite or out-of-range cadence estimate stops stimulation and
//        the motor (the phase ends with a stop reason);
//     7. one row of the trace every controller tick.
//
// tick() allocates and throws nothing (the trace is reserved for the phase before it
// starts); the constructor and run() validate and may throw std::invalid_argument.
// The training-mode sessions (isokinetic, isotonic) use the same rig with the built-in
// controller, the customised cadence controller with a MotorCommand.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/devices/ergometer.hpp"
#include "fesctl/runtime/step_schedule.hpp"
#include "fesctl/runtime/timing_statistics.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::sessions {

struct ErgometerRigSettings {
  std::string subject = "S1";  ///< virtual rider (plants::subject_preset)
  std::uint64_t seed = 1;
  double tick_s = 0.005;             ///< t_k of the EKF and the pattern checks (§5.5.3)
  int controller_every_ticks = 4;    ///< motor controller every 20 ms (§5.7.1)
  int stimulation_every_ticks = 10;  ///< pulses every n ticks: 20 Hz (Table 5.6)
  int onset_ramp_pulses = 2;         ///< §5.5.2
  double max_pulse_width_us = 500.0;
  double max_cadence_rpm = 90.0;               ///< supervision: |estimated cadence| above stops the phase
  double k_omega_random_walk_variance = 1e-4;  ///< R_w's k_omega entry, as crank_estimation_trial
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// What drives the motor's PWM duty cycle, called every controller tick.
class MotorCommand {
 public:
  virtual ~MotorCommand() = default;
  /// Duty cycle (percent) at time t_s from the reference and the estimated cadence.
  virtual double duty_percent(double t_s, double reference_rpm, double cadence_rpm) noexcept = 0;
};

/// One phase of a trial: what drives the motor and the pulse width, and how long.
class ManualIntensity;  // manual_intensity.hpp

struct ErgometerPhase {
  double duration_s = 0.0;
  MotorCommand* motor = nullptr;                          ///< nullptr: the device's built-in controller
  const runtime::StepSchedule* pulse_width_us = nullptr;  ///< nullptr: no stimulation
  const ManualIntensity* intensity = nullptr;  ///< the manual intensity (a dial); replaces pulse_width_us
  double reference_rpm = 0.0;                             ///< for the motor command and the record
};

/// One row per controller tick (20 ms). cadence_rpm is the EKF's; sensed_cadence_rpm the
/// device's own latest cadence sample scaled to the crank, k^_omega omega_T (5.5).
struct ErgometerTrace {
  std::vector<double> t_s, reference_rpm, cadence_rpm, angle_deg, true_cadence_rpm, duty_percent,
      pulse_width_us, motor_moment_Nm, active_torque_Nm, sensed_cadence_rpm;
  void reserve(std::size_t rows);
  std::size_t size() const { return t_s.size(); }
};

struct ErgometerPhaseResult {
  bool completed = false;
  std::string stop_reason = "end_of_test";  ///< or what the supervision saw
  double stop_time_s = 0.0;
};

class ErgometerRig {
 public:
  /// The rider of settings.subject on the virtual ergometer; `pattern` with its timing set
  /// to the rig's (decisions every tick, pulses every stimulation_every_ticks, ramp).
  ErgometerRig(const ErgometerRigSettings& settings, stim::PatternSettings pattern);
  ~ErgometerRig();
  ErgometerRig(const ErgometerRig&) = delete;
  ErgometerRig& operator=(const ErgometerRig&) = delete;

  /// Places the crank at the angle and cadence (the device's start(), the EKF primed).
  void start(double angle_deg, double cadence_rpm);
  /// Built-in controller, isokinetic (§5.6.1): m_upper at its maximum, m_lower at its most
  /// negative, the cadence reference.
  void isokinetic(double cadence_rpm);
  /// Built-in controller, isotonic (§5.6.2): base cadence with m_upper at its maximum and
  /// the resisting moment m_R = m_lower + M^_s (5.32) from the static compensation.
  void isotonic(double base_cadence_rpm, double lower_limit_Nm, double static_compensation_Nm);
  /// PWM duty-cycle mode: the motor controller is the caller's (§5.7).
  void duty_cycle_mode();

  /// Runs the phase from the current time, appending to the trace (reserved here).
  ErgometerPhaseResult run(const ErgometerPhase& phase, ErgometerTrace& trace);

  /// Prepares a phase (reserves the trace); then tick() may be called one by one.
  void begin(const ErgometerPhase& phase, ErgometerTrace& trace);
  /// One 5 ms tick; false once the phase is over or the supervision stopped it.
  bool tick(ErgometerTrace& trace) noexcept;

  double time_s() const noexcept;
  double estimated_cadence_rpm() const noexcept;
  double estimated_angle_deg() const noexcept;
  double true_angle_deg() const noexcept;
  const stim::PatternSettings& pattern_settings() const noexcept;
  /// Work of each tick (sense, EKF, pattern, controller, record; not the plant simulation).
  const runtime::TimingStatistics& timing() const noexcept { return timing_; }
  devices::Ergometer& ergometer() noexcept;
  const ErgometerRigSettings& settings() const noexcept { return settings_; }

 private:
  struct Impl;
  ErgometerRigSettings settings_;
  std::unique_ptr<Impl> impl_;
  runtime::TimingStatistics timing_;
};

/// The subject's pattern for the ergometer (§5.5), only the channels of `muscles` (all when
/// empty). Throws std::invalid_argument naming the subject when none is left.
stim::PatternSettings ergometer_pattern(const std::string& subject,
                                        const std::vector<stim::MuscleGroup>& muscles = {});

/// Peak to peak of values[i] for t_s[i] in [from_s, to_s); 0 when the window is empty.
double peak_to_peak(const std::vector<double>& t_s, const std::vector<double>& values, double from_s,
                    double to_s);
/// Mean of values[i] for t_s[i] in [from_s, to_s); 0 when the window is empty.
double window_mean(const std::vector<double>& t_s, const std::vector<double>& values, double from_s,
                   double to_s);

/// Writes the trace as CSV (one row per controller tick); throws std::runtime_error naming
/// the path when it cannot be written.
void write_trace_csv(const ErgometerTrace& trace, const std::string& path);

/// Timing of the loop's ticks as summary.json carries it.
nlohmann::json timing_to_json(const runtime::TimingStatistics& timing);

}  // namespace fesctl::sessions
