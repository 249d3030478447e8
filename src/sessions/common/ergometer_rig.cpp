#include "fesctl/sessions/common/ergometer_rig.hpp"
#include "fesctl/base/checks.hpp"
#include "fesctl/sessions/common/manual_intensity.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/ergometer_calibration.hpp"
#include "fesctl/devices/stimulator.hpp"
#include "fesctl/estimation/crank_ekf.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/plants/motorised_ergometer.hpp"
#include "fesctl/runtime/live_feed.hpp"
#include "fesctl/runtime/operator_stop.hpp"
#include "fesctl/runtime/wall_pacer.hpp"
#include "fesctl/simulation/simulated_motorised_ergometer.hpp"

namespace fesctl::sessions {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kAngleCount_deg = 360.0 / 256.0;  // the 8-bit absolute sensor (§5.4.2)

/// The stimulator of the virtual rider in one-shot channel-list mode (§5.5.3): each
/// update() is one pass of the list, delivered with the next tick of the device; the PC
/// times the stimulation period.
class OneShotStimulator final : public devices::Stimulator {
 public:
  void start(const devices::ChannelListConfig& config) override {
    if (!config.one_shot)
      throw std::invalid_argument("ergometer rig: the stimulator runs in one-shot mode only");
    config_ = config;
    status_ = {};
    status_.running = true;
  }
  void update(std::span<const stim::ChannelPulse> pulses) noexcept override {
    count_ = 0;
    if (!status_.running) return;
    for (std::size_t c = 0; c < pulses.size() && c < pending_.size(); ++c) {
      pending_[c] = config_.active[c] ? pulses[c] : stim::ChannelPulse{};
      count_ = c + 1;
    }
  }
  void stop() noexcept override {
    status_.running = false;
    count_ = 0;
  }
  devices::StimulatorStatus status() const noexcept override { return status_; }
  /// The pulses of the last update(), once (one-shot); cleared afterwards.
  std::span<const stim::ChannelPulse> take() noexcept {
    const std::size_t n = count_;
    count_ = 0;
    return {pending_.data(), n};
  }

 private:
  devices::ChannelListConfig config_;
  devices::StimulatorStatus status_;
  std::array<stim::ChannelPulse, stim::kMaxStimChannels> pending_{};
  std::size_t count_ = 0;
};

devices::ErgometerCalibration truth_calibration(const plants::ErgometerTruth& t) {
  // what the calibration procedure of §5.4.1 recovers (docs/ergometer.md)
  devices::ErgometerCalibration c;
  c.k_ma_Nm = t.k_ma_Nm;
  c.k_mb_Nm = t.k_mb_Nm;
  c.k_lower_a_Nm = t.k_lower_a_Nm;
  c.k_lower_b_Nm = t.k_lower_b_Nm;
  c.k_upper_a_Nm = t.k_upper_a_Nm;
  return c;
}

estimation::CrankEkfParameters ekf_parameters(const ErgometerRigSettings& s) {
  estimation::CrankEkfParameters p = estimation::CrankEkfParameters::configuration2();
  p.step_s = s.tick_s;
  p.Rw(2, 2) = s.k_omega_random_walk_variance;
  return p;
}

}  // namespace

void ErgometerRigSettings::validate() const {
  if (!(tick_s > 0.0 && tick_s <= 0.05)) input_error("tick_s", tick_s, "must be in (0, 0.05] s");
  if (controller_every_ticks < 1)
    input_error("controller_every_ticks", controller_every_ticks, "must be at least 1");
  if (stimulation_every_ticks < 1)
    input_error("stimulation_every_ticks", stimulation_every_ticks, "must be at least 1");
  if (onset_ramp_pulses < 0) input_error("onset_ramp_pulses", onset_ramp_pulses, "must be at least 0");
  if (!(max_pulse_width_us > 0.0))
    input_error("max_pulse_width_us", max_pulse_width_us, "must be greater than 0");
  if (!(max_cadence_rpm > 0.0)) input_error("max_cadence_rpm", max_cadence_rpm, "must be greater than 0");
  if (!(k_omega_random_walk_variance >= 0.0)) {
    input_error("k_omega_random_walk_variance", k_omega_random_walk_variance, "must be at least 0");
  }
}

void ErgometerTrace::reserve(std::size_t rows) {
  for (std::vector<double>* v :
       {&t_s, &reference_rpm, &cadence_rpm, &angle_deg, &true_cadence_rpm, &duty_percent, &pulse_width_us,
        &motor_moment_Nm, &active_torque_Nm, &sensed_cadence_rpm}) {
    v->reserve(v->size() + rows);
  }
}

