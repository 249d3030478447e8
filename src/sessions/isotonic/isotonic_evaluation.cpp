#include "fesctl/sessions/isotonic/isotonic_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fesctl/model/signal_metrics.hpp"

namespace fesctl::sessions {

namespace {

using nlohmann::json;
using model::index_at;
using model::rms_difference;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The usable samples: from the start-up skip to the last tick before the stop.
std::size_t usable_end(const TrialRecord& rec) {
  return rec.t_s.empty() ? 0 : rec.t_s.size() - 1;  // the final tick is the stop (w = 0)
}

double mean(std::span<const double> x, std::size_t a, std::size_t b) {
  b = std::min(b, x.size());
  if (b <= a) return kNaN;
  double s = 0.0;
  for (std::size_t k = a; k < b; ++k) s += x[k];
  return s / static_cast<double>(b - a);
}

std::pair<double, double> pulse_width_range(const TrialRecord& rec, std::size_t a, std::size_t b) {
  if (b <= a) return {kNaN, kNaN};
  const auto [lo, hi] = std::minmax_element(rec.pulse_width_us.begin() + a, rec.pulse_width_us.begin() + b);
  return {*lo, *hi};
}

/// Segments [t_i, t_{i+1}) of a piecewise-constant schedule, clipped to the trial.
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

std::vector<SegmentStatistics> segment_table(const TrialRecord& rec, const std::vector<Segment>& segs,
                                             const std::vector<double>& smooth) {
  std::vector<SegmentStatistics> out;
  const std::size_t end = usable_end(rec);
  for (const Segment& s : segs) {
    const std::size_t a = index_at(rec.t_s, s.t0), b = std::min(index_at(rec.t_s, s.t1), end);
    const std::size_t tail = index_at(rec.t_s, std::max(s.t0, s.t1 - 3.0));
    SegmentStatistics st;
    st.t_start_s = s.t0;
    st.t_end_s = s.t1;
    st.value = s.value;
    st.mean_pulse_width_us = mean(rec.pulse_width_us, a, b);
    st.mean_cadence_rpm = mean(rec.cadence_rpm, a, b);
    double e = 0.0;
    std::size_t n = 0;
    for (std::size_t k = tail; k < b; ++k, ++n) e += rec.reference_rpm[k] - smooth[k];
    st.steady_state_error_rpm = n ? e / static_cast<double>(n) : kNaN;
    out.push_back(st);
  }
  return out;
}

double largest_steady_state_error(const std::vector<SegmentStatistics>& table) {
  double m = 0.0;
  for (const SegmentStatistics& s : table) {
    if (std::isfinite(s.steady_state_error_rpm)) m = std::max(m, std::abs(s.steady_state_error_rpm));
  }
  return m;
}

json segments_json(const std::vector<SegmentStatistics>& table, const char* value_name) {
  json out = json::array();
  for (const SegmentStatistics& s : table) out.push_back(s.to_json(value_name));
  return out;
}

}  // namespace

void TrialOutcome::add_to(json& j) const {
  j["completed"] = completed;
  j["stop_reason"] = stop_reason;
  j["stop_time_s"] = stop_time_s;
  json events = json::array();
  for (const Event& e : stop_events) {
    json event = {{"t_s", e.t_s}, {"reason", e.reason}, {"value", e.value}};
    if (!e.detail.empty()) event["detail"] = e.detail;
    events.push_back(event);
  }
  j["stop_events"] = events;
  j["pulse_width_clamps"] = pulse_width_clamps;
  j["ticks"] = ticks;
  j["duration_s"] = duration_s;
}

json TrialOutcome::to_json() const {
  json j;
  add_to(j);
  return j;
}

TrialOutcome trial_outcome(const TrialRecord& rec) {
  TrialOutcome o;
  o.completed = rec.loop.completed();
  o.stop_reason = std::string(runtime::to_string(rec.loop.stop_reason));
  o.stop_time_s = rec.loop.stop_time_s;
  for (const runtime::StopEvent& e : rec.loop.stop_events) {
    o.stop_events.push_back(
        {e.t_s, std::string(runtime::to_string(e.reason)), e.value, std::string(e.detail())});
  }
  o.pulse_width_clamps = rec.loop.clamp_count;
  o.ticks = rec.loop.ticks;
  o.duration_s = rec.loop.duration_s;
  return o;
}

json SegmentStatistics::to_json(const char* value_name) const {
  json j;
  j["t_start_s"] = t_start_s;
  j["t_end_s"] = t_end_s;
  j[value_name] = value;
  j["mean_pulse_width_us"] = mean_pulse_width_us;
  j["mean_cadence_rpm"] = mean_cadence_rpm;
  j["steady_state_error_rpm"] = steady_state_error_rpm;
  return j;
}

json TrackingEvaluation::to_json() const {
  json j;
  outcome.add_to(j);
  json rise = json::array();
  for (const StepRise& s : steps) {
    rise.push_back({{"t_s", s.t_s}, {"from_reference_rpm", s.from_reference_rpm}, {"from_cadence_rpm", s.from_cadence_rpm},
                    {"to_rpm", s.to_rpm}, {"rise_time_s", s.rise_time_s}});
  }
  j["steps"] = rise;
  j["rise_times_s"] = rise_times_s;
  j["rise_time_s"] = rise_time_s;
  j["rms_error_rpm"] = rms_error_rpm;
  j["rms_error_smoothed_rpm"] = rms_error_smoothed_rpm;
  j["segments"] = segments_json(segments, "reference_rpm");
  j["steady_state_error_rpm"] = steady_state_error_rpm;
  j["pulse_width_range_us"] = json::array({pulse_width_range_us.first, pulse_width_range_us.second});
  json fatigue = json::array();
  for (const SameReference& f : pulse_width_at_same_reference) {
    fatigue.push_back({{"reference_rpm", f.reference_rpm},
                       {"first_mean_pulse_width_us", f.first_mean_pulse_width_us},
                       {"last_mean_pulse_width_us", f.last_mean_pulse_width_us},
                       {"rise_us", f.rise_us}});
  }
  j["pulse_width_at_same_reference"] = fatigue;
  return j;
}

json RejectionEvaluation::to_json() const {
  json j;
  outcome.add_to(j);
  j["max_deviation_rpm"] = max_deviation_rpm;
  json st = json::array();
  for (const StepDeviation& s : steps) {
    st.push_back({{"t_s", s.t_s}, {"from_resistance", s.from_resistance}, {"to_resistance", s.to_resistance},
                  {"max_deviation_rpm", s.max_deviation_rpm}, {"signed_deviation_rpm", s.signed_deviation_rpm}});
  }
  j["steps"] = st;
  j["rms_error_rpm"] = rms_error_rpm;
  j["rms_error_smoothed_rpm"] = rms_error_smoothed_rpm;
  j["segments"] = segments_json(segments, "resistance_factor");
  j["steady_state_error_rpm"] = steady_state_error_rpm;
  j["pulse_width_range_us"] = json::array({pulse_width_range_us.first, pulse_width_range_us.second});
  j["pulse_width_at_initial_resistance"] = {
      {"first_us", first_pulse_width_at_initial_resistance_us},
      {"last_us", last_pulse_width_at_initial_resistance_us},
      {"rise_us", last_pulse_width_at_initial_resistance_us - first_pulse_width_at_initial_resistance_us}};
  return j;
}

json RippleEvaluation::to_json() const {
  json j;
  j["window_s"] = {window_s.first, window_s.second};
  j["cadence_rpm"] = cadence_rpm;
  j["pulse_width_us"] = pulse_width_us;
  if (second_harmonic) {
    j["second_harmonic"] = {{"cadence_rpm", second_harmonic->cadence_rpm},
                            {"pulse_width_us", second_harmonic->pulse_width_us}};
  }
  return j;
}

std::vector<double> smoothed_cadence(const TrialRecord& rec, double cadence_rpm, double Ts_s) {
  int n = static_cast<int>(std::lround(60.0 / std::max(cadence_rpm, 10.0) / Ts_s));
  if (n % 2 == 0) ++n;
  return model::remove_angle_harmonics(rec.angle_rad, rec.cadence_rpm, std::max(n, 1), 2);
}

TrackingEvaluation evaluate_tracking(const TrialRecord& ct, const IsotonicConfig& config) {
  const double Ts = config.Ts_s();
  const std::vector<double> smooth = smoothed_cadence(ct, config.ct.reference_rpm.initial(), Ts);
  const std::size_t start = index_at(ct.t_s, kStartupSkip_s), end = usable_end(ct);
  TrackingEvaluation ev;
  ev.outcome = trial_outcome(ct);
  const auto& steps = config.ct.reference_rpm.steps();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].t_s >= config.ct.duration_s) break;
    // from the level the cadence actually had before the step (mean over the last second)
    const double y0 = mean(smooth, index_at(ct.t_s, steps[i].t_s - 1.0), index_at(ct.t_s, steps[i].t_s));
    const double t_end = i + 1 < steps.size() ? std::min(steps[i + 1].t_s, config.ct.duration_s) : config.ct.duration_s;
    const double tr = model::rise_time_10_90(std::span<const double>(ct.t_s.data(), end),
                                             std::span<const double>(smooth.data(), end), steps[i].t_s, y0, steps[i].value,
                                             t_end);
    const double r_before = i == 0 ? config.ct.reference_rpm.initial() : steps[i - 1].value;
    ev.steps.push_back({steps[i].t_s, r_before, y0, steps[i].value, tr});
    if (std::isfinite(tr)) ev.rise_times_s.push_back(tr);
  }
  ev.rise_time_s = ev.rise_times_s.empty() ? kNaN : mean(ev.rise_times_s, 0, ev.rise_times_s.size());
  ev.rms_error_rpm = rms_difference(ct.reference_rpm, ct.cadence_rpm, start, end);
  ev.rms_error_smoothed_rpm = rms_difference(ct.reference_rpm, smooth, start, end);
  ev.segments = segment_table(ct, segments(config.ct.reference_rpm, config.ct.duration_s), smooth);
  ev.steady_state_error_rpm = largest_steady_state_error(ev.segments);
  ev.pulse_width_range_us = pulse_width_range(ct, start, end);
  // Fatigue: the pulse width needed for the same reference later in the trial.
  const std::vector<SegmentStatistics>& segs = ev.segments;
  for (std::size_t a = 0; a < segs.size(); ++a) {
    for (std::size_t b = segs.size(); b-- > a + 1;) {
      if (segs[b].value == segs[a].value) {
        ev.pulse_width_at_same_reference.push_back({segs[a].value, segs[a].mean_pulse_width_us, segs[b].mean_pulse_width_us,
                                                    segs[b].mean_pulse_width_us - segs[a].mean_pulse_width_us});
        break;
      }
    }
  }
  return ev;
}

