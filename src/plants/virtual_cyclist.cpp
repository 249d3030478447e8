#include "fesctl/plants/virtual_cyclist.hpp"

#include <algorithm>
#include <cmath>

#include "fesctl/plants/muscle_dynamics.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::plants {

VirtualCyclist::VirtualCyclist(CyclistParameters parameters, std::uint64_t seed)
    : p_((parameters.validate(), std::move(parameters))),
      table_(p_),
      encoder_(p_.encoder_bits, p_.sensor_period_s,
               std::max(1, static_cast<int>(std::lround(p_.cadence_window_s / p_.sensor_period_s))),
               p_.cadence_filter_time_constant_s),
      random_(seed),
      muscles_(p_.muscles.size()),
      resistance_Nms_(p_.nominal_resistance_Nms) {
  set_step_factors(p_.integration_step_s);
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const MuscleParameters& mp = p_.muscles[i];
    ActiveMuscle& g = geometry_[i];
    g.side = mp.side == Side::left ? 1 : 0;
    g.inv_max_velocity = 1.0 / mp.max_shortening_velocity_rad_s;
    g.max_lengthening = mp.max_lengthening_factor;
    switch (mp.group) {
      case MuscleGroup::quadriceps:  // knee extension, unwanted hip flexion (Fig. 4.7)
        g.primary_knee = 1.0;
        g.arm_knee = 1.0;
        g.arm_hip = mp.coactivation_ratio;
        break;
      case MuscleGroup::hamstrings:  // knee flexion, hip extension
        g.primary_knee = -1.0;
        g.arm_knee = -1.0;
        g.arm_hip = -mp.coactivation_ratio;
        break;
      case MuscleGroup::gluteus:  // hip extension
        g.primary_hip = -1.0;
        g.arm_hip = -1.0;
        break;
      case MuscleGroup::other:
        break;
    }
  }
  start(0.0, 0.0);
}

VirtualCyclist VirtualCyclist::preset(const std::string& name, std::uint64_t seed) {
  return VirtualCyclist(cyclist_preset(name), seed);
}

void VirtualCyclist::start(double crank_angle_rad, double cadence_rpm) noexcept {
  theta_ = std::isfinite(crank_angle_rad) ? crank_angle_rad : 0.0;
  start_theta_ = theta_;
  omega_ = std::isfinite(cadence_rpm) ? stim::rpm_to_rad_s(cadence_rpm) : 0.0;
  encoder_.reset(theta_, omega_);
  next_sensor_time_s_ = time_s_ + p_.sensor_period_s;
}

void VirtualCyclist::set_resistance(double resistance_Nms) noexcept {
  if (std::isfinite(resistance_Nms) && resistance_Nms >= 0.0) resistance_Nms_ = resistance_Nms;
}

void VirtualCyclist::set_external_torque_Nm(double torque_Nm) noexcept {
  if (std::isfinite(torque_Nm)) external_torque_Nm_ = torque_Nm;
}

bool VirtualCyclist::state_finite() const noexcept {
  bool finite =
      std::isfinite(time_s_) && std::isfinite(theta_) && std::isfinite(omega_) && std::isfinite(noise_Nm_);
  for (const MuscleState& m : muscles_)
    finite = finite && std::isfinite(m.activation) && std::isfinite(m.fitness);
  return finite;
}

double VirtualCyclist::cadence_rpm() const noexcept { return stim::rad_s_to_rpm(encoder_.cadence_rad_s()); }
double VirtualCyclist::true_crank_angle_rad() const noexcept { return stim::wrap_angle(theta_); }
double VirtualCyclist::true_cadence_rpm() const noexcept { return stim::rad_s_to_rpm(omega_); }
double VirtualCyclist::trainer_power_W() const noexcept { return resistance_Nms_ * omega_ * omega_; }
double VirtualCyclist::revolutions() const noexcept { return (theta_ - start_theta_) / stim::kTwoPi; }

double VirtualCyclist::max_received_pulse_width_us(int channel) const noexcept {
  return channel >= 0 && channel < kMaxStimChannels ? max_pw_[static_cast<std::size_t>(channel)] : 0.0;
}
double VirtualCyclist::max_received_current_mA(int channel) const noexcept {
  return channel >= 0 && channel < kMaxStimChannels ? max_current_[static_cast<std::size_t>(channel)] : 0.0;
}

void VirtualCyclist::set_step_factors(double h) noexcept {
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    muscles_[i].rise_factor = first_order_factor(h, p_.muscles[i].activation_time_constant_s);
    muscles_[i].fall_factor = first_order_factor(h, p_.muscles[i].relaxation_time_constant_s);
  }
  factors_step_s_ = h;
}

double VirtualCyclist::recruitment(const MuscleParameters& mp, const ChannelPulse& pulse) const noexcept {
  const double charge_nC = pulse.current_mA * pulse.pulse_width_us;
  const double r = (charge_nC - mp.threshold_charge_nC) / (mp.saturation_charge_nC - mp.threshold_charge_nC);
  return std::clamp(r, 0.0, 1.0);
}

