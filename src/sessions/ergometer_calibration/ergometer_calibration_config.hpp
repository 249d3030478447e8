#pragma once
// The session file of `fesctl session ergometer-calibration` (thesis §5.4.1 on the virtual
// motorised ergometer): the procedure's options and the virtual device's true constants.
// Keys are declared once (config/option.hpp): the reader rejects unknown keys and values
// out of bounds by name, docs/sessions.md's key table is generated from the declaration.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/simulation/ergometer_calibration_trial.hpp"

namespace fesctl::sessions {

struct ErgometerCalibrationConfig {
  double weight_kg = 4.0;
  std::vector<double> cadences_rpm{-50.0, -30.0, 30.0, 50.0};
  double settle_s = 5.0;
  double record_s = 20.0;
  std::vector<double> lower_steps{0, 25, 50, 75, 100};
  std::vector<double> upper_steps{0, 20, 40, 60, 80};
  double step_hold_s = 4.0;
  double step_average_s = 2.0;
  double pedalling_rpm = 30.0;
  plants::ErgometerTruth truth;

  /// The declared bounds, then the procedure's own checks; throws std::invalid_argument
  /// naming the key and value.
  void validate() const;
  simulation::ErgometerCalibrationOptions options() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(weight_kg).above(0).at_most(20).in_unit("kg").doc("weight on one crank arm (5.9)"));
    a->Visit(FESCTL_NVP(cadences_rpm)
                 .at_least(-60)
                 .at_most(60)
                 .in_unit("rpm")
                 .doc("speeds of the moment runs, both signs, |c| in 5..60"));
    a->Visit(FESCTL_NVP(settle_s).at_most(3600).at_least(0).in_unit("s").doc(
        "settling before each record / staircase"));
    a->Visit(FESCTL_NVP(record_s).at_most(3600).above(0).in_unit("s").doc("recorded per speed"));
    a->Visit(FESCTL_NVP(lower_steps).at_least(0).at_most(150).doc("lb_m staircase levels (integers, >= 3)"));
    a->Visit(FESCTL_NVP(upper_steps).at_least(0).at_most(150).doc("ub_m staircase levels (integers, >= 2)"));
    a->Visit(FESCTL_NVP(step_hold_s).at_most(3600).above(0).in_unit("s").doc("hold of each staircase level"));
    a->Visit(FESCTL_NVP(step_average_s)
                 .at_most(3600)
                 .above(0)
                 .in_unit("s")
                 .doc("averaged at the end of each level, < step_hold_s"));
    a->Visit(FESCTL_NVP(pedalling_rpm)
                 .at_least(10)
                 .at_most(60)
                 .in_unit("rpm")
                 .doc("the investigator's cadence during the staircases"));
    a->Table(
        "truth", "the virtual device's true constants (default: thesis Table 5.4, customised controller)",
        [&](auto& t) {
          using config::option;
          t.Visit(option("k_ma", &truth.k_ma_Nm)
                      .at_most(100)
                      .above(0)
                      .in_unit("N m")
                      .doc("(5.6) per moment count"));
          t.Visit(
              option("k_mb", &truth.k_mb_Nm).at_least(-100).at_most(100).in_unit("N m").doc("(5.6) offset"));
          t.Visit(option("M_s", &truth.static_friction_Nm)
                      .at_least(-100)
                      .at_most(0)
                      .in_unit("N m")
                      .doc("(5.7) static friction"));
          t.Visit(option("k_f", &truth.damping_Nms)
                      .at_least(-10)
                      .at_most(0)
                      .in_unit("N m s")
                      .doc("(5.7) viscous friction"));
          t.Visit(option("k_lower_a", &truth.k_lower_a_Nm)
                      .at_least(-100)
                      .at_most(100)
                      .in_unit("N m")
                      .doc("(5.13)"));
          t.Visit(option("k_lower_b", &truth.k_lower_b_Nm)
                      .at_least(-100)
                      .at_most(100)
                      .in_unit("N m")
                      .doc("(5.13)"));
          t.Visit(
              option("k_upper_a", &truth.k_upper_a_Nm).at_most(100).above(0).in_unit("N m").doc("(5.12)"));
        });
  }
};

ErgometerCalibrationConfig parse_ergometer_calibration_config(const std::string& toml_text,
                                                              const std::string& source_name);
ErgometerCalibrationConfig load_ergometer_calibration_config(const std::string& path);
nlohmann::json ergometer_calibration_config_to_json(const ErgometerCalibrationConfig& config);
/// Markdown table of every key (docs/sessions.md).
std::string ergometer_calibration_config_keys_markdown();

}  // namespace fesctl::sessions
