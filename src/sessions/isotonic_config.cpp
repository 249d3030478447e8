#include "fesctl/sessions/isotonic_config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/config/toml_reader.hpp"

namespace fesctl::sessions {

using config::TomlReader;

namespace {

[[noreturn]] void bad(const std::string& field, double value, const std::string& why) {
  throw std::invalid_argument(fmt::format("{} = {}: {}", field, value, why));
}

void check_schedule(const runtime::StepSchedule& s, const std::string& field, double lo, double hi,
                    double duration_s) {
  if (s.initial() < lo || s.initial() > hi) bad(field + ".initial", s.initial(), fmt::format("must be in [{}, {}]", lo, hi));
  for (std::size_t i = 0; i < s.steps().size(); ++i) {
    const runtime::Step& st = s.steps()[i];
    if (st.value < lo || st.value > hi) {
      bad(fmt::format("{}.steps[{}] value", field, i), st.value, fmt::format("must be in [{}, {}]", lo, hi));
    }
    if (st.t_s >= duration_s) {
      bad(fmt::format("{}.steps[{}] time", field, i), st.t_s, fmt::format("must be before the end of the test ({} s)", duration_s));
    }
  }
}

runtime::StepSchedule read_schedule(TomlReader& t, const std::string& initial_key,
                                    const runtime::StepSchedule& fallback) {
  const double initial = t.number(initial_key, fallback.initial());
  const auto pairs = t.pairs("steps");
  if (!pairs) return runtime::StepSchedule(initial, fallback.steps());
  std::vector<runtime::Step> steps;
  for (const auto& [time, value] : *pairs) steps.push_back({time, value});
  try {
    return runtime::StepSchedule(initial, steps);
  } catch (const std::invalid_argument& e) {
    t.fail("steps", e.what());
  }
}

}  // namespace

std::vector<ChannelSetting> table_6_1_channels() {
  return {
      {"right_quadriceps", 55.0, 155.0, 90.0}, {"left_quadriceps", 235.0, 335.0, 80.0},
      {"right_hamstrings", 190.0, 265.0, 80.0}, {"left_hamstrings", 10.0, 85.0, 90.0},
      {"right_gluteus", 90.0, 180.0, 70.0},    {"left_gluteus", 270.0, 0.0, 80.0},
  };
}

void IsotonicConfig::validate() const {
  if (subject.empty()) throw std::invalid_argument("subject is missing (e.g. subject = \"S1\")");
  const double f = stimulation.frequency_Hz;
  if (!(f > 0.0) || f < safety.min_frequency_Hz || f > safety.max_frequency_Hz) {
    bad("stimulation.frequency_Hz", f,
        fmt::format("must be within the safety limits [{}, {}] Hz", safety.min_frequency_Hz, safety.max_frequency_Hz));
  }
  if (!(stimulation.latency_ms >= 0.0) || stimulation.latency_ms > 500.0) {
    bad("stimulation.latency_ms", stimulation.latency_ms, "must be in [0, 500] ms");
  }
  if (stimulation.channels.size() > devices::kMaxStimChannels) {
    bad("stimulation.channel (count)", static_cast<double>(stimulation.channels.size()),
        fmt::format("must be 1..{}", devices::kMaxStimChannels));
  }
  for (std::size_t i = 0; i < stimulation.channels.size(); ++i) {
    const ChannelSetting& c = stimulation.channels[i];
    const std::string key = fmt::format("stimulation.channel[{}]", i);
    if (c.start_deg < 0.0 || c.start_deg >= 360.0) bad(key + ".start_deg", c.start_deg, "must be in [0, 360)");
    if (c.stop_deg < 0.0 || c.stop_deg >= 360.0) bad(key + ".stop_deg", c.stop_deg, "must be in [0, 360)");
    if (c.start_deg == c.stop_deg) bad(key + ".stop_deg", c.stop_deg, "equals start_deg (empty interval)");
    if (!(c.current_mA > 0.0) || c.current_mA > safety.max_current_mA) {
      bad(key + ".current_mA", c.current_mA, fmt::format("must be in (0, {}] mA (safety.max_current_mA)", safety.max_current_mA));
    }
  }
  safety.validate();
  const double wmax = safety.max_pulse_width_us;
  if (!(prbs.duration_s > 0.0)) bad("prbs.duration_s", prbs.duration_s, "must be > 0");
  if (!(prbs.amplitude_us > 0.0)) bad("prbs.amplitude_us", prbs.amplitude_us, "must be > 0");
  if (prbs.mean_us - prbs.amplitude_us < 0.0 || prbs.mean_us + prbs.amplitude_us > wmax) {
    bad("prbs.mean_us", prbs.mean_us,
        fmt::format("mean +- amplitude ({}) must stay within [0, {}] us (safety.max_pulse_width_us)", prbs.amplitude_us, wmax));
  }
  if (prbs.register_bits < 3 || prbs.register_bits > 16) bad("prbs.register_bits", prbs.register_bits, "must be in [3, 16]");
  if (prbs.bit_samples < 1) bad("prbs.bit_samples", prbs.bit_samples, "must be >= 1");
  if (!(prbs.resistance >= 0.0)) bad("prbs.resistance", prbs.resistance, "must be >= 0");
  if (!(prbs.trim_start_s >= 0.0) || prbs.trim_start_s >= 0.5 * prbs.duration_s) {
    bad("prbs.trim_start_s", prbs.trim_start_s, "must be in [0, duration_s / 2)");
  }
  if (identification.max_den_order < 1 || identification.max_den_order > 5) {
    bad("identification.max_den_order", identification.max_den_order, "must be in [1, 5]");
  }
  if (identification.num_coeffs < 1 || identification.num_coeffs > 4) {
    bad("identification.num_coeffs", identification.num_coeffs, "must be in [1, 4]");
  }
  if (identification.max_delay < 1 || identification.max_delay > 40) {
    bad("identification.max_delay", identification.max_delay, "must be in [1, 40]");
  }
  if (!(design.rho > 0.0)) bad("design.rho", design.rho, "must be > 0");
  if (!(design.t_obs_s > 0.0)) bad("design.t_obs_s", design.t_obs_s, "must be > 0");
  if (!(design.t_rF_s > 0.0)) bad("design.t_rF_s", design.t_rF_s, "must be > 0");
  const double v_lo = safety.min_cadence_rpm, v_hi = safety.max_cadence_rpm;
  if (design.sd_cadence_rpm <= 0.0 || design.sd_cadence_rpm * 2.0 * M_PI / 60.0 >= M_PI * f) {
    bad("design.sd_cadence_rpm", design.sd_cadence_rpm, "must be > 0 and below the Nyquist frequency");
  }
  if (!(design.min_gain_margin >= 1.0)) bad("design.min_gain_margin", design.min_gain_margin, "must be >= 1");
  if (!(design.min_phase_margin_deg >= 0.0) || design.min_phase_margin_deg >= 90.0) {
    bad("design.min_phase_margin_deg", design.min_phase_margin_deg, "must be in [0, 90)");
  }
  if (!(design.max_sensitivity >= 1.0)) bad("design.max_sensitivity", design.max_sensitivity, "must be >= 1");
  if (!(initial_cadence_rpm >= v_lo && initial_cadence_rpm <= v_hi)) {
    bad("initial_cadence_rpm", initial_cadence_rpm, fmt::format("must be in [{}, {}] (safety cadence range)", v_lo, v_hi));
  }
  if (!(spin_up_timeout_s > 0.0 && spin_up_timeout_s <= 120.0)) {
    bad("spin_up_timeout_s", spin_up_timeout_s, "must be in (0, 120]");
  }
  if (nominal_resistance && !(*nominal_resistance > 0.0)) bad("nominal_resistance", *nominal_resistance, "must be > 0");
  if (!(ct.duration_s > 0.0)) bad("ct.duration_s", ct.duration_s, "must be > 0");
  if (!(ct.resistance >= 0.0)) bad("ct.resistance", ct.resistance, "must be >= 0");
  check_schedule(ct.reference_rpm, "ct.reference", v_lo, v_hi, ct.duration_s);
  if (!(dr.duration_s > 0.0)) bad("dr.duration_s", dr.duration_s, "must be > 0");
  if (dr.reference_rpm < v_lo || dr.reference_rpm > v_hi) {
    bad("dr.reference_rpm", dr.reference_rpm, fmt::format("must be in [{}, {}] (safety cadence range)", v_lo, v_hi));
  }
  check_schedule(dr.resistance, "dr.resistance", 0.0, 1e6, dr.duration_s);
}

IsotonicConfig parse_isotonic_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  IsotonicConfig c;
  TomlReader r(root, "", source_name);
  // read with a fallback so that a misspelt key ("subjekt") is reported as unknown first
  c.subject = r.string("subject", "");
  const std::int64_t seed = r.integer<std::int64_t>("seed", 1);
  if (seed < 0) r.fail("seed", "must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  c.initial_cadence_rpm = r.number("initial_cadence_rpm", c.initial_cadence_rpm);
  c.spin_up_timeout_s = r.number("spin_up_timeout_s", c.spin_up_timeout_s);
  c.compare_without_sd = r.boolean("compare_without_sd", c.compare_without_sd);
  if (r.has("nominal_resistance")) c.nominal_resistance = r.number("nominal_resistance", 1.0);

  TomlReader st = r.table("stimulation");
  c.stimulation.frequency_Hz = st.number("frequency_Hz", c.stimulation.frequency_Hz);
  c.stimulation.latency_ms = st.number("latency_ms", c.stimulation.latency_ms);
  std::vector<TomlReader> channels = st.tables("channel");
  {
    for (TomlReader& ch : channels) {
      ChannelSetting s;
      s.muscle = ch.required_string("muscle");
      s.start_deg = ch.required_number("start_deg");
      s.stop_deg = ch.required_number("stop_deg");
      s.current_mA = ch.required_number("current_mA");
      ch.finish();
      c.stimulation.channels.push_back(s);
    }
  }
  st.finish();

  TomlReader sa = r.table("safety");
  c.safety.max_pulse_width_us = sa.number("max_pulse_width_us", c.safety.max_pulse_width_us);
  c.safety.max_current_mA = sa.number("max_current_mA", c.safety.max_current_mA);
  c.safety.min_frequency_Hz = sa.number("min_frequency_Hz", c.safety.min_frequency_Hz);
  c.safety.max_frequency_Hz = sa.number("max_frequency_Hz", c.safety.max_frequency_Hz);
  c.safety.stale_timeout_s = sa.number("stale_timeout_s", c.safety.stale_timeout_s);
  c.safety.min_cadence_rpm = sa.number("min_cadence_rpm", c.safety.min_cadence_rpm);
  c.safety.max_cadence_rpm = sa.number("max_cadence_rpm", c.safety.max_cadence_rpm);
  sa.finish();

  TomlReader pr = r.table("prbs");
  c.prbs.duration_s = pr.number("duration_s", c.prbs.duration_s);
  c.prbs.mean_us = pr.number("mean_us", c.prbs.mean_us);
  c.prbs.amplitude_us = pr.number("amplitude_us", c.prbs.amplitude_us);
  c.prbs.register_bits = pr.integer("register_bits", c.prbs.register_bits);
  c.prbs.bit_samples = pr.integer("bit_samples", c.prbs.bit_samples);
  c.prbs.resistance = pr.number("resistance", c.prbs.resistance);
  c.prbs.trim_start_s = pr.number("trim_start_s", c.prbs.trim_start_s);
  pr.finish();

  TomlReader id = r.table("identification");
  c.identification.max_den_order = id.integer("max_den_order", c.identification.max_den_order);
  c.identification.num_coeffs = id.integer("num_coeffs", c.identification.num_coeffs);
  c.identification.max_delay = id.integer("max_delay", c.identification.max_delay);
  id.finish();

  TomlReader de = r.table("design");
  c.design.rho = de.number("rho", c.design.rho);
  c.design.t_obs_s = de.number("t_obs_s", c.design.t_obs_s);
  c.design.t_rF_s = de.number("t_rF_s", c.design.t_rF_s);
  c.design.sd_cadence_rpm = de.number("sd_cadence_rpm", c.design.sd_cadence_rpm);
  c.design.min_gain_margin = de.number("min_gain_margin", c.design.min_gain_margin);
  c.design.min_phase_margin_deg = de.number("min_phase_margin_deg", c.design.min_phase_margin_deg);
  c.design.max_sensitivity = de.number("max_sensitivity", c.design.max_sensitivity);
  de.finish();

  TomlReader ct = r.table("ct");
  c.ct.duration_s = ct.number("duration_s", c.ct.duration_s);
  c.ct.resistance = ct.number("resistance", c.ct.resistance);
  c.ct.reference_rpm = read_schedule(ct, "initial_rpm", c.ct.reference_rpm);
  ct.finish();

  TomlReader dr = r.table("dr");
  c.dr.duration_s = dr.number("duration_s", c.dr.duration_s);
  c.dr.reference_rpm = dr.number("reference_rpm", c.dr.reference_rpm);
  c.dr.resistance = read_schedule(dr, "initial_resistance", c.dr.resistance);
  dr.finish();
  r.finish();
  if (c.subject.empty()) {
    throw std::invalid_argument(fmt::format("{}: subject is missing (e.g. subject = \"S1\")", source_name));
  }

  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source_name, e.what()));
  }
  return c;
}

IsotonicConfig load_isotonic_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("cannot read session file '{}'", path));
  std::ostringstream s;
  s << in.rdbuf();
  return parse_isotonic_config(s.str(), path);
}

}  // namespace fesctl::sessions
