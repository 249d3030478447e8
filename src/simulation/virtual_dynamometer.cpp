#include "fesctl/simulation/virtual_dynamometer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/rider_geometry.hpp"

namespace fesctl::simulation {

namespace {

/// a - b wrapped into (-pi, pi].
double angle_difference(double a_rad, double b_rad) noexcept {
  return std::remainder(a_rad - b_rad, stim::kTwoPi);
}

/// d(joint angle)/d(crank angle) of (4.1) and (4.3) by central differences, the leg on `side`.
double knee_arm(const stim::RiderGeometry& g, double phi, stim::Side side) noexcept {
  constexpr double h = 1e-6;
  return (stim::knee_angle_rad(g, phi + h, side) - stim::knee_angle_rad(g, phi - h, side)) / (2.0 * h);
}
double hip_arm(const stim::RiderGeometry& g, double phi, stim::Side side) noexcept {
  constexpr double h = 1e-6;
  return (stim::hip_angle_rad(g, phi + h, side) - stim::hip_angle_rad(g, phi - h, side)) / (2.0 * h);
}

}  // namespace

double opposing_torque_Nm(const plants::VirtualCyclist& cyclist) noexcept {
  const plants::CyclistParameters& p = cyclist.parameters();
  const double phi = cyclist.true_crank_angle_rad();
  double opposing = 0.0;
  for (std::size_t i = 0; i < cyclist.muscle_count(); ++i) {
    const plants::MuscleParameters& m = p.muscles[i];
    const double drive_Nm = m.max_torque_Nm * cyclist.activation(i) * cyclist.fitness(i);
    if (drive_Nm == 0.0) continue;
    // the moment arms of plants/virtual_cyclist.hpp: quadriceps dk + c dh, hamstrings
    // -dk - c dh, gluteus -dh; the crank is held, so the force-velocity factor is 1
    double knee = 0.0, hip = 0.0;
    switch (m.group) {
      case stim::MuscleGroup::quadriceps:
        knee = 1.0;
        hip = m.coactivation_ratio;
        break;
      case stim::MuscleGroup::hamstrings:
        knee = -1.0;
        hip = -m.coactivation_ratio;
        break;
      case stim::MuscleGroup::gluteus:
        hip = -1.0;
        break;
      case stim::MuscleGroup::other:
        break;
    }
    const double knee_Nm = drive_Nm * knee * knee_arm(p.geometry, phi, m.side);
    const double hip_Nm = drive_Nm * hip * hip_arm(p.geometry, phi, m.side);
    opposing -= std::min(0.0, knee_Nm) + std::min(0.0, hip_Nm);
  }
  return opposing;
}

VirtualDynamometer::VirtualDynamometer(SimulatedWorld& world, VirtualDynamometerSettings settings)
    : world_(world), settings_(settings) {
  if (!(settings_.stiffness_Nm_per_rad > 0.0) || !(settings_.damping_Nms >= 0.0) ||
      !(settings_.step_s > 0.0)) {
    throw std::invalid_argument("virtual dynamometer: stiffness and step must be positive, damping >= 0");
  }
}

void VirtualDynamometer::hold_at(double crank_angle_rad) {
  if (!std::isfinite(crank_angle_rad))
    throw std::runtime_error("virtual dynamometer: the crank angle is not finite");
  held_rad_ = stim::wrap_angle(crank_angle_rad);
  world_.cyclist().start(held_rad_, 0.0);
  holding_ = true;
}

devices::DynamometerReading VirtualDynamometer::measure_for(double dt_s) noexcept {
  devices::DynamometerReading out;
  if (!holding_ || !(dt_s > 0.0) || !std::isfinite(dt_s)) return out;
  plants::VirtualCyclist& c = world_.cyclist();
  const double crank_m = c.parameters().geometry.crank_m;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / settings_.step_s - 1e-9)));
  const double h = dt_s / n;
  const double t0 = world_.time_s();
  double force_sum = 0.0, opposing_sum = 0.0, angle_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double error = angle_difference(held_rad_, c.true_crank_angle_rad());
    const double omega = stim::rpm_to_rad_s(c.true_cadence_rpm());
    const double clamp_Nm = settings_.stiffness_Nm_per_rad * error - settings_.damping_Nms * omega;
    c.set_external_torque_Nm(clamp_Nm);
    world_.advance_to(t0 + (k + 1) * h);  // the tick's pulses fire at the first sub-step
    force_sum += -clamp_Nm / crank_m;
    opposing_sum += opposing_torque_Nm(c) / crank_m;
    angle_sum += held_rad_ - angle_difference(held_rad_, c.true_crank_angle_rad());
  }
  out.tangential_force_N = force_sum / n;
  out.opposing_force_N = opposing_sum / n;
  out.held_angle_rad = stim::wrap_angle(angle_sum / n);
  out.valid = std::isfinite(out.tangential_force_N);
  return out;
}

void VirtualDynamometer::release() noexcept {
  holding_ = false;
  world_.cyclist().set_external_torque_Nm(0.0);
}

}  // namespace fesctl::simulation