double VirtualCyclist::excitation(const MuscleState& m, const MuscleParameters& mp, double t) const noexcept {
  // The newest pulse whose contraction delay has passed decides (Fig. 4.14).
  for (int k = 0; k < kEventSlots; ++k) {
    const PulseEvent& e = m.events[static_cast<std::size_t>((m.newest - k + kEventSlots) % kEventSlots)];
    // 1 ns slack: t accumulates integration steps, the event time is exact.
    if (e.time_s + mp.contraction_delay_s <= t + 1e-9) {
      // It lasts one pulse period after its onset, and at the end of a train for the
      // relaxation delay after the period (whichever is later: a train stays fused).
      const double end_s = e.time_s + p_.pulse_hold_s + std::max(mp.contraction_delay_s, mp.relaxation_delay_s);
      return t + 1e-9 < end_s ? e.recruitment : 0.0;
    }
  }
  return 0.0;
}

double VirtualCyclist::acceleration(double theta, double omega, double& active_torque) const noexcept {
  const LinkageSample legs = table_.at(theta);
  double tau_muscles = 0.0;
  for (int k = 0; k < active_count_; ++k) {
    const ActiveMuscle& m = active_[static_cast<std::size_t>(k)];
    const double dk = legs.knee_arm[m.side];
    const double dh = legs.hip_arm[m.side];
    const double primary = m.primary_knee * dk + m.primary_hip * dh;  // joint velocity per w
    const double arm = m.arm_knee * dk + m.arm_hip * dh;
    const double fv = std::clamp(1.0 - primary * omega * m.inv_max_velocity, 0.0, m.max_lengthening);
    tau_muscles += m.drive_Nm * fv * arm;
  }
  active_torque = tau_muscles;
  const double inertia = p_.crank_inertia_kgm2 + legs.inertia_kgm2;
  const double friction = p_.static_friction_Nm * omega / (std::abs(omega) + p_.static_friction_smoothing_rad_s) +
                          (p_.viscous_friction_Nms + resistance_Nms_) * omega;
  return (tau_muscles - 0.5 * legs.dinertia_kgm2 * omega * omega - legs.dpotential_Nm - friction + noise_Nm_ +
          external_torque_Nm_) /
         inertia;
}

void VirtualCyclist::collect_active_muscles() noexcept {
  active_count_ = 0;
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const double drive = p_.muscles[i].max_torque_Nm * muscles_[i].activation * muscles_[i].fitness;
    if (drive == 0.0) continue;
    ActiveMuscle m = geometry_[i];
    m.drive_Nm = drive;
    active_[static_cast<std::size_t>(active_count_++)] = m;
  }
}

void VirtualCyclist::step(double h) noexcept {
  const double t = time_s_;
  // RK4 on (theta, omega) with the activations of the step start.
  collect_active_muscles();
  double torque = 0.0, unused = 0.0;
  const double a1 = acceleration(theta_, omega_, torque);
  const double w1 = omega_;
  const double w2 = omega_ + 0.5 * h * a1;
  const double a2 = acceleration(theta_ + 0.5 * h * w1, w2, unused);
  const double w3 = omega_ + 0.5 * h * a2;
  const double a3 = acceleration(theta_ + 0.5 * h * w2, w3, unused);
  const double w4 = omega_ + h * a3;
  const double a4 = acceleration(theta_ + h * w3, w4, unused);
  theta_ += h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
  omega_ += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  active_torque_Nm_ = torque;
  // Activation (exact first order over the step) and fitness (Euler).
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    MuscleState& m = muscles_[i];
    const MuscleParameters& mp = p_.muscles[i];
    const double u = excitation(m, mp, t);
    const double a = m.activation;
    m.fitness += h * fitness_rate(m.fitness, a, mp.fatigue_time_constant_s,
                                  mp.recovery_time_constant_s, mp.min_fitness);
    m.activation = activation_update(a, u, m.rise_factor, m.fall_factor);
  }
  time_s_ = t + h;
  if (time_s_ >= next_sensor_time_s_ - 1e-9) {
    next_sensor_time_s_ += p_.sensor_period_s;
    const double decay = std::exp(-p_.sensor_period_s / p_.torque_noise_time_constant_s);
    noise_Nm_ = noise_Nm_ * decay + p_.torque_noise_Nm * std::sqrt(1.0 - decay * decay) * random_.normal();
    encoder_.sample(theta_);
  }
}

void VirtualCyclist::advance(double dt_s, std::span<const ChannelPulse> pulses) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const std::size_t channels = std::min<std::size_t>(pulses.size(), kMaxStimChannels);
  for (std::size_t c = 0; c < channels; ++c) {
    const ChannelPulse& pulse = pulses[c];
    if (!(pulse.current_mA > 0.0) || !(pulse.pulse_width_us > 0.0)) continue;
    max_pw_[c] = std::max(max_pw_[c], pulse.pulse_width_us);
    max_current_[c] = std::max(max_current_[c], pulse.current_mA);
  }
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const MuscleParameters& mp = p_.muscles[i];
    const std::size_t c = static_cast<std::size_t>(mp.channel);
    if (c >= channels) continue;
    const ChannelPulse& pulse = pulses[c];
    if (!(pulse.current_mA > 0.0) || !(pulse.pulse_width_us > 0.0)) continue;
    MuscleState& m = muscles_[i];
    m.newest = (m.newest + 1) % kEventSlots;
    m.events[static_cast<std::size_t>(m.newest)] = {time_s_, recruitment(mp, pulse)};
  }
  const double end_s = time_s_ + dt_s;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / p_.integration_step_s - 1e-9)));
  const double h = dt_s / n;
  if (std::abs(h - factors_step_s_) > 1e-15) set_step_factors(h);
  for (int k = 0; k < n; ++k) step(h);
  time_s_ = end_s;
}

}  // namespace fesctl::plants
