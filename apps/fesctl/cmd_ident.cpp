// fesctl prbs ...      PRBS test-signal design (Schauer thesis §5.7.2) written as CSV.
// fesctl identify ...  ARX / ARMAX / OE / BJ identification of a recorded test (docs/ident.md).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/ident/dataset_csv.hpp"
#include "fesctl/ident/dataset_mat.hpp"
#include "fesctl/ident/delay.hpp"
#include "fesctl/ident/identify.hpp"
#include "fesctl/ident/order_selection.hpp"
#include "fesctl/ident/pem.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/validation.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

using namespace fesctl;
using fesctl::app::add_number;
using fesctl::app::json_document;
using nlohmann::json;

const char* const kOrderHelp =
    "Orders are polynomial DEGREES as in Schauer thesis (2.2)-(2.3): na = deg A, nb = deg B (nb = 0 is the "
    "single coefficient b0), likewise nc, nd, nf; MATLAB counts coefficients instead (MATLAB nb = our nb + 1, "
    "nk is the same). Model: A y = q^-nk B/F u + C/D e.";

using fesctl::app::kMaxSamples;
/// Signal levels: beyond this, mean +- amplitude is no pulse width, current or torque.
constexpr double kMaxLevel = 1e9;
/// Polynomial degrees of an identified model: beyond 30 the estimate is noise, and a
/// degree of thousands would only make the optimiser run for minutes.
constexpr fesctl::app::NumberBounds kDegree{.min = 0, .max = 30};
/// Delays and prediction horizons in samples.
constexpr double kMaxDelay = 1000;

// ---------------------------------------------------------------------------------- prbs
struct PrbsArgs {
  ident::PrbsOptions options;
  double Ts_s = 0.05;
  std::string out;
  std::string name = "u";
  std::string unit;
  std::optional<double> bandwidth_rad_s;  ///< absent: no bandwidth check
  std::optional<int> period_samples;      ///< absent: one period of --samples
  bool json = false;
};

void run_prbs(const PrbsArgs& a) {
  if (!(a.Ts_s > 0.0) || !std::isfinite(a.Ts_s)) {
    throw std::invalid_argument(fmt::format("--Ts-s must be a positive number of seconds, got {}", a.Ts_s));
  }
  ident::PrbsOptions options = a.options;
  options.period_samples = a.period_samples.value_or(0);
  const std::vector<double> u = ident::prbs(options);
  fesctl::app::require_finite_samples(u, "prbs: the levels mean +- amplitude");
  std::ofstream f(a.out, std::ios::trunc);
  if (!f) throw std::invalid_argument(fmt::format("--out: cannot write '{}'", a.out));
  f << "t_s," << (a.unit.empty() ? a.name : fmt::format("{} [{}]", a.name, a.unit)) << "\n";
  for (std::size_t k = 0; k < u.size(); ++k) f << fmt::format("{},{}\n", static_cast<double>(k) * a.Ts_s, u[k]);
  f.close();  // a full disk shows when the buffer is written out
  if (!f) throw std::runtime_error(fmt::format("--out: writing '{}' failed", a.out));
  const ident::SpectrumCheck s =
      ident::check_spectrum(u, a.Ts_s, a.options.hold_samples, a.bandwidth_rad_s.value_or(0.0),
                            std::min<int>(512, static_cast<int>(u.size())));
  const int period = a.period_samples.value_or(a.options.samples);
  if (a.json) {
    json j = json_document("prbs", {{"file", a.out},
           {"samples", u.size()},
           {"Ts_s", a.Ts_s},
           {"hold_samples", a.options.hold_samples},
           {"period_samples", period},
           {"levels", {a.options.mean - a.options.amplitude, a.options.mean + a.options.amplitude}},
           {"bandwidth_3dB_rad_s", s.theoretical_bandwidth_rad_s},
           {"measured_bandwidth_rad_s", s.measured_bandwidth_rad_s}});
    if (a.bandwidth_rad_s) j["covers_required_bandwidth"] = s.passed;
    fesctl::app::print_json(j);
    return;
  }
  std::cout << fmt::format("wrote {} samples to {} (Ts = {} s, levels {} / {}, hold {} samples, period {})\n",
                           u.size(), a.out, a.Ts_s, a.options.mean - a.options.amplitude,
                           a.options.mean + a.options.amplitude, a.options.hold_samples, period);
  std::cout << fmt::format("excited band: -3 dB at {:.3g} rad/s (sinc^2 law), measured {:.3g} rad/s\n",
                           s.theoretical_bandwidth_rad_s, s.measured_bandwidth_rad_s);
  if (a.bandwidth_rad_s) {
    std::cout << fmt::format("required bandwidth {:.3g} rad/s: {}\n", *a.bandwidth_rad_s,
                             s.passed ? "covered" : "NOT covered (shorten --hold-samples)");
  }
}

