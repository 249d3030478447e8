#pragma once
// The virtual dynamometer of isometric pattern finding (thesis §4.4.3): the crank of the
// virtual cyclist is held at an angle by a stiff position clamp (an external torque
// K (phi_held - phi) - D omega at the crank, updated every millisecond), and the clamp's
// torque is the reading: the pedal pushes on the gauge with the tangential force
// F = -tau_clamp / l_c. At rest F is the legs' gravity; with one muscle stimulated the
// difference to the rest reading is that muscle's isometric crank torque / l_c. The
// co-activation reading is opposing_torque_Nm() / l_c: what an observer of the muscles sees
// working against the cycling direction. measure_for() allocates and throws nothing.
#include "fesctl/devices/isometric_dynamometer.hpp"
#include "fesctl/simulation/simulated_world.hpp"

namespace fesctl::simulation {

/// The part of the muscle torques at the crank that works against the cycling direction,
/// N m (>= 0): the negative knee and hip shares of every active muscle (e.g. the unwanted
/// hip flexion of the quadriceps, Fig. 4.7), from the muscles' activation and fitness and
/// the joint moment arms d(joint angle)/d(crank angle) of (4.1) and (4.3) at the crank's
/// angle, with the arms of plants/virtual_cyclist.hpp (the crank held: no force-velocity
/// factor).
double opposing_torque_Nm(const plants::VirtualCyclist& cyclist) noexcept;

struct VirtualDynamometerSettings {
  double stiffness_Nm_per_rad = 20000.0;  ///< 50 N m deflect the crank by 0.14 deg
  double damping_Nms = 300.0;             ///< about critical with the trike's inertia
  double step_s = 0.001;                  ///< clamp update period
};

class VirtualDynamometer final : public devices::IsometricDynamometer {
 public:
  explicit VirtualDynamometer(SimulatedWorld& world, VirtualDynamometerSettings settings = {});
  /// Places the crank at the angle at rest (as the operator does) and engages the clamp.
  void hold_at(double crank_angle_rad) override;
  devices::DynamometerReading measure_for(double dt_s) noexcept override;
  void release() noexcept override;

 private:
  SimulatedWorld& world_;
  VirtualDynamometerSettings settings_;
  double held_rad_ = 0.0;
  bool holding_ = false;
};

}  // namespace fesctl::simulation
