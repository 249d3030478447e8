#include "fesctl/plants/cyclist_parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fesctl/base/checks.hpp"
#include "fesctl/config/check_options.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/pulse.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::plants {
namespace {

[[noreturn]] void fail(const std::string& where, const char* field, double value, const char* rule) {
  input_error(where + "." + field, value, std::string("must be ") + rule);
}

}  // namespace

void MuscleParameters::validate() const {
  const std::string where = "muscle '" + name + "'";
  config::check_options(*this, where + ".");
  if (saturation_charge_nC <= threshold_charge_nC) {
    fail(where, "saturation_charge_nC", saturation_charge_nC, "above threshold_charge_nC");
  }
}

void CyclistParameters::validate() const {
  const std::string where = "cyclist '" + name + "'";
  try {
    geometry.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  // The declared bounds; the muscles are checked one by one below, with their names.
  CyclistParameters without_muscles = *this;
  without_muscles.muscles.clear();
  config::check_options(without_muscles, where + ": ");
  if (cadence_window_s / sensor_period_s > 64.5) {
    fail(where, "cadence_window_s", cadence_window_s, "at most 64 sensor periods");
  }
  if (integration_step_s < 1e-5) {  // finer steps only make every run take minutes
    fail(where, "integration_step_s", integration_step_s, "at least 1e-5 s");
  }
  if (sensor_period_s < integration_step_s) {
    fail(where, "sensor_period_s", sensor_period_s, ">= integration_step_s");
  }
  if (muscles.size() > static_cast<std::size_t>(stim::kMaxStimChannels)) {
    fail(where, "muscles (count)", static_cast<double>(muscles.size()), "at most 8");
  }
  for (const MuscleParameters& m : muscles) m.validate();
  // One muscle modelled twice (a name or a side and group repeated) would receive the pulses
  // of two channels as one leg's two muscles; a subject file lists each muscle once.
  for (std::size_t j = 0; j < muscles.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const MuscleParameters& a = muscles[i];
      const MuscleParameters& b = muscles[j];
      if (b.name == a.name) {
        throw std::invalid_argument(where + ": muscle[" + std::to_string(j) + "].name = \"" + b.name +
                                    "\": muscle[" + std::to_string(i) + "] has that name already");
      }
      if (b.group != MuscleGroup::other && b.group == a.group && b.side == a.side) {
        throw std::invalid_argument(where + ": muscle[" + std::to_string(j) + "] '" + b.name + "' is the " +
                                    stim::to_string(b.side) + " " + stim::to_string(b.group) + " of muscle[" +
                                    std::to_string(i) + "] '" + a.name + "' again");
      }
    }
  }
}

