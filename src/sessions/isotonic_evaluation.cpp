#include "fesctl/sessions/isotonic_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fesctl/sessions/isotonic_metrics.hpp"

namespace fesctl::sessions {

namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The usable samples: from the start-up skip to the last tick before the stop.
std::size_t usable_end(const TestRecord& rec) {
  return rec.t_s.empty() ? 0 : rec.t_s.size() - 1;  // the final tick is the stop (w = 0)
}

double mean(std::span<const double> x, std::size_t a, std::size_t b) {
  b = std::min(b, x.size());
  if (b <= a) return kNaN;
  double s = 0.0;
  for (std::size_t k = a; k < b; ++k) s += x[k];
  return s / static_cast<double>(b - a);
}

json pulse_width_range(const TestRecord& rec, std::size_t a, std::size_t b) {
  if (b <= a) return json::array({kNaN, kNaN});
  const auto [lo, hi] = std::minmax_element(rec.pulse_width_us.begin() + a, rec.pulse_width_us.begin() + b);
  return json::array({*lo, *hi});
}

/// Segments [t_i, t_{i+1}) of a piecewise-constant schedule, clipped to the test.
struct Segment {
  double t0, t1, value;
};
std::vector<Segment> segments(const runtime::StepSchedule& s, double duration_s) {
  std::vector<Segment> out;
  double t = 0.0, v = s.initial();
  for (const runtime::Step& st : s.steps()) {
    if (st.t_s >= duration_s) break;
    out.push_back({t, st.t_s, v});
    t = st.t_s;
    v = st.value;
  }
  out.push_back({t, duration_s, v});
  return out;
}

json segment_table(const TestRecord& rec, const std::vector<Segment>& segs, const std::vector<double>& smooth,
                   const char* value_name) {
  json out = json::array();
  const std::size_t end = usable_end(rec);
  for (const Segment& s : segs) {
    const std::size_t a = index_at(rec.t_s, s.t0), b = std::min(index_at(rec.t_s, s.t1), end);
    const std::size_t tail = index_at(rec.t_s, std::max(s.t0, s.t1 - 3.0));
    json j;
    j["t_start_s"] = s.t0;
    j["t_end_s"] = s.t1;
    j[value_name] = s.value;
    j["mean_pulse_width_us"] = mean(rec.pulse_width_us, a, b);
    j["mean_cadence_rpm"] = mean(rec.cadence_rpm, a, b);
    double e = 0.0;
    std::size_t n = 0;
    for (std::size_t k = tail; k < b; ++k, ++n) e += rec.reference_rpm[k] - smooth[k];
    j["steady_state_error_rpm"] = n ? e / static_cast<double>(n) : kNaN;
    out.push_back(j);
  }
  return out;
}

double largest_abs(const json& table, const char* key) {
  double m = 0.0;
  for (const json& s : table) {
    const double v = s[key].is_number() ? s[key].get<double>() : kNaN;
    if (std::isfinite(v)) m = std::max(m, std::abs(v));
  }
  return m;
}

}  // namespace

std::vector<double> smoothed_cadence(const TestRecord& rec, double cadence_rpm, double Ts_s) {
  int n = static_cast<int>(std::lround(60.0 / std::max(cadence_rpm, 10.0) / Ts_s));
  if (n % 2 == 0) ++n;
  return remove_crank_ripple(rec.angle_rad, rec.cadence_rpm, std::max(n, 1), 2);
}

json loop_summary(const TestRecord& rec) {
  json j;
  j["completed"] = rec.loop.completed();
  j["stop_reason"] = std::string(runtime::to_string(rec.loop.stop_reason));
  j["stop_time_s"] = rec.loop.stop_time_s;
  json events = json::array();
  for (const runtime::StopEvent& e : rec.loop.stop_events) {
    events.push_back({{"t_s", e.t_s}, {"reason", std::string(runtime::to_string(e.reason))}, {"value", e.value}});
  }
  j["stop_events"] = events;
  j["pulse_width_clamps"] = rec.loop.clamp_count;
  j["ticks"] = rec.loop.ticks;
  j["duration_s"] = rec.loop.duration_s;
  return j;
}