RejectionEvaluation evaluate_rejection(const TrialRecord& dr, const IsotonicConfig& config) {
  const double Ts = config.Ts_s();
  const std::vector<double> smooth = smoothed_cadence(dr, config.dr.reference_rpm, Ts);
  const std::size_t start = index_at(dr.t_s, kStartupSkip_s), end = usable_end(dr);
  RejectionEvaluation ev;
  ev.outcome = trial_outcome(dr);
  double max_dev = 0.0;
  for (std::size_t k = start; k < end; ++k) max_dev = std::max(max_dev, std::abs(dr.reference_rpm[k] - smooth[k]));
  ev.max_deviation_rpm = max_dev;
  const std::vector<Segment> segs = segments(config.dr.resistance, config.dr.duration_s);
  for (std::size_t i = 1; i < segs.size(); ++i) {
    const std::size_t a = index_at(dr.t_s, segs[i].t0), b = std::min(index_at(dr.t_s, segs[i].t1), end);
    double dev = 0.0;
    for (std::size_t k = a; k < b; ++k) {
      if (std::abs(dr.reference_rpm[k] - smooth[k]) > std::abs(dev)) dev = dr.reference_rpm[k] - smooth[k];
    }
    ev.steps.push_back({segs[i].t0, segs[i - 1].value, segs[i].value, std::abs(dev), dev});
  }
  ev.rms_error_rpm = rms_difference(dr.reference_rpm, dr.cadence_rpm, start, end);
  ev.rms_error_smoothed_rpm = rms_difference(dr.reference_rpm, smooth, start, end);
  ev.segments = segment_table(dr, segs, smooth);
  ev.steady_state_error_rpm = largest_steady_state_error(ev.segments);
  ev.pulse_width_range_us = pulse_width_range(dr, start, end);
  // Fatigue: the pulse width at nominal resistance at the start and at the end of the trial.
  double first = kNaN, last = kNaN;
  for (const SegmentStatistics& s : ev.segments) {
    if (s.value == config.dr.resistance.initial()) {
      if (std::isnan(first)) first = s.mean_pulse_width_us;
      last = s.mean_pulse_width_us;
    }
  }
  ev.first_pulse_width_at_initial_resistance_us = first;
  ev.last_pulse_width_at_initial_resistance_us = last;
  return ev;
}

RippleEvaluation evaluate_ripple(const TrialRecord& dr, const IsotonicConfig& config) {
  const double t0 = 5.0;
  double t1 = config.dr.duration_s;
  for (const runtime::Step& s : config.dr.resistance.steps()) {
    if (s.t_s > t0 + 4.0) {
      t1 = s.t_s;
      break;
    }
  }
  const std::size_t a = index_at(dr.t_s, t0), b = std::min(index_at(dr.t_s, t1), usable_end(dr));
  RippleEvaluation ev;
  ev.window_s = {t0, t1};
  if (b < a + 8) {
    ev.cadence_rpm = kNaN;
    ev.pulse_width_us = kNaN;
    return ev;
  }
  ev.cadence_rpm = model::angle_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.cadence_rpm, a, b, 1);
  ev.pulse_width_us = model::angle_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.pulse_width_us, a, b, 1);
  ev.second_harmonic = RippleEvaluation::Harmonic{
      model::angle_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.cadence_rpm, a, b, 2),
      model::angle_harmonic_amplitude(dr.t_s, dr.angle_rad, dr.pulse_width_us, a, b, 2)};
  return ev;
}

}  // namespace fesctl::sessions
