#pragma once
// The session file of `fesctl session strength-training` (thesis §4.5, Table 4.4): the week
// of the programme (which gives the bout length), the phase timing, the pulse width of
// the hold and the channels with their currents. Keys are declared once (config/option.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "fesctl/sessions/strength_training/strength_programme.hpp"

namespace fesctl::sessions {

struct StrengthTrainingChannel {
  std::string muscle;
  int channel = 0;
  double current_mA = 0.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(muscle).required().doc("a quadriceps or hamstrings group, e.g. \"left_quadriceps\""));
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
                 .doc("constant current, at most max_current_mA"));
  }
};

struct StrengthTrainingConfig {
  std::string subject;
  std::uint64_t seed = 1;
  int week = 1;                   ///< week of the programme, 1..52 (Table 4.4)
  double bout_min = 0.0;          ///< 0: the week's prescribed bout
  double frequency_Hz = 20.0;     ///< §4.5
  double pulse_width_us = 250.0;  ///< during the hold
  StrengthPhaseTiming timing;
  double max_current_mA = 120.0, max_pulse_width_us = 500.0;
  /// Empty: the virtual subject's quadriceps and hamstrings channels at their currents.
  std::vector<StrengthTrainingChannel> channels;

  double Ts_s() const { return 1.0 / frequency_Hz; }
  /// The bout in seconds: bout_min, or Table 4.4's for the week.
  double bout_s() const;
  /// Declared bounds, the week within 1..52, pulse width and currents within the limits, the
  /// channels a programme accepts (StrengthProgramme). Throws naming the key and value.
  void validate() const;
  std::vector<StrengthChannel> programme_channels() const;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        FESCTL_NVP(subject).doc("required: virtual subject (S1, S2) with --devices sim, else the person"));
    a->Visit(FESCTL_NVP(seed).at_least(0).at_most(1.8e19).doc("seeds the simulated noise"));
    a->Visit(FESCTL_NVP(week).at_least(1).at_most(52).doc("week of the programme (Table 4.4)"));
    a->Visit(
        FESCTL_NVP(bout_min).at_least(0).at_most(60).in_unit("min").doc("0: the week's prescribed bout"));
    a->Visit(FESCTL_NVP(frequency_Hz)
                 .at_least(10)
                 .at_most(50)
                 .in_unit("Hz")
                 .doc("stimulation frequency (§4.5: 20 Hz)"));
    a->Visit(FESCTL_NVP(pulse_width_us).above(0).at_most(1000).in_unit("us").doc("pulse width of the hold"));
    a->Table("phase", "one phase of one muscle group (§4.5)", [&](auto& t) {
      t.Visit(config::option("ramp_up_s", &timing.ramp_up_s).at_least(0).at_most(60).in_unit("s"));
      t.Visit(config::option("hold_s", &timing.hold_s).at_least(0).at_most(60).in_unit("s"));
      t.Visit(config::option("ramp_down_s", &timing.ramp_down_s).at_least(0).at_most(60).in_unit("s"));
      t.Visit(config::option("pause_s", &timing.pause_s)
                  .at_least(0)
                  .at_most(60)
                  .in_unit("s")
                  .doc("before the other group"));
    });
    a->Visit(
        FESCTL_NVP(max_current_mA).above(0).at_most(150).in_unit("mA").doc("safety limit of every channel"));
    a->Visit(FESCTL_NVP(max_pulse_width_us)
                 .above(0)
                 .at_most(1000)
                 .in_unit("us")
                 .doc("safety limit of the pulse width"));
    a->Visit(config::option("channel", &channels)
                 .doc("quadriceps and hamstrings channels; none: the virtual subject's"));
  }
};

StrengthTrainingConfig parse_strength_training_config(const std::string& toml_text,
                                                      const std::string& source_name);
StrengthTrainingConfig load_strength_training_config(const std::string& path);
nlohmann::json strength_training_config_to_json(const StrengthTrainingConfig& config);
std::string strength_training_config_keys_markdown();
std::vector<devices::StimulationLimit> strength_training_limits(const StrengthTrainingConfig& config);

}  // namespace fesctl::sessions