stim::PatternSettings ergometer_pattern(const std::string& subject,
                                        const std::vector<stim::MuscleGroup>& muscles) {
  stim::PatternSettings p = plants::subject_preset(subject).pattern;
  if (!muscles.empty()) {
    std::erase_if(p.channels, [&](const stim::ChannelSettings& c) {
      return std::find(muscles.begin(), muscles.end(), c.muscle) == muscles.end();
    });
    if (p.channels.empty())
      throw std::invalid_argument(
          fmt::format("subject = '{}': its pattern has none of the muscles asked for", subject));
  }
  return p;
}

struct ErgometerRig::Impl {
  Impl(const ErgometerRigSettings& s, stim::PatternSettings pattern_settings)
      : subject(plants::subject_preset(s.subject)),
        device(plants::ErgometerParameters{}, plants::VirtualCyclist(subject.cyclist, s.seed)),
        ergometer(device, truth_calibration(device.parameters().truth), true),
        pattern(std::move(pattern_settings)),
        ekf(ekf_parameters(s)) {}

  plants::VirtualSubject subject;
  plants::MotorisedErgometer device;
  simulation::SimulatedMotorisedErgometer ergometer;
  OneShotStimulator stimulator;
  stim::StimulationPattern pattern;
  estimation::CrankEkf ekf;
  std::array<stim::ChannelPulse, stim::kMaxStimChannels> pulses{};
  ErgometerPhase phase;
  double phase_end_s = 0.0;
  std::int64_t k = 0;
  std::uint32_t last_sequence = 0;
  double duty_percent = 0.0;
  double pulse_width_us = 0.0;
  double sensed_cadence_T_rpm = 0.0;  ///< the device's latest omega_T sample
  bool stopped = false;
  ErgometerPhaseResult result;
  runtime::LiveFeed* live = nullptr;              ///< the installed live view (`--live`), if any
  bool paced = runtime::wall_pacing_requested();  ///< `--realtime`: wait for the wall clock
  runtime::WallPacer pacer;
  std::uint32_t live_trial = 0;

  /// One live sample from the values just recorded: allocates nothing, never waits.
  void publish_live(double t_s, double cadence_rpm) noexcept {
    runtime::LiveSample sample;
    sample.trial = live_trial;
    sample.t_s = t_s;
    sample.cadence_rpm = cadence_rpm;
    sample.reference_rpm = phase.reference_rpm;
    sample.angle_rad = ekf.angle_rad();
    sample.torque_Nm = ekf.motor_moment_Nm();
    sample.resistance = phase.motor != nullptr ? duty_percent : std::nan("");
    sample.power_W = std::nan("");
    std::uint32_t channels = 0;
    for (const stim::ChannelSettings& c : pattern.settings().channels) {
      if (channels == runtime::kLiveMaxChannels) break;
      sample.pulse_width_us[channels++] = pulses[static_cast<std::size_t>(c.channel)].pulse_width_us;
    }
    sample.channel_count = channels;
    live->publish(sample);
  }
};

ErgometerRig::ErgometerRig(const ErgometerRigSettings& settings, stim::PatternSettings pattern)
    : settings_(settings), timing_(settings.tick_s) {
  settings_.validate();
  pattern.decision_period_s = settings_.tick_s;
  pattern.stimulation_period_decisions = settings_.stimulation_every_ticks;
  pattern.onset_ramp_pulses = settings_.onset_ramp_pulses;
  pattern.inhibit_reactivation = true;
  for (stim::ChannelSettings& c : pattern.channels) {
    c.limits.max_pulse_width_us = std::min(c.limits.max_pulse_width_us, settings_.max_pulse_width_us);
  }
  impl_ = std::make_unique<Impl>(settings_, std::move(pattern));
  devices::ChannelListConfig config;
  config.one_shot = true;
  config.main_period_ms = 1e3 * settings_.tick_s * settings_.stimulation_every_ticks;
  for (const stim::ChannelSettings& c : impl_->pattern.settings().channels)
    config.active[static_cast<std::size_t>(c.channel)] = true;
  impl_->stimulator.start(config);
}

ErgometerRig::~ErgometerRig() = default;

void ErgometerRig::start(double angle_deg, double cadence_rpm) {
  impl_->device.start(angle_deg, cadence_rpm);
  impl_->ekf.reset();
  impl_->pattern.reset();
}

