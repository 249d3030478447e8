#pragma once
// The session file of `fesctl session latency-sweep` (thesis §4.4.3): constant pulse
// width, currents and frequency; the latency T_L of (4.4) stepped over a range, one trial
// of cycling per value. Keys are declared once (config/option.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"

namespace fesctl::sessions {

struct LatencySweepConfig {
  std::string subject;  ///< virtual subject (S1, S2) with --devices sim, else the person
  std::uint64_t seed = 1;
  double frequency_Hz = 20.0;     ///< stimulation frequency = decision rate (seed 000 §2.3)
  double pulse_width_us = 300.0;  ///< constant pulse width of every trial
  double resistance = 1.0;        ///< trainer resistance, factor of the nominal
  double initial_cadence_rpm = 50.0;
  double latency_start_ms = 50.0, latency_stop_ms = 300.0, latency_step_ms = 10.0;
  double settle_s = 20.0;   ///< start-up transient of each trial, not evaluated
  double measure_s = 20.0;  ///< the steady part: mean cadence and ripple
  /// The chosen T_L has the smallest ripple among the values whose mean cadence is within
  /// this fraction of the highest ("high, smooth cadence", thesis §4.4.3).
  double cadence_tolerance = 0.05;
  /// Hardware: rest between trials (the simulated subject is a fresh, rested rider per trial).
  double rest_s = 60.0;
  double max_current_mA = 120.0, max_pulse_width_us = 500.0;
  /// Empty: the virtual subject's channels (their T_L is replaced by the swept value).
  std::vector<ChannelSetting> channels;

  double Ts_s() const { return 1.0 / frequency_Hz; }
  /// The sweep's values, start..stop in steps (stop included when on the grid).
  std::vector<double> latencies_ms() const;
  /// Declared bounds, then start <= stop, the pulse width and currents within the limits.
  void validate() const;
  /// The isotonic-session configuration of the same devices and pattern (open_isotonic_devices).
  IsotonicConfig isotonic() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(subject).doc("required: virtual subject (S1, S2) with --devices sim, else the person"));
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc(
        "seeds the simulated noise (the same for every trial)"));
    a->Visit(FESCTL_NVP(frequency_Hz).at_least(10).at_most(50).in_unit("Hz").doc("stimulation frequency"));
    a->Visit(FESCTL_NVP(pulse_width_us).above(0).at_most(1000).in_unit("us").doc("constant pulse width"));
    a->Visit(
        FESCTL_NVP(resistance).at_least(0).at_most(100).doc("trainer resistance, factor of the nominal"));
    a->Visit(FESCTL_NVP(initial_cadence_rpm)
                 .at_least(10)
                 .at_most(80)
                 .in_unit("rpm")
                 .doc("crank speed at the start"));
    a->Visit(FESCTL_NVP(latency_start_ms).at_least(0).at_most(500).in_unit("ms").doc("first T_L"));
    a->Visit(FESCTL_NVP(latency_stop_ms).at_least(0).at_most(500).in_unit("ms").doc("last T_L"));
    a->Visit(FESCTL_NVP(latency_step_ms).at_least(1).at_most(500).in_unit("ms").doc("T_L step"));
    a->Visit(FESCTL_NVP(settle_s).at_least(0).at_most(600).in_unit("s").doc("transient, not evaluated"));
    a->Visit(FESCTL_NVP(measure_s).at_least(2).at_most(3600).in_unit("s").doc("steady part evaluated"));
    a->Visit(FESCTL_NVP(cadence_tolerance)
                 .at_least(0)
                 .below(1)
                 .doc("chosen: least ripple within this of the top cadence"));
    a->Visit(FESCTL_NVP(rest_s).at_least(0).at_most(3600).in_unit("s").doc("hardware: rest between trials"));
    a->Visit(
        FESCTL_NVP(max_current_mA).above(0).at_most(150).in_unit("mA").doc("safety limit of every channel"));
    a->Visit(FESCTL_NVP(max_pulse_width_us)
                 .above(0)
                 .at_most(1000)
                 .in_unit("us")
                 .doc("safety limit of the pulse width"));
    a->Visit(config::option("channel", &channels).doc("your own channels (required with hardware)"));
  }
};

LatencySweepConfig parse_latency_sweep_config(const std::string& toml_text, const std::string& source_name);
LatencySweepConfig load_latency_sweep_config(const std::string& path);
nlohmann::json latency_sweep_config_to_json(const LatencySweepConfig& config);
std::string latency_sweep_config_keys_markdown();

}  // namespace fesctl::sessions
