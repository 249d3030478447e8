#include "fesctl/sessions/drop_foot_config.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fesctl/config/toml_reader.hpp"

namespace fesctl::sessions {

using config::TomlReader;

namespace {
[[noreturn]] void bad(const std::string& key, double value, const std::string& why) {
  throw std::invalid_argument(fmt::format("{} = {}: {}", key, value, why));
}
}  // namespace

void DropFootConfig::validate() const {
  if (strides < 1 || strides > 10000) bad("strides", strides, "must be in [1, 10000]");
  if (swing.pass_length < 2 || swing.pass_length > 500)
    bad("swing.pass_length", swing.pass_length, "must be in [2, 500]");
  if (!(swing.stance_s >= 0.0)) bad("swing.stance_s", swing.stance_s, "must be >= 0");
  if (!(swing.stance_jitter_s >= 0.0 && swing.stance_jitter_s <= swing.stance_s))
    bad("swing.stance_jitter_s", swing.stance_jitter_s, "must be in [0, stance_s]");
  foot.validate();
  geometry.validate();
  reference.validate();
  const auto& id = identification;
  if (id.profiles < 1 || id.profiles > 1000) bad("identification.profiles", id.profiles, "must be in [1, 1000]");
  if (!(id.level_min >= 0.0 && id.level_min <= id.level_max && id.level_max <= 1.0))
    bad("identification.level_max", id.level_max, "need 0 <= level_min <= level_max <= 1");
  if (!(id.excitation >= 0.0 && id.excitation <= 0.5))
    bad("identification.excitation", id.excitation, "must be in [0, 0.5]");
  if (id.method != "oe" && id.method != "arx")
    throw std::invalid_argument("identification.method = \"" + id.method + "\": must be oe or arx");
  if (id.na < 1 || id.na > 5) bad("identification.na", id.na, "must be in [1, 5]");
  if (id.nb < 0 || id.nb > 5) bad("identification.nb", id.nb, "must be in [0, 5]");
  if (id.nk_min < 0 || id.nk_max < id.nk_min || id.nk_max > 40)
    bad("identification.nk_max", id.nk_max, "need 0 <= nk_min <= nk_max <= 40");
  const auto& l = learning;
  if (l.learning_matrix != "diagonal" && l.learning_matrix != "inversion" &&
      l.learning_matrix != "model_inverse")
    throw std::invalid_argument("learning.learning_matrix = \"" + l.learning_matrix +
                                "\": must be diagonal, inversion or model_inverse");
  if (!std::isfinite(l.lambda) || l.lambda < 0.0 || l.lambda > 10.0)
    bad("learning.lambda", l.lambda, "must be in [0, 10]");
  if (!std::isfinite(l.l1) || !std::isfinite(l.l2)) bad("learning.l1", l.l1, "must be finite");
  if (l.phase_lead < -1 || l.phase_lead > 40) bad("learning.phase_lead", l.phase_lead, "must be -1 (auto) or in [0, 40]");
  if (l.q_filter != "butterworth" && l.q_filter != "identity")
    throw std::invalid_argument("learning.q_filter = \"" + l.q_filter + "\": must be butterworth or identity");
  if (l.q_edge != "truncated" && l.q_edge != "row_normalised")
    throw std::invalid_argument("learning.q_edge = \"" + l.q_edge + "\": must be truncated or row_normalised");
  if (l.q_order < 1 || l.q_order > 12) bad("learning.q_order", l.q_order, "must be in [1, 12]");
  if (!(l.q_cutoff_hz > 0.0 && l.q_cutoff_hz < 0.5 / foot.Ts_s))
    bad("learning.q_cutoff_hz", l.q_cutoff_hz, "must be in (0, Nyquist)");
  if (!(l.high_angle_weight >= 0.0 && l.high_angle_weight <= 1.0))
    bad("learning.high_angle_weight", l.high_angle_weight, "must be in [0, 1]");
  const auto& p = first_profile;
  if (!(p.level >= 0.0 && p.level <= 1.0)) bad("first_profile.level", p.level, "must be in [0, 1]");
  if (!(p.rise_s >= 0.0)) bad("first_profile.rise_s", p.rise_s, "must be >= 0");
  if (!(p.fall_s >= 0.0)) bad("first_profile.fall_s", p.fall_s, "must be >= 0");
}

DropFootConfig parse_drop_foot_config(const std::string& toml_text, const std::string& source_name) {
  const toml::table root = config::parse_toml_text(toml_text, source_name);
  DropFootConfig c;
  TomlReader r(root, "", source_name);
  const std::int64_t seed = r.integer<std::int64_t>("seed", 1);
  if (seed < 0) r.fail("seed", "must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  c.strides = r.integer("strides", c.strides);

  TomlReader sw = r.table("swing");
  c.swing.pass_length = sw.integer("pass_length", c.swing.pass_length);
  c.swing.stance_s = sw.number("stance_s", c.swing.stance_s);
  c.swing.stance_jitter_s = sw.number("stance_jitter_s", c.swing.stance_jitter_s);
  sw.finish();

  TomlReader ft = r.table("foot");
  plants::FootParameters& f = c.foot;
  f.substeps = ft.integer("substeps", f.substeps);
  f.recruitment_threshold = ft.number("recruitment_threshold", f.recruitment_threshold);
  f.recruitment_saturation = ft.number("recruitment_saturation", f.recruitment_saturation);
  f.recruitment_sigmoid = ft.number("recruitment_sigmoid", f.recruitment_sigmoid);
  f.activation_delay_samples = ft.integer("activation_delay_samples", f.activation_delay_samples);
  f.activation_time_constant_s = ft.number("activation_time_constant_s", f.activation_time_constant_s);
  f.muscle_gain = ft.number("muscle_gain", f.muscle_gain);
  f.creep_ratio = ft.number("creep_ratio", f.creep_ratio);
  f.creep_time_constant_s = ft.number("creep_time_constant_s", f.creep_time_constant_s);
  f.ankle_natural_frequency_hz = ft.number("ankle_natural_frequency_hz", f.ankle_natural_frequency_hz);
  f.ankle_damping_ratio = ft.number("ankle_damping_ratio", f.ankle_damping_ratio);
  f.fatigue_time_constant_s = ft.number("fatigue_time_constant_s", f.fatigue_time_constant_s);
  f.recovery_time_constant_s = ft.number("recovery_time_constant_s", f.recovery_time_constant_s);
  f.sensor_noise_std = ft.number("sensor_noise_std", f.sensor_noise_std);
  f.stride_gain_std = ft.number("stride_gain_std", f.stride_gain_std);
  f.stride_offset_std = ft.number("stride_offset_std", f.stride_offset_std);
  ft.finish();

  TomlReader ge = r.table("geometry");
  plants::FootSwingGeometry& g = c.geometry;
  g.foot_length_m = ge.number("foot_length_m", g.foot_length_m);
  g.ankle_height_start_m = ge.number("ankle_height_start_m", g.ankle_height_start_m);
  g.ankle_height_end_m = ge.number("ankle_height_end_m", g.ankle_height_end_m);
  g.ankle_height_bump_m = ge.number("ankle_height_bump_m", g.ankle_height_bump_m);
  g.pitch_min_deg = ge.number("pitch_min_deg", g.pitch_min_deg);
  g.pitch_max_deg = ge.number("pitch_max_deg", g.pitch_max_deg);
  ge.finish();

  TomlReader re = r.table("reference");
  c.reference.start = re.number("start", c.reference.start);
  c.reference.peak = re.number("peak", c.reference.peak);
  c.reference.end = re.number("end", c.reference.end);
  c.reference.rise_fraction = re.number("rise_fraction", c.reference.rise_fraction);
  re.finish();

  TomlReader id = r.table("identification");
  DropFootIdentification& i = c.identification;
  i.profiles = id.integer("profiles", i.profiles);
  i.level_min = id.number("level_min", i.level_min);
  i.level_max = id.number("level_max", i.level_max);
  i.excitation = id.number("excitation", i.excitation);
  i.method = id.string("method", i.method);
  i.na = id.integer("na", i.na);
  i.nb = id.integer("nb", i.nb);
  i.nk_min = id.integer("nk_min", i.nk_min);
  i.nk_max = id.integer("nk_max", i.nk_max);
  id.finish();

  TomlReader le = r.table("learning");
  DropFootLearning& l = c.learning;
  l.learning_matrix = le.string("learning_matrix", l.learning_matrix);
  l.lambda = le.number("lambda", l.lambda);
  l.l1 = le.number("l1", l.l1);
  l.l2 = le.number("l2", l.l2);
  l.phase_lead = le.integer("phase_lead", l.phase_lead);
  l.q_filter = le.string("q_filter", l.q_filter);
  l.q_order = le.integer("q_order", l.q_order);
  l.q_cutoff_hz = le.number("q_cutoff_hz", l.q_cutoff_hz);
  l.q_edge = le.string("q_edge", l.q_edge);
  l.high_angle_weight = le.number("high_angle_weight", l.high_angle_weight);
  le.finish();

  TomlReader fp = r.table("first_profile");
  c.first_profile.level = fp.number("level", c.first_profile.level);
  c.first_profile.rise_s = fp.number("rise_s", c.first_profile.rise_s);
  c.first_profile.fall_s = fp.number("fall_s", c.first_profile.fall_s);
  fp.finish();
  r.finish();

  c.foot.seed = static_cast<unsigned>(c.seed);
  c.validate();
  return c;
}

DropFootConfig load_drop_foot_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read session file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_drop_foot_config(text.str(), path);
}

}  // namespace fesctl::sessions