void ErgometerRig::isokinetic(double cadence_rpm) {
  devices::Ergometer& e = impl_->ergometer;
  e.set_mode(devices::ErgometerMode::isokinetic);
  e.set_moment_limits_Nm(-1e3, 1e3);  // clamped to the device's range: m_lower most negative, m_upper max
  e.set_static_compensation_Nm(0.0);
  e.set_motor_cadence_rpm(cadence_rpm);
}

void ErgometerRig::isotonic(double base_cadence_rpm, double lower_limit_Nm, double static_compensation_Nm) {
  devices::Ergometer& e = impl_->ergometer;
  e.set_mode(devices::ErgometerMode::isotonic);
  e.set_moment_limits_Nm(lower_limit_Nm, 1e3);
  e.set_static_compensation_Nm(static_compensation_Nm);
  e.set_motor_cadence_rpm(base_cadence_rpm);
}

void ErgometerRig::duty_cycle_mode() { impl_->ergometer.set_mode(devices::ErgometerMode::duty_cycle); }

void ErgometerRig::begin(const ErgometerPhase& phase, ErgometerTrace& trace) {
  if (!(phase.duration_s > 0.0) || !std::isfinite(phase.duration_s))
    input_error("phase.duration_s", phase.duration_s, "must be > 0");
  Impl& m = *impl_;
  m.phase = phase;
  m.phase_end_s = m.device.time_s() + phase.duration_s;
  m.stopped = false;
  m.result = {};
  m.result.stop_time_s = m.phase_end_s;
  m.k = 0;
  // The live view gets the rows the trace gets (this rig records in memory, not through a
  // SignalRecorder); the session's progress line names the phase.
  m.live = runtime::installed_live_feed();
  if (m.live != nullptr) m.live_trial = m.live->begin_trial("ergometer");
  const auto ticks = static_cast<std::size_t>(std::ceil(phase.duration_s / settings_.tick_s)) + 1;
  trace.reserve(ticks / static_cast<std::size_t>(settings_.controller_every_ticks) + 2);
}

