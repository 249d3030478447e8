// Virtual knee (seed 003): linearisation at the design point against model (14), the change
// of gain and damping towards low extension (§3), the static curve, and the run-time step.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "fesctl/plants/knee_experiments.hpp"
#include "fesctl/plants/knee_model.hpp"
#include "allocation_counter.hpp"

namespace fesctl::plants {
namespace {

// Model (14): 0.0005534 q^-2 / (1 - 1.21 q^-1 + 0.41 q^-2). Its poles solve z^2 - 1.21 z + 0.41
// = 0: z = 0.605 +- j sqrt(0.41 - 0.605^2) = 0.605 +- 0.20970j (by hand), DC gain
// 0.0005534 / (1 - 1.21 + 0.41) = 0.002767 per us.
const std::complex<double> kPole14{0.605, std::sqrt(0.41 - 0.605 * 0.605)};
constexpr double kGain14 = 0.0005534 / 0.2;

KneeParameters noiseless(const char* preset = "IFAC2000") {
  KneeParameters p = knee_preset(preset);
  p.angle_noise_std = 0.0;
  p.fatigue_time_constant_s = 0.0;
  return p;
}

TEST(KneeModel, LinearisesToModel14AtTheDesignPoint) {
  const KneeLinearisation lin = linearise_knee(noiseless(), 0.7);
  std::cout << "Theta 0.7: pw " << lin.pulse_width_us << " us, poles " << lin.dominant_poles[0]
            << ", gain " << lin.plant.dc_gain() << ", zeta " << lin.damping_ratio << ", nk "
            << lin.plant.nk() << ", B " << lin.plant.B().size() << " coefficients\n";
  EXPECT_NEAR(lin.pulse_width_us, 150.0, 3.0);
  EXPECT_LT(std::abs(lin.dominant_poles[0] - kPole14), 0.02);
  EXPECT_LT(std::abs(lin.dominant_poles[1] - std::conj(kPole14)), 0.02);
  EXPECT_NEAR(lin.plant.dc_gain() / kGain14, 1.0, 0.10);
  EXPECT_TRUE(lin.plant.is_stable());
}

TEST(KneeModel, GainRisesAndDampingFallsTowardsLowExtension) {
  const KneeLinearisation high = linearise_knee(noiseless(), 0.7);
  const KneeLinearisation low = linearise_knee(noiseless(), 0.3);
  const double ratio = low.plant.dc_gain() / high.plant.dc_gain();
  std::cout << "Theta 0.3: pw " << low.pulse_width_us << " us, poles " << low.dominant_poles[0]
            << ", gain ratio " << ratio << ", zeta " << low.damping_ratio << " (0.7: "
            << high.damping_ratio << ")\n";
  EXPECT_GE(ratio, 5.0);
  EXPECT_LE(ratio, 15.0);
  EXPECT_LT(low.damping_ratio, high.damping_ratio);
  EXPECT_GT(std::abs(low.dominant_poles[0].imag()), 0.0);  // complex: underdamped
  // Near full extension the poles become real (overdamped), §3.
  const KneeLinearisation extended = linearise_knee(noiseless(), 0.85);
  EXPECT_NEAR(extended.dominant_poles[0].imag(), 0.0, 1e-9);
}

// The second calibration (docs/knee.md, "Two calibrations"): the same linearisation at 0.7, the
// gain rise towards 0.3 with nearly steady time constants (the fit targeted a ratio of 5.0,
// omega_n -20 %, zeta 0.80 in continuous time; the sampled plant's numbers are printed).
TEST(KneeModel, SteadyCalibrationKeepsModel14AndTheTimeConstants) {
  const KneeLinearisation high = linearise_knee(noiseless("IFAC2000-steady"), 0.7);
  const KneeLinearisation low = linearise_knee(noiseless("IFAC2000-steady"), 0.3);
  const KneeLinearisation extended = linearise_knee(noiseless("IFAC2000-steady"), 0.85);
  const double ratio = low.plant.dc_gain() / high.plant.dc_gain();
  std::cout << "IFAC2000-steady: Theta 0.7 pw " << high.pulse_width_us << " us, poles "
            << high.dominant_poles[0] << ", gain " << high.plant.dc_gain() << ", zeta " << high.damping_ratio
            << ", w_n " << high.natural_frequency_rad_s << "; Theta 0.3 pw " << low.pulse_width_us
            << " us, poles " << low.dominant_poles[0] << ", gain ratio " << ratio << ", zeta "
            << low.damping_ratio << ", w_n " << low.natural_frequency_rad_s << "; Theta 0.85 poles "
            << extended.dominant_poles[0] << ", " << extended.dominant_poles[1] << "; static angle at 500 us "
            << knee_static_angle(noiseless("IFAC2000-steady"), 500.0) << "\n";
  EXPECT_NEAR(high.pulse_width_us, 150.0, 1.0);
  EXPECT_LT(std::abs(high.dominant_poles[0] - kPole14), 0.002);
  EXPECT_NEAR(high.plant.dc_gain() / kGain14, 1.0, 0.005);
  EXPECT_GE(ratio, 4.9);
  EXPECT_LE(ratio, 15.0);
  EXPECT_GT(low.natural_frequency_rad_s, 0.75 * high.natural_frequency_rad_s);
  EXPECT_GT(std::abs(low.dominant_poles[0].imag()), 0.0);     // complex: underdamped
  EXPECT_NEAR(extended.dominant_poles[0].imag(), 0.0, 1e-9);  // real near full extension
}

// Second method for the poles: the activation is a cascade into the pendulum, so the dominant
// discrete poles are exp(s Ts) of J s^2 + c s + k with k and c from the model's equations by
// hand: k = mgl cos(phi) + k_e lambda E - M_max r G'(Theta) / phi_full, c = d_0 + d_e E + M_q / v_max.
TEST(KneeModel, DominantPolesAreThePendulumsLinearisedByHand) {
  const KneeParameters p = noiseless();
  for (double angle : {0.3, 0.5, 0.7}) {
    const KneeLinearisation lin = linearise_knee(p, angle);
    const double phi = angle * p.full_extension_rad;
    const double r = knee_recruitment(p, lin.pulse_width_us);
    const double x = (angle - p.optimal_angle) / p.moment_angle_width;
    const double G = std::exp(-x * x);
    const double dG = -2.0 * x / p.moment_angle_width * G;
    const double E = std::exp(p.passive_exponent_per_rad * (phi - p.full_extension_rad));
    const double k = p.gravity_moment_Nm * std::cos(phi) + p.elastic_moment_Nm * p.passive_exponent_per_rad * E -
                     p.max_moment_Nm * r * dG / p.full_extension_rad;
    const double c = p.viscous_Nms + p.extension_viscous_Nms * E +
                     p.max_moment_Nm * r * G / p.max_shortening_velocity_rad_s;
    const double J = p.inertia_kgm2;
    const std::complex<double> s = (-c + std::sqrt(std::complex<double>(c * c - 4.0 * J * k))) / (2.0 * J);
    const std::complex<double> z = std::exp(s * p.Ts_s);
    EXPECT_LT(std::abs(lin.dominant_poles[0] - z), 1e-5) << "Theta " << angle;
  }
}

// Second method for the gain: the DC gain of the Jacobian model equals the slope of the
// static curve (a central difference of two equilibria), and the static curve solves the
// moment balance.
TEST(KneeModel, DcGainIsTheSlopeOfTheStaticCurve) {
  const KneeParameters p = noiseless();
  for (double angle : {0.3, 0.5, 0.7}) {
    const KneeLinearisation lin = linearise_knee(p, angle);
    const double slope = (knee_static_angle(p, lin.pulse_width_us + 0.05) -
                          knee_static_angle(p, lin.pulse_width_us - 0.05)) / 0.1;
    EXPECT_NEAR(lin.plant.dc_gain() / slope, 1.0, 1e-3) << "Theta " << angle;
    EXPECT_NEAR(knee_static_angle(p, lin.pulse_width_us), angle, 1e-9);
  }
}

TEST(KneeModel, StaticCurveRisesFromRestToFullExtension) {
  const KneeParameters p = noiseless();
  std::vector<double> pw;
  for (int u = 0; u <= 500; u += 25) pw.push_back(u);
  const std::vector<double> theta = knee_static_curve(p, pw);
  for (std::size_t i = 0; i < pw.size(); ++i) std::cout << pw[i] << ":" << theta[i] << " ";
  std::cout << "\n";
  EXPECT_LT(theta.front(), 0.01);
  EXPECT_GE(theta.back(), 0.95);  // "fully extended at the maximum of the control range"
  EXPECT_LE(theta.back(), 1.0);
  for (std::size_t i = 1; i < theta.size(); ++i) EXPECT_GE(theta[i], theta[i - 1]);
  // A slow ramp (60 s) follows the static curve: the dynamic lag is small.
  VirtualKnee knee(p);
  const KneeRecord ramp = run_knee_ramp(knee, 60.0);
  for (std::size_t k = 50; k + 1 < ramp.angle.size(); k += 50) {
    EXPECT_NEAR(ramp.angle[k + 1], knee_static_angle(p, ramp.pulse_width_us[k]), 0.03) << k;
  }
  const KneeOperatingPoint op = knee_operating_point_from_ramp(ramp, 0.7);
  EXPECT_NEAR(op.pulse_width_us, 150.0, 5.0);
}

TEST(KneeModel, SettlesAtTheEquilibriumAndHoldsIt) {
  VirtualKnee knee(noiseless());
  const double pw = knee_equilibrium_pulse_width_us(knee.parameters(), 0.5);
  knee.settle_at(pw);
  for (int k = 0; k < 50; ++k) knee.step(pw);
  EXPECT_NEAR(knee.angle(), 0.5, 1e-6);
}

TEST(KneeModel, PushesAndLiftsMoveTheShankAgainstTheMuscle) {
  VirtualKnee push(noiseless()), lift(noiseless());
  push.settle_at(150.0);
  lift.settle_at(150.0);
  for (int k = 0; k < 30; ++k) {
    push.step(150.0, -2.0);
    lift.step(150.0, 2.0);
  }
  EXPECT_LT(push.angle(), 0.65);
  EXPECT_GT(lift.angle(), 0.72);
}

TEST(KneeModel, PulseWidthSaturatesAndStepAllocatesNothing) {
  VirtualKnee knee(knee_preset("IFAC2000"));
  {
    fesctl::testing::AllocationCounter count;
    knee.step(900.0);
    knee.step(-5.0);
    knee.step(std::nan(""));
    knee.step(200.0, 1.0);
    EXPECT_EQ(count.count(), 0u);
  }
  EXPECT_EQ(knee.saturated_samples(), 2);
  EXPECT_EQ(knee.applied_pulse_width_us(), 200.0);
}

TEST(KneeModel, RejectsBadParametersAndUnreachableAngles) {
  KneeParameters p = knee_preset("IFAC2000");
  p.contraction_delay_s = 0.15;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(knee_preset("nobody"), std::invalid_argument);
  EXPECT_THROW(knee_equilibrium_pulse_width_us(noiseless(), 0.999), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants
