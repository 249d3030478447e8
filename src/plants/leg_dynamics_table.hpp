#pragma once
// Crank-angle look-up table of the legs' kinematics and mass properties, precomputed from
// the five-bar linkage (stim/rider_geometry.hpp, thesis (4.1)-(4.3)) so that the dynamics
// step costs a table interpolation instead of the linkage trigonometry.
//
// For the right leg at crank angle phi (left leg: phi + pi) the table holds
//   dk(phi)  = d phi_k / d phi        knee moment arm: crank torque per knee torque
//   dh(phi)  = d phi_h / d phi        hip moment arm
//   V(phi)   = g (m_t y_t + m_s y_s)  potential energy of the leg (CoM heights y)
//   M(phi)   = m_t |d p_t/d phi|^2 + I_t dh^2 + m_s |d p_s/d phi|^2 + I_s (d phi_s/d phi)^2
//              the leg's inertia referred to the crank (p = CoM positions, phi_s the shank
//              angle, I about the CoM),
// and dV/dphi, dM/dphi. Derivatives are central differences of the exact linkage
// solution (step 1e-5 rad).
#include <array>
#include <vector>

#include "fesctl/plants/cyclist_parameters.hpp"

namespace fesctl::plants {

struct LegSample {
  double knee_arm = 0.0;   ///< dk
  double hip_arm = 0.0;    ///< dh
  double potential_J = 0.0;
  double dpotential_Nm = 0.0;  ///< dV/dphi
  double inertia_kgm2 = 0.0;
  double dinertia_kgm2 = 0.0;  ///< dM/dphi
};

/// Both legs at one crank angle: moment arms per side (index 0 = right, 1 = left) and the
/// sums of potential, inertia and their derivatives over both legs.
struct LinkageSample {
  std::array<double, 2> knee_arm{};
  std::array<double, 2> hip_arm{};
  double potential_J = 0.0;
  double dpotential_Nm = 0.0;
  double inertia_kgm2 = 0.0;   ///< legs only (without the crank/trainer inertia)
  double dinertia_kgm2 = 0.0;
};

class LegDynamicsTable {
 public:
  static constexpr int kSamples = 1024;  ///< per turn (0.35 degrees), a power of two
  explicit LegDynamicsTable(const CyclistParameters& p);
  /// Linear interpolation at crank angle phi (any real value).
  LinkageSample at(double crank_angle_rad) const noexcept;
  /// The exact (not tabulated) right-leg sample at phi, for tests and table building.
  static LegSample exact(const CyclistParameters& p, double crank_angle_rad);

 private:
  std::vector<LinkageSample> samples_;
};

}  // namespace fesctl::plants
