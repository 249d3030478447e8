#pragma once
// The session file of `fesctl session pattern-finding` (thesis §4.4.3, seed 000 §2.2):
// which muscles are measured at which test current and pulse width, the crank-angle grid,
// the timing of one isometric measurement and the rules that turn the forces into a
// static pattern. Keys are declared once (config/option.hpp); unknown keys and values out
// of bounds are rejected by name before anything is stimulated.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "fesctl/stim/rider_geometry.hpp"

namespace fesctl::sessions {

/// One muscle group to measure.
struct PatternFindingChannel {
  std::string muscle;       ///< e.g. "right_quadriceps" (names the group and side)
  int channel = 0;          ///< stimulator channel
  double current_mA = 0.0;  ///< test current of the force measurements
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(muscle).required().doc("muscle group and side, e.g. \"right_quadriceps\""));
    a->Visit(FESCTL_NVP(channel)
                 .at_least(0)
                 .at_most(7)
                 .default_from([a] { return static_cast<int>(a->array_index()); }, "position in the list")
                 .doc("stimulator channel"));
    a->Visit(FESCTL_NVP(current_mA)
                 .required()
                 .above(0)
                 .at_most(150)
                 .in_unit("mA")
                 .doc("test current, at most max_current_mA"));
  }
};

struct PatternFindingConfig {
  std::string subject;  ///< virtual subject preset (S1, S2) with --devices sim, else the person
  std::uint64_t seed = 1;
  double frequency_Hz = 20.0;     ///< stimulation frequency of the measurements (seed 000 §2.3)
  double pulse_width_us = 300.0;  ///< constant pulse width of the measurements
  double max_current_mA = 120.0;  ///< safety limit of every channel (seed 000 §2.1)
  double max_pulse_width_us = 500.0;
  double angle_step_deg = 10.0;  ///< crank-angle grid inside each geometric interval
  double rest_s = 0.5;           ///< reading at rest before each stimulation (the baseline)
  double stimulation_s = 1.0;    ///< stimulation at one angle
  double average_s = 0.5;        ///< the end of the stimulation that is averaged
  double relax_s = 1.0;          ///< no stimulation after it (the muscle relaxes)
  /// Keep an angle when its force is at least this fraction of the muscle's largest force
  /// ("worthwhile positive drive torque", thesis §4.4.3).
  double min_force_fraction = 0.4;
  /// ... and when the opposing share (co-activation) is at most this fraction of the
  /// muscle's positive share (when the dynamometer reports it).
  double max_coactivation = 0.35;
  /// The second current at each muscle's best angle, as a fraction of its test current:
  /// the two forces give the force-current line used to even out the currents.
  double check_current_fraction = 0.75;
  double latency_ms = 130.0;  ///< T_L written into the pattern file (thesis §4.4.3)
  /// Geometry of the rider (hardware); with --devices sim the virtual subject's own.
  stim::RiderGeometry geometry;
  /// Empty: the virtual subject's channels and currents; required with hardware.
  std::vector<PatternFindingChannel> channels;

  double Ts_s() const { return 1.0 / frequency_Hz; }
  /// Declared bounds, then the relations: average_s <= stimulation_s, test currents and
  /// pulse width within the safety limits, no channel or muscle used twice. Throws
  /// std::invalid_argument naming the key and value.
  void validate() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(subject).doc("required: virtual subject (S1, S2) with --devices sim, else the person"));
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the simulated noise"));
    a->Visit(FESCTL_NVP(frequency_Hz).at_least(10).at_most(50).in_unit("Hz").doc("stimulation frequency"));
    a->Visit(FESCTL_NVP(pulse_width_us)
                 .above(0)
                 .at_most(1000)
                 .in_unit("us")
                 .doc("constant pulse width of the measurements"));
    a->Visit(
        FESCTL_NVP(max_current_mA).above(0).at_most(150).in_unit("mA").doc("safety limit of every channel"));
    a->Visit(FESCTL_NVP(max_pulse_width_us)
                 .above(0)
                 .at_most(1000)
                 .in_unit("us")
                 .doc("safety limit of the pulse width"));
    a->Visit(FESCTL_NVP(angle_step_deg).at_least(1).at_most(45).in_unit("deg").doc("crank-angle grid"));
    a->Visit(FESCTL_NVP(rest_s).above(0).at_most(10).in_unit("s").doc("baseline reading at rest"));
    a->Visit(FESCTL_NVP(stimulation_s).above(0).at_most(10).in_unit("s").doc("stimulation at one angle"));
    a->Visit(FESCTL_NVP(average_s).above(0).at_most(10).in_unit("s").doc("end of the stimulation averaged"));
    a->Visit(FESCTL_NVP(relax_s).at_least(0).at_most(30).in_unit("s").doc("rest after each stimulation"));
    a->Visit(FESCTL_NVP(min_force_fraction).above(0).below(1).doc("kept: force >= this x the muscle's peak"));
    a->Visit(
        FESCTL_NVP(max_coactivation).at_least(0).at_most(1).doc("kept: opposing / positive share <= this"));
    a->Visit(FESCTL_NVP(check_current_fraction).above(0).below(1).doc("second current / test current"));
    a->Visit(FESCTL_NVP(latency_ms)
                 .at_least(0)
                 .at_most(500)
                 .in_unit("ms")
                 .doc("T_L of (4.4) in the pattern file"));
    a->Visit(FESCTL_NVP(geometry).doc("rider geometry (4.1)-(4.3); sim: the subject's own"));
    a->Visit(config::option("channel", &channels).doc("muscles to measure; none: the virtual subject's"));
  }
};

PatternFindingConfig parse_pattern_finding_config(const std::string& toml_text,
                                                  const std::string& source_name);
PatternFindingConfig load_pattern_finding_config(const std::string& path);
nlohmann::json pattern_finding_config_to_json(const PatternFindingConfig& config);
std::string pattern_finding_config_keys_markdown();
/// Every limit a stimulator must deliver, by key (checked before a port opens).
std::vector<devices::StimulationLimit> pattern_finding_limits(const PatternFindingConfig& config);

}  // namespace fesctl::sessions