bool ErgometerRig::tick(ErgometerTrace& trace) noexcept {
  Impl& m = *impl_;
  if (m.stopped || m.device.time_s() >= m.phase_end_s - 1e-9) return false;
  // 1. the devices advance under last tick's one-shot pulses
  m.device.advance(settings_.tick_s, m.stimulator.take());
  if (m.paced) m.pacer.wait_until(m.device.time_s());
  const auto t0 = std::chrono::steady_clock::now();
  const double t = m.device.time_s();
  // 0. the operator stop (Ctrl-C, the live view's button): no pulse from this tick on
  if (runtime::operator_stop_requested()) {
    m.stimulator.stop();
    m.ergometer.set_duty_cycle_percent(0.0);
    m.stopped = true;
    m.result.stop_reason = "operator_stop";
    m.result.stop_time_s = t;
    return false;
  }
  // 2. sense
  const devices::CrankSample s = m.ergometer.read();
  estimation::CrankMeasurement y;
  if (s.valid && s.sequence != m.last_sequence) {
    m.last_sequence = s.sequence;
    y.has_serial = true;
    y.cadence_T_rpm = s.cadence_rpm;
    y.motor_moment_Nm = s.torque_Nm;
    m.sensed_cadence_T_rpm = s.cadence_rpm;
  }
  if (std::isfinite(s.angle_rad)) {
    y.has_angle = true;
    y.angle_deg = s.angle_rad * kDegPerRad + 0.5 * kAngleCount_deg;  // centre of the count
  }
  // 3. EKF
  m.ekf.step(y);
  m.ergometer.set_k_omega(m.ekf.k_omega());
  const double cadence = m.ekf.cadence_rpm();
  // 6. supervision (before anything is commanded from the estimate)
  if (!std::isfinite(cadence) || std::abs(cadence) > settings_.max_cadence_rpm) {
    m.stimulator.stop();
    m.ergometer.set_duty_cycle_percent(0.0);
    m.stopped = true;
    m.result.stop_reason = std::isfinite(cadence) ? "cadence_out_of_range" : "cadence_not_finite";
    m.result.stop_time_s = t;
    return false;
  }
  // 4. the pattern from the estimated angle and cadence, every tick
  m.pulse_width_us = m.phase.intensity != nullptr        ? m.phase.intensity->pulse_width_us(t)
                     : m.phase.pulse_width_us != nullptr ? m.phase.pulse_width_us->value_at(t)
                                                         : 0.0;
  m.pattern.decide(m.ekf.angle_rad(), cadence,
                   std::clamp(m.pulse_width_us, 0.0, settings_.max_pulse_width_us), m.pulses);
  m.stimulator.update(m.pulses);
  // 5. the motor controller every controller_every_ticks, from the down-sampled cadence
  const bool controller_tick = m.k % settings_.controller_every_ticks == 0;
  if (controller_tick && m.phase.motor != nullptr) {
    m.duty_percent = m.phase.motor->duty_percent(t, m.phase.reference_rpm, cadence);
    m.ergometer.set_duty_cycle_percent(m.duty_percent);
  }
  // 7. record
  if (controller_tick) {
    trace.t_s.push_back(t);
    trace.reference_rpm.push_back(m.phase.reference_rpm);
    trace.cadence_rpm.push_back(cadence);
    trace.angle_deg.push_back(m.ekf.angle_deg());
    trace.true_cadence_rpm.push_back(m.device.true_cadence_rpm());
    trace.duty_percent.push_back(m.phase.motor != nullptr ? m.duty_percent : std::nan(""));
    trace.pulse_width_us.push_back(m.pulse_width_us);
    trace.motor_moment_Nm.push_back(m.ekf.motor_moment_Nm());
    trace.active_torque_Nm.push_back(m.device.rider_active_torque_Nm());
    trace.sensed_cadence_rpm.push_back(m.ekf.k_omega() * m.sensed_cadence_T_rpm);
    if (m.live != nullptr) m.publish_live(t, cadence);
  }
  ++m.k;
  timing_.add_tick(0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return true;
}

ErgometerPhaseResult ErgometerRig::run(const ErgometerPhase& phase, ErgometerTrace& trace) {
  begin(phase, trace);
  while (tick(trace)) {}
  impl_->result.completed = !impl_->stopped;
  return impl_->result;
}

double ErgometerRig::time_s() const noexcept { return impl_->device.time_s(); }
double ErgometerRig::estimated_cadence_rpm() const noexcept { return impl_->ekf.cadence_rpm(); }
double ErgometerRig::estimated_angle_deg() const noexcept { return impl_->ekf.angle_deg(); }
double ErgometerRig::true_angle_deg() const noexcept { return impl_->device.true_angle_deg(); }
const stim::PatternSettings& ErgometerRig::pattern_settings() const noexcept {
  return impl_->pattern.settings();
}
devices::Ergometer& ErgometerRig::ergometer() noexcept { return impl_->ergometer; }

double peak_to_peak(const std::vector<double>& t_s, const std::vector<double>& values, double from_s,
                    double to_s) {
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (std::size_t i = 0; i < t_s.size() && i < values.size(); ++i) {
    if (t_s[i] < from_s || t_s[i] >= to_s) continue;
    lo = any ? std::min(lo, values[i]) : values[i];
    hi = any ? std::max(hi, values[i]) : values[i];
    any = true;
  }
  return hi - lo;
}

double window_mean(const std::vector<double>& t_s, const std::vector<double>& values, double from_s,
                   double to_s) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t_s.size() && i < values.size(); ++i) {
    if (t_s[i] < from_s || t_s[i] >= to_s) continue;
    sum += values[i];
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

void write_trace_csv(const ErgometerTrace& t, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path));
  out << "t_s,reference_rpm,cadence_rpm,angle_deg,true_cadence_rpm,duty_percent,pulse_width_us,motor_moment_"
         "Nm,active_torque_Nm,sensed_cadence_rpm\n";
  for (std::size_t i = 0; i < t.size(); ++i) {
    out << fmt::format("{:.3f},{},{:.4f},{:.3f},{:.4f},{},{},{:.4f},{:.4f},{:.4f}\n", t.t_s[i],
                       t.reference_rpm[i], t.cadence_rpm[i], t.angle_deg[i], t.true_cadence_rpm[i],
                       t.duty_percent[i], t.pulse_width_us[i], t.motor_moment_Nm[i], t.active_torque_Nm[i],
                       t.sensed_cadence_rpm[i]);
  }
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path));
}

nlohmann::json timing_to_json(const runtime::TimingStatistics& timing) {
  return {{"tick_s", timing.period_s()},
          {"ticks", timing.compute_s().count},
          {"compute_mean_us", 1e6 * timing.compute_s().mean},
          {"compute_max_us", 1e6 * timing.compute_s().max},
          {"overruns", timing.overruns()}};
}

}  // namespace fesctl::sessions
