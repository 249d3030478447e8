#include "fesctl/sessions/isotonic/isotonic_config.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "fesctl/base/checks.hpp"
#include "fesctl/config/check_options.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/config/toml_write_archive.hpp"
#include "fesctl/stim/pattern_file.hpp"

namespace fesctl::sessions {

using config::TomlReader;

namespace {

void check_schedule(const runtime::StepSchedule& s, const std::string& field, double lo, double hi,
                    double duration_s) {
  if (s.initial() < lo || s.initial() > hi)
    input_error(field + ".initial", s.initial(), fmt::format("must be in [{}, {}]", lo, hi));
  for (std::size_t i = 0; i < s.steps().size(); ++i) {
    const runtime::Step& st = s.steps()[i];
    if (st.value < lo || st.value > hi) {
      input_error(fmt::format("{}.steps[{}] value", field, i), st.value,
                  fmt::format("must be in [{}, {}]", lo, hi));
    }
    if (st.t_s >= duration_s) {
      input_error(fmt::format("{}.steps[{}] time", field, i), st.t_s,
                  fmt::format("must be before the end of the test ({} s)", duration_s));
    }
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
  // every single-key bound is declared in Serialize; what follows relates several keys
  config::check_options(*this);
  const double f = stimulation.frequency_Hz;
  if (f < safety.min_frequency_Hz || f > safety.max_frequency_Hz) {
    input_error("stimulation.frequency_Hz", f,
                fmt::format("must be within the safety limits [{}, {}] Hz", safety.min_frequency_Hz,
                            safety.max_frequency_Hz));
  }
  if (stimulation.channels.size() > devices::kMaxStimChannels) {
    input_error("stimulation.channel (count)", static_cast<double>(stimulation.channels.size()),
                fmt::format("must be 1..{}", devices::kMaxStimChannels));
  }
  for (std::size_t i = 0; i < stimulation.channels.size(); ++i) {
    const ChannelSetting& c = stimulation.channels[i];
    const std::string key = fmt::format("stimulation.channel[{}]", i);
    if (c.start_deg == c.stop_deg)
      input_error(key + ".stop_deg", c.stop_deg, "equals start_deg (empty interval)");
    stim::MuscleGroup group{};
    stim::Side side{};
    if (!stim::muscle_from_name(c.muscle, group, side)) {
      throw std::invalid_argument(fmt::format(
          "{}.muscle = \"{}\": not a muscle group (e.g. right_quadriceps, left_hamstrings, right_gluteus)",
          key, c.muscle));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (stimulation.channels[j].muscle == c.muscle) {
        throw std::invalid_argument(fmt::format(
            "{}.muscle = \"{}\": stimulation.channel[{}] already stimulates it", key, c.muscle, j));
      }
    }
    if (c.current_mA > safety.max_current_mA) {
      input_error(key + ".current_mA", c.current_mA,
                  fmt::format("must be in (0, {}] mA (safety.max_current_mA)", safety.max_current_mA));
    }
  }
  safety.validate();
  const double wmax = safety.max_pulse_width_us;
  if (prbs.mean_us - prbs.amplitude_us < 0.0 || prbs.mean_us + prbs.amplitude_us > wmax) {
    input_error("prbs.mean_us", prbs.mean_us,
                fmt::format("mean +- amplitude ({}) must stay within [0, {}] us (safety.max_pulse_width_us)",
                            prbs.amplitude_us, wmax));
  }
  if (prbs.trim_start_s >= 0.5 * prbs.duration_s) {
    input_error("prbs.trim_start_s", prbs.trim_start_s, "must be in [0, duration_s / 2)");
  }
  const double v_lo = safety.min_cadence_rpm, v_hi = safety.max_cadence_rpm;
  if (design.sd_cadence_rpm * 2.0 * M_PI / 60.0 >= M_PI * f) {
    input_error("design.sd_cadence_rpm", design.sd_cadence_rpm,
                "must be > 0 and below the Nyquist frequency");
  }
  if (!(initial_cadence_rpm >= v_lo && initial_cadence_rpm <= v_hi)) {
    input_error("initial_cadence_rpm", initial_cadence_rpm,
                fmt::format("must be in [{}, {}] (safety cadence range)", v_lo, v_hi));
  }
  check_schedule(ct.reference_rpm, "ct.reference", v_lo, v_hi, ct.duration_s);
  if (dr.reference_rpm < v_lo || dr.reference_rpm > v_hi) {
    input_error("dr.reference_rpm", dr.reference_rpm,
                fmt::format("must be in [{}, {}] (safety cadence range)", v_lo, v_hi));
  }
  check_schedule(dr.resistance, "dr.resistance", 0.0, 1e6, dr.duration_s);
}

IsotonicConfig parse_isotonic_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  IsotonicConfig c;
  TomlReader r(root, "", source_name);
  config::read_options(r, c);  // unknown keys, types and declared bounds, naming file:line and key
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
  const std::string text = config::toml_file_text(path);  // refuses a directory, /dev/null
  return parse_isotonic_config(text, path);
}

std::string format_isotonic_config(const IsotonicConfig& config) { return config::write_toml(config); }

nlohmann::json isotonic_config_to_json(const IsotonicConfig& config) { return config::options_to_json(config); }

std::string isotonic_config_keys_markdown() { return config::markdown_table(config::option_rows<IsotonicConfig>()); }

}  // namespace fesctl::sessions