// ------------------------------------------------------------------------------ identify
struct IdentifyArgs {
  std::string file;
  std::string input = "u";
  std::string output = "y";
  std::string time = "t_s";
  std::optional<double> Ts_s;
  std::string structure = "arx";
  int na = 1, nb = 0, nc = 1, nd = 1, nf = 1;
  CLI::Option* opt_na = nullptr;
  CLI::Option* opt_nc = nullptr;
  CLI::Option* opt_nd = nullptr;
  CLI::Option* opt_nf = nullptr;
  std::string nk = "auto";
  int max_delay = 20;
  std::string detrend = "mean";
  double cut_s = 0.0;
  double validate = 0.0;
  int horizon = 10;
  std::string fixed_D;
  bool compare = false;
  int max_order = 3;
  int max_nb = 2;
  bool json = false;
};

ident::Dataset load(const IdentifyArgs& a) {
  const bool mat = a.file.size() > 4 && a.file.substr(a.file.size() - 4) == ".mat";
  if (mat) {
    ident::MatVariables v;
    v.input = a.input;
    v.output = a.output;
    v.Ts_s = a.Ts_s;
    return ident::read_mat(a.file, v);
  }
  ident::CsvColumns c;
  c.input = a.input;
  c.output = a.output;
  c.time = a.time;
  c.Ts_s = a.Ts_s;
  return ident::read_csv(a.file, c);
}

ident::ModelOrders orders_for(const IdentifyArgs& a, ident::ModelStructure s, int nk, int fixed_D_degree) {
  // Options not given on the command line default per structure (first-order plant).
  ident::ModelOrders o;
  o.nb = a.nb;
  o.nk = nk;
  using S = ident::ModelStructure;
  o.na = (s == S::arx || s == S::armax) ? a.na : 0;
  o.nc = (s == S::armax || s == S::bj) ? a.nc : 0;
  o.nf = (s == S::oe || s == S::bj) ? a.nf : 0;
  o.nd = s == S::bj ? (fixed_D_degree >= 0 ? fixed_D_degree : a.nd) : 0;
  auto reject = [&](CLI::Option* opt, const char* name) {
    if (opt->count() > 0) {
      throw std::invalid_argument(fmt::format("--{} does not apply to structure {}", name, ident::to_string(s)));
    }
  };
  if (o.na == 0 && s != S::arx && s != S::armax) reject(a.opt_na, "na");
  if (s == S::arx || s == S::oe) reject(a.opt_nc, "nc");
  if (s != S::oe && s != S::bj) reject(a.opt_nf, "nf");
  if (s != S::bj) reject(a.opt_nd, "nd");
  return o;
}

json poly_json(const poly::Polynomial& p) { return p.coeffs(); }
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json test_json(const ident::CorrelationTest& t) {
  return {{"statistic", t.statistic},   {"degrees_of_freedom", t.degrees_of_freedom},
          {"p_value", t.p_value},       {"passed", t.passed},
          {"bound", t.bound},           {"lags_outside_bound", t.lags_outside},
          {"lags", t.lags},             {"correlation", t.correlation}};
}

