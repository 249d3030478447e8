#include "fesctl/sessions/isotonic/isotonic_identification.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/delay.hpp"
#include "fesctl/ident/order_selection.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/validation.hpp"
#include "fesctl/model/signal_metrics.hpp"

namespace fesctl::sessions {

nlohmann::json IdentificationResult::to_json() const {
  nlohmann::json model;
  model["nk"] = nk;
  model["nk_method"] = nk_method;
  model["dc_gain"] = dc_gain_rpm_per_us;
  model["dc_gain_unit"] = "rpm/us";
  model["time_constant_s"] = time_constant_s;
  model["rise_time_s"] = rise_time_s;
  model["B"] = plant.B().coeffs();
  model["F"] = plant.A().coeffs();
  model["den_degree"] = candidates[chosen].den_degree;
  model["delay_correlation"] = delay_correlation;
  model["delay_bound"] = delay_bound;
  nlohmann::json cands = nlohmann::json::array();
  for (const CandidateModel& c : candidates) {
    cands.push_back({{"den_degree", c.den_degree},
                     {"B", c.B},
                     {"F", c.F},
                     {"fit_validation_percent", c.fit_validation_percent},
                     {"fit_estimation_percent", c.fit_estimation_percent},
                     {"converged", c.converged},
                     {"termination", ident::to_string(c.termination)}});
  }
  model["candidates"] = cands;
  model["acceptance"] = acceptance.to_json();
  return model;
}

std::vector<double> prbs_pulse_widths_us(const IsotonicConfig& config) {
  ident::PrbsOptions po;
  po.samples = static_cast<int>(std::lround(config.prbs.duration_s / config.Ts_s())) + 1;
  po.hold_samples = config.prbs.bit_samples;
  po.mean = config.prbs.mean_us;
  po.amplitude = config.prbs.amplitude_us;
  po.period_samples = ((1 << config.prbs.register_bits) - 1) * config.prbs.bit_samples;
  po.seed = static_cast<std::uint32_t>(config.seed % ((1u << config.prbs.register_bits) - 1u)) + 1u;
  return ident::prbs(po);
}

IdentificationResult identify_cadence_model(const TrialRecord& prbs, const IsotonicConfig& config) {
  const double Ts = config.Ts_s();
  if (!prbs.loop.completed()) {
    throw std::runtime_error(fmt::format("Test PRBS did not complete (stopped: {} at {:.2f} s)",
                                         runtime::to_string(prbs.loop.stop_reason), prbs.loop.stop_time_s));
  }
  const std::size_t first = model::index_at(prbs.t_s, config.prbs.trim_start_s);
  // the last tick is the end-of-test stop (pulse width 0): leave it out
  const std::size_t last = prbs.t_s.size() - 1;
  if (last <= first + 100) throw std::runtime_error("Test PRBS is too short to identify a model");
  IdentificationResult r;
  r.t_s.assign(prbs.t_s.begin() + first, prbs.t_s.begin() + last);
  r.u_us.assign(prbs.pulse_width_us.begin() + first, prbs.pulse_width_us.begin() + last);
  r.y_rpm.assign(prbs.cadence_rpm.begin() + first, prbs.cadence_rpm.begin() + last);

  const ident::Dataset raw(r.u_us, r.y_rpm, Ts, {"pulse_width", "us"}, {"cadence", "rpm"});
  const ident::DetrendedDataset d = ident::detrend(raw, ident::Detrend::linear);

  const auto [estimation, validation] = d.data.split(0.3);
  ident::DelayOptions delay_opt;
  delay_opt.max_delay = config.identification.max_delay;
  // Correlation first (seed 000 §4.1). It is taken unless the first significant lag is the
  // last one searched (a crossing at the end of the range is chance: the plant's impulse
  // response would have shown earlier). Otherwise the delay whose first-order output-error model fits the
  // validation data best (comparison of loss functions over the delay, Ljung §16.4).
  std::string why_not;
  try {
    const ident::DelayEstimate delay = ident::estimate_delay(d.data, delay_opt);
    r.delay_correlation = delay.correlation;
    r.delay_bound = delay.bound;
    const double strength = std::abs(delay.correlation.at(static_cast<std::size_t>(delay.nk))) / delay.bound;
    if (delay.nk < delay_opt.max_delay) {
      r.nk = delay.nk;
      r.nk_method = "correlation";
    } else {
      why_not = fmt::format("lag {} has |r| = {:.2f} x the bound", delay.nk, strength);
    }
  } catch (const std::invalid_argument& e) {
    why_not = e.what();
  }
  if (r.nk_method.empty()) {
    r.nk_method = "validation fit (correlation inconclusive: " + why_not + ")";
    ident::OrderSearch delays;
    delays.structure = ident::ModelStructure::oe;
    for (int nk = 1; nk <= config.identification.max_delay; ++nk) {
      ident::ModelOrders o;
      o.nf = 1;
      o.nb = config.identification.num_coeffs - 1;
      o.nk = nk;
      delays.candidates.push_back(o);
    }
    delays.parsimony_percent = 0.0;
    const ident::OrderComparison by_fit = ident::compare_orders(estimation, validation, delays);
    r.nk = by_fit.ranked.front().orders.nk;
  }

  ident::OrderSearch search;
  search.structure = ident::ModelStructure::oe;
  // "all describe the system well enough, so the simplest was used" (seed 000 §4.1): a
  // higher order has to improve the validation fit by more than 2 points to be chosen.
  search.parsimony_percent = 2.0;
  for (int na = 1; na <= config.identification.max_den_order; ++na) {
    ident::ModelOrders o;
    o.nf = na;
    o.nb = config.identification.num_coeffs - 1;
    o.nk = r.nk;
    search.candidates.push_back(o);
  }
  const ident::OrderComparison cmp = ident::compare_orders(estimation, validation, search);

  const std::size_t N = d.data.size();
  for (int na = 1; na <= config.identification.max_den_order; ++na) {
    const auto it = std::find_if(cmp.ranked.begin(), cmp.ranked.end(),
                                 [&](const ident::RankedCandidate& c) { return c.orders.nf == na; });
    if (it == cmp.ranked.end()) continue;
    CandidateModel c;
    c.den_degree = na;
    c.nb = it->orders.nb;
    c.nk = it->orders.nk;
    c.B = it->estimate.model.B.coefficient_vector();
    c.F = it->estimate.model.F.coefficient_vector();
    c.fit_validation_percent = it->validation.fit_percent;
    c.fit_estimation_percent = it->estimate.fit_percent;
    c.converged = it->estimate.converged;
    c.termination = it->estimate.termination;
    c.termination_detail = it->estimate.termination_detail;
    // Bild 9: the deterministic model response to the whole record, trend restored
    const std::vector<double> x = it->estimate.model.simulate(d.data.u());
    c.response.resize(N);
    for (std::size_t k = 0; k < N; ++k) c.response[k] = x[k] + d.output_trend.at(static_cast<double>(k));
    r.candidates.push_back(std::move(c));
  }
  if (r.candidates.empty()) throw std::runtime_error("no candidate model could be estimated");
  const int best_na = cmp.ranked.front().orders.nf;
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    if (r.candidates[i].den_degree == best_na) r.chosen = i;
  }
  const CandidateModel& m = r.candidates[r.chosen];
  r.acceptance =
      judge_model(m.converged, m.termination, m.termination_detail, m.fit_validation_percent,
                  "validation data (the last 30 % of Test PRBS)", config.identification.min_fit_percent,
                  fmt::format("the identified model (deg F = {}, nk = {})", m.den_degree, m.nk));
  r.plant = model::TransferFunction(poly::Polynomial(m.B), poly::Polynomial(m.F), m.nk, Ts);
  if (!r.plant.is_stable()) {
    throw std::runtime_error(fmt::format("the identified model (deg F = {}) is unstable", m.den_degree));
  }
  r.dc_gain_rpm_per_us = r.plant.dc_gain();
  double slowest = 0.0;
  for (const poly::Complex& p : r.plant.poles()) slowest = std::max(slowest, std::abs(p));
  r.time_constant_s = slowest > 0.0 ? -Ts / std::log(slowest) : 0.0;
  const int n_step = static_cast<int>(std::min(20000.0, std::max(200.0, 12.0 * r.time_constant_s / Ts)));
  const std::vector<double> step = r.plant.step_response(n_step);
  std::vector<double> t(step.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) * Ts;
  r.rise_time_s = model::rise_time_10_90(t, step, 0.0, 0.0, r.dc_gain_rpm_per_us, t.back());
  return r;
}

}  // namespace fesctl::sessions
