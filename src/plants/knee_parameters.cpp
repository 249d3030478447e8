#include "fesctl/plants/knee_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesctl::plants {
namespace {

void require(bool ok, const char* field, double value, const char* why) {
  if (ok) return;
  std::ostringstream os;
  os << "knee parameters: " << field << " = " << value << ": " << why;
  throw std::invalid_argument(os.str());
}

void positive(const char* field, double value) {
  require(std::isfinite(value) && value > 0.0, field, value, "must be a positive number");
}

void non_negative(const char* field, double value) {
  require(std::isfinite(value) && value >= 0.0, field, value, "must be a non-negative number");
}

}  // namespace

void KneeParameters::validate() const {
  positive("Ts_s", Ts_s);
  positive("pulse_period_s", pulse_period_s);
  positive("integration_step_s", integration_step_s);
  const double steps = Ts_s / integration_step_s;
  require(std::abs(steps - std::round(steps)) < 1e-6, "integration_step_s", integration_step_s,
          "must divide Ts_s");
  const double pulses = Ts_s / pulse_period_s;
  require(std::abs(pulses - std::round(pulses)) < 1e-6, "pulse_period_s", pulse_period_s,
          "must divide Ts_s (the pulse width is held over whole samples)");
  positive("max_pulse_width_us", max_pulse_width_us);
  positive("current_mA", current_mA);
  positive("full_extension_rad", full_extension_rad);
  positive("inertia_kgm2", inertia_kgm2);
  non_negative("gravity_moment_Nm", gravity_moment_Nm);
  non_negative("elastic_moment_Nm", elastic_moment_Nm);
  non_negative("passive_exponent_per_rad", passive_exponent_per_rad);
  non_negative("viscous_Nms", viscous_Nms);
  non_negative("extension_viscous_Nms", extension_viscous_Nms);
  non_negative("end_stop_stiffness_Nm_per_rad", end_stop_stiffness_Nm_per_rad);
  positive("max_moment_Nm", max_moment_Nm);
  non_negative("threshold_charge_nC", threshold_charge_nC);
  positive("toe_charge_nC", toe_charge_nC);
  positive("saturation_charge_nC", saturation_charge_nC);
  require(std::isfinite(optimal_angle), "optimal_angle", optimal_angle, "must be a number");
  positive("moment_angle_width", moment_angle_width);
  positive("max_shortening_velocity_rad_s", max_shortening_velocity_rad_s);
  require(std::isfinite(max_lengthening_factor) && max_lengthening_factor >= 1.0,
          "max_lengthening_factor", max_lengthening_factor, "must be >= 1");
  non_negative("contraction_delay_s", contraction_delay_s);
  require(contraction_delay_s <= Ts_s + 1e-12, "contraction_delay_s", contraction_delay_s,
          "must not exceed Ts_s");
  const double delay_steps = contraction_delay_s / integration_step_s;
  require(std::abs(delay_steps - std::round(delay_steps)) < 1e-6, "contraction_delay_s",
          contraction_delay_s, "must be a multiple of integration_step_s");
  positive("activation_time_constant_s", activation_time_constant_s);
  positive("relaxation_time_constant_s", relaxation_time_constant_s);
  non_negative("fatigue_time_constant_s", fatigue_time_constant_s);
  positive("recovery_time_constant_s", recovery_time_constant_s);
  require(std::isfinite(min_fitness) && min_fitness >= 0.0 && min_fitness <= 1.0, "min_fitness",
          min_fitness, "must lie in [0, 1]");
  non_negative("angle_noise_std", angle_noise_std);
}

KneeParameters knee_preset(const std::string& name) {
  if (name == "IFAC2000") {
    KneeParameters p;  // the defaults are this subject (docs/knee.md)
    p.name = name;
    return p;
  }
  if (name == "IFAC2000-steady") {
    // The same linearisation at Theta = 0.7 (model (14)); towards Theta = 0.3 the gain rises
    // 5 times with nearly steady time constants (docs/knee.md, "Two calibrations").
    KneeParameters p;
    p.name = name;
    p.inertia_kgm2 = 0.34623;
    p.gravity_moment_Nm = 5.281;
    p.elastic_moment_Nm = 0.31062;
    p.passive_exponent_per_rad = 10.675;
    p.viscous_Nms = 1.8444;
    p.extension_viscous_Nms = 19.413;
    p.max_moment_Nm = 56.315;
    p.threshold_charge_nC = 4208.6;
    p.saturation_charge_nC = 13585.0;
    p.optimal_angle = -0.07547;
    p.moment_angle_width = 0.70337;
    p.max_shortening_velocity_rad_s = 4.2374;
    return p;
  }
  throw std::invalid_argument("knee preset '" + name + "': unknown (known: IFAC2000, IFAC2000-steady)");
}

}  // namespace fesctl::plants