json evaluate_tracking(const TestRecord& ct, const IsotonicConfig& config) {
  const double Ts = config.Ts_s();
  const std::vector<double> smooth = smoothed_cadence(ct, config.ct.reference_rpm.initial(), Ts);
  const std::size_t start = index_at(ct.t_s, kStartupSkip_s), end = usable_end(ct);
  json j = loop_summary(ct);
  json rise = json::array();
  std::vector<double> rises;
  const auto& steps = config.ct.reference_rpm.steps();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].t_s >= config.ct.duration_s) break;
    // from the level the cadence actually had before the step (mean over the last second)
    const double y0 = mean(smooth, index_at(ct.t_s, steps[i].t_s - 1.0), index_at(ct.t_s, steps[i].t_s));
    const double t_end = i + 1 < steps.size() ? std::min(steps[i + 1].t_s, config.ct.duration_s) : config.ct.duration_s;
    const double tr = rise_time_10_90(std::span<const double>(ct.t_s.data(), end), std::span<const double>(smooth.data(), end),
                                      steps[i].t_s, y0, steps[i].value, t_end);
    const double r_before = i == 0 ? config.ct.reference_rpm.initial() : steps[i - 1].value;
    rise.push_back({{"t_s", steps[i].t_s}, {"from_reference_rpm", r_before}, {"from_cadence_rpm", y0},
                    {"to_rpm", steps[i].value}, {"rise_time_s", tr}});
    if (std::isfinite(tr)) rises.push_back(tr);
  }
  j["steps"] = rise;
  j["rise_times_s"] = rises;
  j["rise_time_s"] = rises.empty() ? kNaN : mean(rises, 0, rises.size());
  j["rms_error_rpm"] = rms_difference(ct.reference_rpm, ct.cadence_rpm, start, end);
  j["rms_error_smoothed_rpm"] = rms_difference(ct.reference_rpm, smooth, start, end);
  const json segs = segment_table(ct, segments(config.ct.reference_rpm, config.ct.duration_s), smooth, "reference_rpm");
  j["segments"] = segs;
  j["steady_state_error_rpm"] = largest_abs(segs, "steady_state_error_rpm");
  j["pulse_width_range_us"] = pulse_width_range(ct, start, end);
  // Fatigue: the pulse width needed for the same reference later in the test.
  json fatigue = json::array();
  for (std::size_t a = 0; a < segs.size(); ++a) {
    for (std::size_t b = segs.size(); b-- > a + 1;) {
      if (segs[b]["reference_rpm"] == segs[a]["reference_rpm"]) {
        fatigue.push_back({{"reference_rpm", segs[a]["reference_rpm"]},
                           {"first_mean_pulse_width_us", segs[a]["mean_pulse_width_us"]},
                           {"last_mean_pulse_width_us", segs[b]["mean_pulse_width_us"]},
                           {"rise_us", segs[b]["mean_pulse_width_us"].get<double>() - segs[a]["mean_pulse_width_us"].get<double>()}});
        break;
      }
    }
  }
  j["pulse_width_at_same_reference"] = fatigue;
  return j;
}

json evaluate_rejection(const TestRecord& dr, const IsotonicConfig& config) {
  const double Ts = config.Ts_s();
  const std::vector<double> smooth = smoothed_cadence(dr, config.dr.reference_rpm, Ts);
  const std::size_t start = index_at(dr.t_s, kStartupSkip_s), end = usable_end(dr);
  json j = loop_summary(dr);
  double max_dev = 0.0;
  for (std::size_t k = start; k < end; ++k) max_dev = std::max(max_dev, std::abs(dr.reference_rpm[k] - smooth[k]));
  j["max_deviation_rpm"] = max_dev;
  const std::vector<Segment> segs = segments(config.dr.resistance, config.dr.duration_s);
  json steps = json::array();
  for (std::size_t i = 1; i < segs.size(); ++i) {
    const std::size_t a = index_at(dr.t_s, segs[i].t0), b = std::min(index_at(dr.t_s, segs[i].t1), end);
    double dev = 0.0;
    for (std::size_t k = a; k < b; ++k) {
      if (std::abs(dr.reference_rpm[k] - smooth[k]) > std::abs(dev)) dev = dr.reference_rpm[k] - smooth[k];
    }
    steps.push_back({{"t_s", segs[i].t0}, {"from_resistance", segs[i - 1].value}, {"to_resistance", segs[i].value},
                     {"max_deviation_rpm", std::abs(dev)}, {"signed_deviation_rpm", dev}});
  }
  j["steps"] = steps;
  j["rms_error_rpm"] = rms_difference(dr.reference_rpm, dr.cadence_rpm, start, end);
  j["rms_error_smoothed_rpm"] = rms_difference(dr.reference_rpm, smooth, start, end);
  const json table = segment_table(dr, segs, smooth, "resistance_factor");
  j["segments"] = table;
  j["steady_state_error_rpm"] = largest_abs(table, "steady_state_error_rpm");
  j["pulse_width_range_us"] = pulse_width_range(dr, start, end);
  // Fatigue: the pulse width at nominal resistance at the start and at the end of the test.
  double first = kNaN, last = kNaN;
  for (const json& s : table) {
    if (s["resistance_factor"].get<double>() == config.dr.resistance.initial()) {
      if (std::isnan(first)) first = s["mean_pulse_width_us"].get<double>();
      last = s["mean_pulse_width_us"].get<double>();
    }
  }
  j["pulse_width_at_initial_resistance"] = {{"first_us", first}, {"last_us", last}, {"rise_us", last - first}};
  return j;
}

json evaluate_ripple(const TestRecord& dr, const IsotonicConfig& config) {
  const double t0 = 5.0;
  double t1 = config.dr.duration_s;
  for (const runtime::Step& s : config.dr.resistance.steps()) {
    if (s.t_s > t0 + 4.0) {
      t1 = s.t_s;
      break;
    }
  }
  const std::size_t a = index_at(dr.t_s, t0), b = std::min(index_at(dr.t_s, t1), usable_end(dr));
  json j;
  j["window_s"] = {t0, t1};
  if (b < a + 8) {
    j["cadence_rpm"] = kNaN;
    j["pulse_width_us"] = kNaN;
    return j;
  }
  j["cadence_rpm"] = crank_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.cadence_rpm, a, b, 1);
  j["pulse_width_us"] = crank_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.pulse_width_us, a, b, 1);
  j["second_harmonic"] = {
      {"cadence_rpm", crank_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.cadence_rpm, a, b, 2)},
      {"pulse_width_us", crank_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.pulse_width_us, a, b, 2)}};
  return j;
}

}  // namespace fesctl::sessions