std::string poly_text(const char* name, const std::vector<double>& c, const std::vector<double>& sd) {
  std::string s = fmt::format("  {} =", name);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double d = i < sd.size() ? sd[i] : 0.0;
    s += d > 0.0 ? fmt::format("  {:.6g} (+-{:.2g})", c[i], d) : fmt::format("  {:.6g}", c[i]);
  }
  return s + "\n";
}

void run_identify(const IdentifyArgs& a) {
  const ident::ModelStructure structure = ident::parse_structure(a.structure);
  const ident::Detrend detrend_mode = ident::parse_detrend(a.detrend);
  if (!(a.validate >= 0.0 && a.validate < 1.0)) {
    throw std::invalid_argument(fmt::format("--validate must be a fraction in [0, 1), got {}", a.validate));
  }
  ident::PemOptions pem;
  int fixed_degree = -1;
  if (!a.fixed_D.empty()) {
    if (structure != ident::ModelStructure::bj && structure != ident::ModelStructure::armax) {
      throw std::invalid_argument(fmt::format("--fixed-D needs --structure bj (or armax), not {}", a.structure));
    }
    pem.fixed_D = poly::Polynomial::parse(a.fixed_D);
    fixed_degree = pem.fixed_D->trimmed().degree();
  }
  const ident::Dataset data = load(a);
  ident::IdentifyOptions opt;
  opt.structure = structure;
  opt.detrend = detrend_mode;
  opt.transient_s = a.cut_s;
  opt.validation_fraction = a.validate;
  opt.pem = pem;
  opt.validation.prediction_horizon = a.horizon;
  opt.delay.max_delay = a.max_delay;
  int nk = 0;
  if (a.nk == "auto") {
    opt.auto_delay = true;
  } else {
    std::size_t used = 0;
    try {
      nk = std::stoi(a.nk, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != a.nk.size() || nk < 0) {
      throw std::invalid_argument(fmt::format("--nk must be a delay in samples >= 0 or 'auto', got '{}'", a.nk));
    }
  }
  opt.orders = orders_for(a, structure, nk, fixed_degree);

  if (a.compare) {
    const ident::OrderIdentification oi = ident::identify_orders(
        data, opt, ident::order_grid(structure, opt.orders, a.max_order, a.max_nb));
    const ident::OrderComparison& c = oi.comparison;
    const double validate_fraction = oi.validation_fraction;
    nk = oi.nk;
    if (a.json) {
      json rows = json::array();
      for (std::size_t i = 0; i < c.ranked.size(); ++i) {
        const auto& r = c.ranked[i];
        rows.push_back({{"rank", i + 1}, {"na", r.orders.na}, {"nb", r.orders.nb}, {"nc", r.orders.nc},
                        {"nd", r.orders.nd}, {"nf", r.orders.nf}, {"nk", r.orders.nk},
                        {"parameters", r.parameters},
                        {"fit_percent", finite_or_null(r.validation.fit_percent)},
                        {"prediction_fit_percent", finite_or_null(r.validation.prediction_fit_percent)},
                        {"aic", r.aic},
                        {"whiteness_p", r.validation.tests.whiteness.p_value},
                        {"input_correlation_p", r.validation.tests.input_correlation.p_value}});
      }
      fesctl::app::print_json(json_document("identify", {{"structure", ident::to_string(structure)},
                                                         {"nk", nk},
                                                         {"validation_fraction", validate_fraction},
                                                         {"prediction_horizon", a.horizon},
                                                         {"candidates", rows}}));
      return;
    }
    std::cout << fmt::format("{} candidates, nk = {}, fits on the last {:.0f} % of the record "
                             "(simulation / {}-step prediction); rank 1 is recommended\n",
                             ident::to_string(structure), nk, 100.0 * validate_fraction, a.horizon);
    std::cout << "rank  na nb nc nd nf   par  fit %   pred %      AIC    white p  xcorr p\n";
    for (std::size_t i = 0; i < c.ranked.size(); ++i) {
      const auto& r = c.ranked[i];
      std::cout << fmt::format("{:4}  {:2} {:2} {:2} {:2} {:2}  {:4}  {:6.2f}  {:6.2f}  {:9.1f}  {:7.3f}  {:7.3f}\n", i + 1,
                               r.orders.na, r.orders.nb, r.orders.nc, r.orders.nd, r.orders.nf, r.parameters,
                               r.validation.fit_percent, r.validation.prediction_fit_percent, r.aic,
                               r.validation.tests.whiteness.p_value, r.validation.tests.input_correlation.p_value);
    }
    return;
  }

  const ident::Identification result = ident::identify(data, opt);
  const ident::Estimate& e = result.estimate;
  const ident::ValidationReport& rep = result.validation;
  const ident::ModelOrders& orders = result.orders;
  const std::optional<ident::DelayEstimate>& delay = result.delay;
  const bool split = result.validated_on_fresh_data;
  const ident::Dataset& est = result.estimation_data;
  const ident::Dataset& val = result.validation_data;
  nk = orders.nk;
  const ident::PolynomialModel& m = e.model;
  if (a.json) {
    json std_dev{{"A", e.std_dev.A}, {"B", e.std_dev.B}, {"C", e.std_dev.C}, {"D", e.std_dev.D}, {"F", e.std_dev.F}};
    json j = json_document("identify");
    j.update(json{{"structure", ident::to_string(structure)},
           {"orders", {{"na", orders.na}, {"nb", orders.nb}, {"nc", orders.nc}, {"nd", orders.nd}, {"nf", orders.nf}}},
           {"nk", nk},
           {"Ts_s", m.Ts_s},
           {"input", {{"name", data.input().name}, {"unit", data.input().unit}}},
           {"output", {{"name", data.output().name}, {"unit", data.output().unit}}},
           {"A", poly_json(m.A)},
           {"B", poly_json(m.B)},
           {"C", poly_json(m.C)},
           {"D", poly_json(m.D)},
           {"F", poly_json(m.F)},
           {"D_fixed", pem.fixed_D.has_value()},
           {"std", std_dev},
           {"parameters", e.parameter_names},
           {"covariance", [&] {
              json rows = json::array();
              for (Eigen::Index i = 0; i < e.covariance.rows(); ++i) {
                json row = json::array();
                for (Eigen::Index k = 0; k < e.covariance.cols(); ++k) row.push_back(finite_or_null(e.covariance(i, k)));
                rows.push_back(row);
              }
              return rows;
            }()},
           {"noise_variance", m.noise_variance},
           {"fit_percent", finite_or_null(rep.fit_percent)},
           {"prediction_fit_percent", finite_or_null(rep.prediction_fit_percent)},
           {"prediction_horizon", rep.prediction_horizon},
           {"fit_percent_estimation", finite_or_null(e.fit_percent)},
           {"fit_on", split ? "validation" : "estimation"},
           {"samples_estimation", est.size()},
           {"samples_validation", split ? val.size() : 0},
           {"detrend", {{"mode", ident::to_string(detrend_mode)},
                        {"input_offset", result.input_trend.offset},
                        {"input_slope_per_sample", result.input_trend.slope_per_sample},
                        {"output_offset", result.output_trend.offset},
                        {"output_slope_per_sample", result.output_trend.slope_per_sample}}},
           {"optimizer", {{"start", e.start},
                          {"iterations", e.iterations},
                          {"converged", e.converged},
                          {"termination", ident::to_string(e.termination)},
                          {"termination_detail", e.termination_detail},
                          {"loss", e.loss}}},
           {"residual_tests", {{"whiteness", test_json(rep.tests.whiteness)},
                               {"input_correlation", test_json(rep.tests.input_correlation)}}}});
    if (delay) j["delay_correlation"] = {{"correlation", delay->correlation}, {"bound", delay->bound}};
    try {
      j["dc_gain"] = finite_or_null(m.plant().dc_gain());
    } catch (const std::exception&) {
      j["dc_gain"] = nullptr;
    }
    fesctl::app::print_json(j);
    return;
  }
  std::cout << fmt::format("{} model, {} = q^-{} B/(A F) {} + C/(A D) e, Ts = {:g} s ({})\n", ident::to_string(structure),
                           data.output().name, nk, data.input().name, m.Ts_s, orders.to_string());
  if (delay) std::cout << fmt::format("nk = {} from correlation analysis (bound {:.3g})\n", nk, delay->bound);
  std::cout << "coefficients, lowest power of q^-1 first (+- one standard deviation):\n";
  std::cout << poly_text("A", m.A.coefficient_vector(), e.std_dev.A)
            << poly_text("B", m.B.coefficient_vector(), e.std_dev.B);
  if (orders.nc > 0) std::cout << poly_text("C", m.C.coefficient_vector(), e.std_dev.C);
  if (orders.nd > 0)
    std::cout << poly_text(pem.fixed_D ? "D (fixed)" : "D", m.D.coefficient_vector(), e.std_dev.D);
  if (orders.nf > 0) std::cout << poly_text("F", m.F.coefficient_vector(), e.std_dev.F);
  std::cout << fmt::format("noise variance {:.4g}; {} iterations from the {} start\n", m.noise_variance, e.iterations,
                           e.start);
  if (!e.converged) {
    std::cout << fmt::format("NOT CONVERGED ({}): {}\n", ident::to_string(e.termination), e.termination_detail);
  }
  std::cout << fmt::format("fit on {} data: simulation {:.2f} %, {}-step prediction {:.2f} %\n",
                           split ? "validation" : "estimation", rep.fit_percent, rep.prediction_horizon,
                           rep.prediction_fit_percent);
  std::cout << fmt::format("residual whiteness: p = {:.3f} ({}), input cross-correlation: p = {:.3f} ({})\n",
                           rep.tests.whiteness.p_value, rep.tests.whiteness.passed ? "pass" : "FAIL",
                           rep.tests.input_correlation.p_value, rep.tests.input_correlation.passed ? "pass" : "FAIL");
}

const fesctl::app::CommandRegistrar registrar{"ident", [](CLI::App& root) {
  auto pa = std::make_shared<PrbsArgs>();
  CLI::App* prbs = root.add_subcommand(
      "prbs", "Design a pseudo-random binary test signal (Schauer thesis §5.7.2: --samples 2000 --hold 50 "
              "--mean 40 --amplitude 10) and write it as CSV (t_s,<name>)");
  add_number(prbs, "--samples", pa->options.samples, "number of samples", {.min = 2, .max = kMaxSamples})
      ->required();
  add_number(prbs, "--hold-samples,--hold", pa->options.hold_samples,
             "minimum hold time after each transition (samples)", {.min = 1, .max = kMaxSamples})
      ->required();
  add_number(prbs, "--mean", pa->options.mean, "mean level (the signal switches between mean +- amplitude)",
             {.min = -kMaxLevel, .max = kMaxLevel})
      ->required();
  add_number(prbs, "--amplitude", pa->options.amplitude, "amplitude (deviation from the mean)",
             {.min = 0, .max = kMaxLevel, .min_open = true})
      ->required();
  add_number(prbs, "--Ts-s,--Ts", pa->Ts_s, "sample time (s)", fesctl::app::kSampleTimeBounds_s)->required();
  fesctl::app::add_path(prbs, "--out", pa->out, "output CSV file")->required();
  add_number(prbs, "--period-samples,--period", pa->period_samples, "period in samples (default: --samples)",
             {.min = 2, .max = kMaxSamples});
  add_number(prbs, "--seed", pa->options.seed, "shift-register start state (nonzero)",
             {.min = 1, .max = 4294967295.0});
  prbs->add_option("--name", pa->name, "column name of the signal")->capture_default_str();
  prbs->add_option("--unit", pa->unit, "unit written into the header, e.g. us");
  add_number(prbs, "--bandwidth-rad-s,--bandwidth", pa->bandwidth_rad_s,
             "check that the PRBS excites up to this frequency (rad/s)",
             {.min = 0, .max = 1e6, .min_open = true});
  prbs->add_flag("--json", pa->json, "print the summary as JSON");
  prbs->callback([pa] { run_prbs(*pa); });

  auto a = std::make_shared<IdentifyArgs>();
  CLI::App* id = root.add_subcommand(
      "identify", std::string("Identify an ARX, ARMAX, output-error or Box-Jenkins model from a recorded test "
                              "(CSV with a header row, or .mat). ") + kOrderHelp);
  id->add_option("data", a->file, "recorded data: CSV (columns by name) or .mat")->required()->check(CLI::ExistingFile);
  id->add_option("--input", a->input, "input column / variable")->capture_default_str();
  id->add_option("--output", a->output, "output column / variable")->capture_default_str();
  id->add_option("--time", a->time, "time column in seconds (checked to be uniform)")->capture_default_str();
  add_number(id, "--Ts-s,--Ts", a->Ts_s, "sample time (s); needed when the file has no time column",
             fesctl::app::kSampleTimeBounds_s);
  id->add_option("--structure", a->structure, "arx | armax | oe | bj")->capture_default_str();
  a->opt_na = add_number(id, "--na", a->na, "deg A (arx, armax)", kDegree)->capture_default_str();
  add_number(id, "--nb", a->nb, "deg B (0 = single coefficient b0)", kDegree)->capture_default_str();
  a->opt_nc = add_number(id, "--nc", a->nc, "deg C (armax, bj)", kDegree)->capture_default_str();
  a->opt_nd = add_number(id, "--nd", a->nd, "deg D (bj; taken from --fixed-D when given)", kDegree)
                  ->capture_default_str();
  a->opt_nf = add_number(id, "--nf", a->nf, "deg F (oe, bj)", kDegree)->capture_default_str();
  id->add_option("--nk", a->nk, "input delay in samples, or 'auto' (correlation analysis)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) {
            return text == "auto"
                       ? std::string()
                       : fesctl::app::detail::number_error<int>(text, {.min = 0, .max = kMaxDelay});
          },
          "auto or [0, 1000]", "delay"));
  add_number(id, "--max-delay-samples,--max-delay", a->max_delay,
             "largest delay tried by --nk auto (samples)", {.min = 0, .max = kMaxDelay})
      ->capture_default_str();
  id->add_option("--detrend", a->detrend, "none | mean | linear (applied to input and output)")->capture_default_str();
  add_number(id, "--cut-s,--cut", a->cut_s, "drop this start-up transient first (s; the thesis drops 1 s)",
             {.min = 0, .max = 1e6});
  add_number(id, "--validate", a->validate, "validate on this last fraction of the record (e.g. 0.3)",
             {.min = 0, .max = 1, .max_open = true});
  add_number(id, "--horizon-samples,--horizon", a->horizon, "k of the k-step prediction fit (samples)",
             {.min = 1, .max = kMaxDelay})
      ->capture_default_str();
  id->add_option("--fixed-D", a->fixed_D,
                 "known disturbance polynomial D, lowest power first, e.g. \"1 -2.93 2.93 -1\" for "
                 "(1 - q^-1)(1 - 2 cos(f_d Ts) q^-1 + q^-2) (Schauer et al. 2002 (2))");
  id->add_flag("--compare", a->compare,
               "rank candidate orders: dynamic degree 1..--max-order, nb 0..--max-nb (validation 0.3 by default)");
  add_number(id, "--max-order", a->max_order, "largest na (arx, armax) or nf (oe, bj) for --compare",
             {.min = 1, .max = 10})
      ->capture_default_str();
  add_number(id, "--max-nb", a->max_nb, "largest nb for --compare", {.min = 0, .max = 10})
      ->capture_default_str();
  id->add_flag("--json", a->json, "print the result as JSON");
  id->callback([a] { run_identify(*a); });
}};

}  // namespace
