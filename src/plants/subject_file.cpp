#include "fesctl/plants/subject_file.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "fesctl/config/toml_reader.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/pattern_file.hpp"

namespace fesctl::plants {
namespace {

VirtualSubject read_subject(const toml::table& root, const std::string& source) {
  VirtualSubject s;
  CyclistParameters& p = s.cyclist;
  config::TomlReader r(root, "", source);
  p.name = r.string("name", p.name);
  p.description = r.string("description", p.description);
  s.nominal_pulse_width_us = r.number("nominal_pulse_width_us", s.nominal_pulse_width_us);
  {
    config::TomlReader g = r.table("geometry");
    p.geometry.thigh_m = g.number("thigh_m", p.geometry.thigh_m);
    p.geometry.shank_m = g.number("shank_m", p.geometry.shank_m);
    p.geometry.crank_m = g.number("crank_m", p.geometry.crank_m);
    p.geometry.hip_crank_m = g.number("hip_crank_m", p.geometry.hip_crank_m);
    p.geometry.hip_crank_slope_rad =
        stim::deg_to_rad(g.number("hip_crank_slope_deg", stim::rad_to_deg(p.geometry.hip_crank_slope_rad)));
    g.finish();
  }
  {
    config::TomlReader g = r.table("legs");
    p.thigh_mass_kg = g.number("thigh_mass_kg", p.thigh_mass_kg);
    p.shank_mass_kg = g.number("shank_mass_kg", p.shank_mass_kg);
    p.thigh_com_fraction = g.number("thigh_com_fraction", p.thigh_com_fraction);
    p.shank_com_fraction = g.number("shank_com_fraction", p.shank_com_fraction);
    p.thigh_gyration_fraction = g.number("thigh_gyration_fraction", p.thigh_gyration_fraction);
    p.shank_gyration_fraction = g.number("shank_gyration_fraction", p.shank_gyration_fraction);
    g.finish();
  }
  {
    config::TomlReader g = r.table("trainer");
    p.crank_inertia_kgm2 = g.number("crank_inertia_kgm2", p.crank_inertia_kgm2);
    p.static_friction_Nm = g.number("static_friction_Nm", p.static_friction_Nm);
    p.static_friction_smoothing_rad_s = g.number("static_friction_smoothing_rad_s", p.static_friction_smoothing_rad_s);
    p.viscous_friction_Nms = g.number("viscous_friction_Nms", p.viscous_friction_Nms);
    p.nominal_resistance_Nms = g.number("nominal_resistance_Nms", p.nominal_resistance_Nms);
    g.finish();
  }
  {
    config::TomlReader g = r.table("noise");
    p.torque_noise_Nm = g.number("torque_noise_Nm", p.torque_noise_Nm);
    p.torque_noise_time_constant_s = g.number("torque_noise_time_constant_s", p.torque_noise_time_constant_s);
    g.finish();
  }
  {
    config::TomlReader g = r.table("sensor");
    p.encoder_bits = g.integer("encoder_bits", p.encoder_bits);
    p.sensor_period_s = g.number("sensor_period_s", p.sensor_period_s);
    p.cadence_window_s = g.number("cadence_window_s", p.cadence_window_s);
    p.cadence_filter_time_constant_s = g.number("cadence_filter_time_constant_s", p.cadence_filter_time_constant_s);
    g.finish();
  }
  {
    config::TomlReader g = r.table("simulation");
    p.integration_step_s = g.number("integration_step_s", p.integration_step_s);
    p.pulse_hold_s = g.number("pulse_hold_s", p.pulse_hold_s);
    g.finish();
  }
  int index = 0;
  for (config::TomlReader& g : r.tables("muscle")) {
    MuscleParameters m;
    m.name = g.required_string("name");
    MuscleGroup group = MuscleGroup::other;
    Side side = Side::right;
    stim::muscle_from_name(m.name, group, side);
    m.group = g.has("group") ? stim::parse_muscle_group(g.choice("group", "", stim::kMuscleGroupNames)) : group;
    m.side = g.has("side") ? stim::parse_side(g.choice("side", "", stim::kSideNames)) : side;
    m.channel = g.integer("channel", index++);
    m.max_torque_Nm = g.number("max_torque_Nm", m.max_torque_Nm);
    m.threshold_charge_nC = g.number("threshold_charge_nC", m.threshold_charge_nC);
    m.saturation_charge_nC = g.number("saturation_charge_nC", m.saturation_charge_nC);
    m.contraction_delay_s = g.number("contraction_delay_s", m.contraction_delay_s);
    m.activation_time_constant_s = g.number("activation_time_constant_s", m.activation_time_constant_s);
    m.relaxation_delay_s = g.number("relaxation_delay_s", m.relaxation_delay_s);
    m.relaxation_time_constant_s = g.number("relaxation_time_constant_s", m.relaxation_time_constant_s);
    m.fatigue_time_constant_s = g.number("fatigue_time_constant_s", m.fatigue_time_constant_s);
    m.recovery_time_constant_s = g.number("recovery_time_constant_s", m.recovery_time_constant_s);
    m.min_fitness = g.number("min_fitness", m.min_fitness);
    m.coactivation_ratio = g.number("coactivation_ratio", m.group == MuscleGroup::gluteus ? 0.0 : m.coactivation_ratio);
    m.max_shortening_velocity_rad_s = g.number("max_shortening_velocity_rad_s", m.max_shortening_velocity_rad_s);
    m.max_lengthening_factor = g.number("max_lengthening_factor", m.max_lengthening_factor);
    g.finish();
    p.muscles.push_back(m);
  }
  if (r.has("pattern")) {
    config::TomlReader pattern = r.table("pattern");
    s.pattern = stim::read_pattern(pattern);
  }
  r.finish();
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return s;
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(12) << v;
  std::string t = s.str();
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

VirtualSubject parse_subject(const std::string& toml_text, const std::string& source) {
  return read_subject(config::parse_toml_text(toml_text, source), source);
}

VirtualSubject load_subject_file(const std::string& path) {
  return read_subject(config::parse_toml_file(path), path);
}

VirtualSubject load_subject(const std::string& name_or_path) {
  for (const std::string& preset : cyclist_preset_names()) {
    if (name_or_path == preset) return subject_preset(preset);
  }
  if (!std::filesystem::exists(name_or_path)) {
    throw std::invalid_argument("subject '" + name_or_path + "' is neither a preset (S1, S2) nor a file");
  }
  return load_subject_file(name_or_path);
}

std::string format_subject(const VirtualSubject& s) {
  const CyclistParameters& p = s.cyclist;
  std::ostringstream o;
  o << "# Virtual FES cyclist (rider + trike + cycle trainer); see docs/cycling-model.md.\n"
    << "name = " << quoted(p.name) << "\n"
    << "description = " << quoted(p.description) << "\n"
    << "nominal_pulse_width_us = " << num(s.nominal_pulse_width_us) << "\n\n"
    << "[geometry]  # five-bar linkage, Schauer thesis (4.1)-(4.3), Table 4.2\n"
    << "thigh_m = " << num(p.geometry.thigh_m) << "\n"
    << "shank_m = " << num(p.geometry.shank_m) << "\n"
    << "crank_m = " << num(p.geometry.crank_m) << "\n"
    << "hip_crank_m = " << num(p.geometry.hip_crank_m) << "\n"
    << "hip_crank_slope_deg = " << num(std::round(stim::rad_to_deg(p.geometry.hip_crank_slope_rad) * 1e9) / 1e9) << "\n\n"
    << "[legs]\n"
    << "thigh_mass_kg = " << num(p.thigh_mass_kg) << "\n"
    << "shank_mass_kg = " << num(p.shank_mass_kg) << "\n"
    << "thigh_com_fraction = " << num(p.thigh_com_fraction) << "\n"
    << "shank_com_fraction = " << num(p.shank_com_fraction) << "\n"
    << "thigh_gyration_fraction = " << num(p.thigh_gyration_fraction) << "\n"
    << "shank_gyration_fraction = " << num(p.shank_gyration_fraction) << "\n\n"
    << "[trainer]\n"
    << "crank_inertia_kgm2 = " << num(p.crank_inertia_kgm2) << "\n"
    << "static_friction_Nm = " << num(p.static_friction_Nm) << "\n"
    << "static_friction_smoothing_rad_s = " << num(p.static_friction_smoothing_rad_s) << "\n"
    << "viscous_friction_Nms = " << num(p.viscous_friction_Nms) << "\n"
    << "nominal_resistance_Nms = " << num(p.nominal_resistance_Nms) << "\n\n"
    << "[noise]\n"
    << "torque_noise_Nm = " << num(p.torque_noise_Nm) << "\n"
    << "torque_noise_time_constant_s = " << num(p.torque_noise_time_constant_s) << "\n\n"
    << "[sensor]  # 10-bit absolute encoder, cadence by differentiation + low-pass\n"
    << "encoder_bits = " << p.encoder_bits << "\n"
    << "sensor_period_s = " << num(p.sensor_period_s) << "\n"
    << "cadence_window_s = " << num(p.cadence_window_s) << "\n"
    << "cadence_filter_time_constant_s = " << num(p.cadence_filter_time_constant_s) << "\n\n"
    << "[simulation]\n"
    << "integration_step_s = " << num(p.integration_step_s) << "\n"
    << "pulse_hold_s = " << num(p.pulse_hold_s) << "\n";
  for (const MuscleParameters& m : p.muscles) {
    o << "\n[[muscle]]\n"
      << "name = " << quoted(m.name) << "\n"
      << "group = " << quoted(stim::to_string(m.group)) << "\n"
      << "side = " << quoted(stim::to_string(m.side)) << "\n"
      << "channel = " << m.channel << "\n"
      << "max_torque_Nm = " << num(m.max_torque_Nm) << "\n"
      << "threshold_charge_nC = " << num(m.threshold_charge_nC) << "\n"
      << "saturation_charge_nC = " << num(m.saturation_charge_nC) << "\n"
      << "contraction_delay_s = " << num(m.contraction_delay_s) << "\n"
      << "activation_time_constant_s = " << num(m.activation_time_constant_s) << "\n"
      << "relaxation_delay_s = " << num(m.relaxation_delay_s) << "\n"
      << "relaxation_time_constant_s = " << num(m.relaxation_time_constant_s) << "\n"
      << "fatigue_time_constant_s = " << num(m.fatigue_time_constant_s) << "\n"
      << "recovery_time_constant_s = " << num(m.recovery_time_constant_s) << "\n"
      << "min_fitness = " << num(m.min_fitness) << "\n"
      << "coactivation_ratio = " << num(m.coactivation_ratio) << "\n"
      << "max_shortening_velocity_rad_s = " << num(m.max_shortening_velocity_rad_s) << "\n"
      << "max_lengthening_factor = " << num(m.max_lengthening_factor) << "\n";
  }
  o << "\n[pattern]  # angles in degrees, 0 = cranks horizontal, right crank towards the hip\n"
    << stim::format_pattern(s.pattern, "pattern.");
  return o.str();
}

}  // namespace fesctl::plants
