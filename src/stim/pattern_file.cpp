#include "fesctl/stim/pattern_file.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::stim {
namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(12) << v;
  std::string t = s.str();
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

}  // namespace

bool muscle_from_name(const std::string& name, MuscleGroup& group, Side& side) {
  bool has_side = false;
  if (name.find("right") != std::string::npos) {
    side = Side::right;
    has_side = true;
  } else if (name.find("left") != std::string::npos) {
    side = Side::left;
    has_side = true;
  }
  bool has_group = true;
  if (name.find("quadriceps") != std::string::npos) {
    group = MuscleGroup::quadriceps;
  } else if (name.find("hamstring") != std::string::npos) {
    group = MuscleGroup::hamstrings;
  } else if (name.find("gluteus") != std::string::npos) {
    group = MuscleGroup::gluteus;
  } else {
    has_group = false;
  }
  return has_side && has_group;
}

PatternSettings read_pattern(config::TomlReader& r) {
  PatternSettings p;
  p.decision_period_s = r.number("decision_period_ms", p.decision_period_s * 1e3) * 1e-3;
  p.stimulation_period_decisions = r.integer("stimulation_period_decisions", p.stimulation_period_decisions);
  p.onset_ramp_pulses = r.integer("onset_ramp_pulses", p.onset_ramp_pulses);
  p.inhibit_reactivation = r.boolean("inhibit_reactivation", p.inhibit_reactivation);
  for (config::TomlReader& c : r.tables("channel")) {
    ChannelSettings ch;
    ch.name = c.required_string("name");
    MuscleGroup group = MuscleGroup::other;
    Side side = Side::right;
    muscle_from_name(ch.name, group, side);
    ch.muscle = c.has("muscle") ? parse_muscle_group(c.choice("muscle", "", kMuscleGroupNames)) : group;
    ch.side = c.has("side") ? parse_side(c.choice("side", "", kSideNames)) : side;
    ch.channel = c.integer("channel", static_cast<int>(p.channels.size()));
    ch.start_rad = deg_to_rad(c.required_number("start_deg"));
    ch.stop_rad = deg_to_rad(c.required_number("stop_deg"));
    ch.current_mA = c.required_number("current_mA");
    ch.latency_s = c.number("latency_ms", ch.latency_s * 1e3) * 1e-3;
    const std::string mode = c.choice("mode", "single", {"single", "doublet", "triplet"});
    ch.mode = mode == "doublet" ? PulseMode::doublet : mode == "triplet" ? PulseMode::triplet : PulseMode::single;
    ch.limits.max_current_mA = c.number("max_current_mA", ch.limits.max_current_mA);
    ch.limits.max_pulse_width_us = c.number("max_pulse_width_us", ch.limits.max_pulse_width_us);
    ch.limits.max_frequency_Hz = c.number("max_frequency_Hz", ch.limits.max_frequency_Hz);
    c.finish();
    p.channels.push_back(ch);
  }
  r.finish();
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string table = r.path().empty() ? "" : " [" + r.path() + "]";
    throw std::invalid_argument(r.source() + table + ": " + e.what());
  }
  return p;
}

PatternSettings parse_pattern(const std::string& toml_text, const std::string& source) {
  const toml::table root = config::parse_toml_text(toml_text, source);
  config::TomlReader r(root, "", source);
  return read_pattern(r);
}

PatternSettings load_pattern_file(const std::string& path) {
  const toml::table root = config::parse_toml_file(path);
  config::TomlReader r(root, "", path);
  return read_pattern(r);
}

std::string format_pattern(const PatternSettings& p, const std::string& table_prefix) {
  std::ostringstream s;
  s << "decision_period_ms = " << number_text(p.decision_period_s * 1e3) << "\n"
    << "stimulation_period_decisions = " << p.stimulation_period_decisions << "\n"
    << "onset_ramp_pulses = " << p.onset_ramp_pulses << "\n"
    << "inhibit_reactivation = " << (p.inhibit_reactivation ? "true" : "false") << "\n";
  for (const ChannelSettings& c : p.channels) {
    const char* mode = c.mode == PulseMode::doublet   ? "doublet"
                       : c.mode == PulseMode::triplet ? "triplet"
                                                      : "single";
    s << "\n[[" << table_prefix << "channel]]\n"
      << "name = \"" << c.name << "\"\n"
      << "muscle = \"" << to_string(c.muscle) << "\"\n"
      << "side = \"" << to_string(c.side) << "\"\n"
      << "channel = " << c.channel << "\n"
      << "start_deg = " << number_text(std::round(rad_to_deg(c.start_rad) * 1e9) / 1e9) << "\n"
      << "stop_deg = " << number_text(std::round(rad_to_deg(c.stop_rad) * 1e9) / 1e9) << "\n"
      << "current_mA = " << number_text(c.current_mA) << "\n"
      << "latency_ms = " << number_text(c.latency_s * 1e3) << "\n"
      << "mode = \"" << mode << "\"\n"
      << "max_current_mA = " << number_text(c.limits.max_current_mA) << "\n"
      << "max_pulse_width_us = " << number_text(c.limits.max_pulse_width_us) << "\n"
      << "max_frequency_Hz = " << number_text(c.limits.max_frequency_Hz) << "\n";
  }
  return s.str();
}

}  // namespace fesctl::stim