namespace {

MuscleParameters muscle(const char* name, MuscleGroup group, Side side, int channel, double torque_Nm) {
  MuscleParameters m;
  m.name = name;
  m.group = group;
  m.side = side;
  m.channel = channel;
  m.max_torque_Nm = torque_Nm;
  if (group == MuscleGroup::gluteus) m.coactivation_ratio = 0.0;
  return m;
}

// Subject S1 (thesis Table 4.1: T8/9, 28 years): model M1 of seed 000 Table 2 / thesis
// Table 6.2, pattern of thesis Table 6.1. The numbers below were tuned as described in
// docs/cycling-model.md.
VirtualSubject make_s1() {
  VirtualSubject s;
  CyclistParameters& p = s.cyclist;
  p.name = "S1";
  p.description =
      "Paraplegic subject S1 on trike I and cycle trainer (Schauer thesis Table 4.1, pattern Table 6.1); "
      "tuned so that a PRBS test around 50 rpm identifies model M1 (seed 000 Tabelle 2).";
  p.geometry = stim::RiderGeometry{0.45, 0.50, 0.10, 0.82, stim::deg_to_rad(2.0)};
  p.thigh_mass_kg = 7.0;
  p.shank_mass_kg = 4.5;
  p.crank_inertia_kgm2 = 2.1;
  p.static_friction_Nm = 0.4;
  p.viscous_friction_Nms = 0.05;
  p.nominal_resistance_Nms = 0.4;
  p.muscles = {muscle("right_quadriceps", MuscleGroup::quadriceps, Side::right, 0, 24.0),
               muscle("left_quadriceps", MuscleGroup::quadriceps, Side::left, 1, 21.6),
               muscle("right_hamstrings", MuscleGroup::hamstrings, Side::right, 2, 12.0),
               muscle("left_hamstrings", MuscleGroup::hamstrings, Side::left, 3, 10.8),
               muscle("right_gluteus", MuscleGroup::gluteus, Side::right, 4, 15.0),
               muscle("left_gluteus", MuscleGroup::gluteus, Side::left, 5, 13.2)};
  for (MuscleParameters& m : p.muscles) {
    m.threshold_charge_nC = 11000.0;
    m.fatigue_time_constant_s = 250.0;
    m.saturation_charge_nC = 40000.0;
    m.max_shortening_velocity_rad_s = 12.0;
  }
  s.pattern.channels.clear();
  struct Row {
    const char* name;
    MuscleGroup group;
    Side side;
    double start_deg, stop_deg, current_mA;
  };
  const Row table_6_1[] = {{"right_quadriceps", MuscleGroup::quadriceps, Side::right, 55, 155, 90},
                           {"left_quadriceps", MuscleGroup::quadriceps, Side::left, 235, 335, 80},
                           {"right_hamstrings", MuscleGroup::hamstrings, Side::right, 190, 265, 80},
                           {"left_hamstrings", MuscleGroup::hamstrings, Side::left, 10, 85, 90},
                           {"right_gluteus", MuscleGroup::gluteus, Side::right, 90, 180, 70},
                           {"left_gluteus", MuscleGroup::gluteus, Side::left, 270, 0, 80}};
  int channel = 0;
  for (const Row& r : table_6_1) {
    stim::ChannelSettings c;
    c.name = r.name;
    c.muscle = r.group;
    c.side = r.side;
    c.channel = channel++;
    c.start_rad = stim::deg_to_rad(r.start_deg);
    c.stop_rad = stim::wrap_angle(stim::deg_to_rad(r.stop_deg));
    c.current_mA = r.current_mA;
    c.latency_s = 0.150;
    s.pattern.channels.push_back(c);
  }
  s.nominal_pulse_width_us = 300.0;
  return s;
}

// Subject S2 (thesis Table 4.1: T10, 57 years): geometry of thesis Table 4.2, model M2,
// a pattern proposed from the geometry (Table 4.3 intervals less 25 degrees at each end),
// latency 130 ms (thesis §4.4.3).
VirtualSubject make_s2() {
  VirtualSubject s;
  CyclistParameters& p = s.cyclist;
  p.name = "S2";
  p.description =
      "Paraplegic subject S2 on trike I and cycle trainer (Schauer thesis Table 4.1, geometry Table 4.2, "
      "pattern from the Table 4.3 intervals); tuned so that a PRBS test around 50 rpm identifies "
      "model M2 (seed 000 Tabelle 2).";
  p.geometry = stim::RiderGeometry{};  // Table 4.2
  p.thigh_mass_kg = 6.5;
  p.shank_mass_kg = 4.2;
  p.crank_inertia_kgm2 = 1.9;
  p.static_friction_Nm = 0.6;
  p.viscous_friction_Nms = 0.05;
  p.nominal_resistance_Nms = 0.9;
  p.muscles = {muscle("right_quadriceps", MuscleGroup::quadriceps, Side::right, 0, 25.0),
               muscle("left_quadriceps", MuscleGroup::quadriceps, Side::left, 1, 22.0),
               muscle("right_hamstrings", MuscleGroup::hamstrings, Side::right, 2, 12.0),
               muscle("left_hamstrings", MuscleGroup::hamstrings, Side::left, 3, 11.0),
               muscle("right_gluteus", MuscleGroup::gluteus, Side::right, 4, 14.0),
               muscle("left_gluteus", MuscleGroup::gluteus, Side::left, 5, 13.0)};
  for (MuscleParameters& m : p.muscles) {
    m.threshold_charge_nC = 5000.0;
    m.fatigue_time_constant_s = 300.0;
    m.saturation_charge_nC = 29000.0;
    m.max_shortening_velocity_rad_s = 8.0;
  }
  stim::PatternProposal proposal;
  proposal.margin_rad = stim::deg_to_rad(25.0);
  proposal.quadriceps_current_mA = 90.0;
  proposal.hamstrings_current_mA = 80.0;
  proposal.gluteus_current_mA = 80.0;
  proposal.latency_s = 0.130;
  s.pattern = stim::propose_pattern(p.geometry, proposal);
  s.nominal_pulse_width_us = 300.0;
  return s;
}

}  // namespace

std::vector<std::string> cyclist_preset_names() { return {"S1", "S2"}; }

VirtualSubject subject_preset(const std::string& name) {
  if (name == "S1" || name == "s1") return make_s1();
  if (name == "S2" || name == "s2") return make_s2();
  throw std::invalid_argument("unknown subject preset '" + name + "' (S1, S2)");
}

CyclistParameters cyclist_preset(const std::string& name) { return subject_preset(name).cyclist; }

}  // namespace fesctl::plants
