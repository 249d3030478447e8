// fesctl.prbs and fesctl.identify: PRBS test signals (thesis §5.7.2) and the identification
// procedure of a recorded test (thesis §5.7.2-5.7.3, Schauer et al. 2002 §3.2): detrend,
// delay by correlation analysis, ARX / ARMAX / OE / BJ estimation, validation. The orders
// are polynomial degrees (thesis (2.2)-(2.3)), with the command line's per-structure
// defaults, so identify(...) and `fesctl identify` give the same model for the same data.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <variant>

#include "bindings.hpp"
#include "fesctl/ident/identify.hpp"
#include "fesctl/ident/prbs.hpp"

namespace fesctl::python {

namespace {

using ident::ModelStructure;

struct IdentifyRequest {
  std::string structure;
  std::optional<int> na, nb, nc, nd, nf;
  std::variant<int, std::string> nk;
  std::string detrend;
  double cut_s = 0.0;
  double validate = 0.0;
  int horizon = 10;
  int max_delay = 20;
  std::optional<std::vector<double>> fixed_D;
};

// The command line's orders_for (apps/fesctl/cmd_ident.cpp): an order the structure does
// not have is refused when given; one not given defaults to 1 (nb to 0).
ident::ModelOrders orders_for(const IdentifyRequest& r, ModelStructure s, int nk, int fixed_D_degree) {
  using S = ModelStructure;
  auto reject = [&](const std::optional<int>& v, const char* name) {
    if (v)
      throw std::invalid_argument(std::string(name) + " does not apply to structure " + ident::to_string(s));
  };
  if (s != S::arx && s != S::armax) reject(r.na, "na");
  if (s == S::arx || s == S::oe) reject(r.nc, "nc");
  if (s != S::oe && s != S::bj) reject(r.nf, "nf");
  if (s != S::bj) reject(r.nd, "nd");
  ident::ModelOrders o;
  o.nb = r.nb.value_or(0);
  o.nk = nk;
  o.na = (s == S::arx || s == S::armax) ? r.na.value_or(1) : 0;
  o.nc = (s == S::armax || s == S::bj) ? r.nc.value_or(1) : 0;
  o.nf = (s == S::oe || s == S::bj) ? r.nf.value_or(1) : 0;
  o.nd = s == S::bj ? (fixed_D_degree >= 0 ? fixed_D_degree : r.nd.value_or(1)) : 0;
  return o;
}

ident::Identification run_identify(const DoubleArray& u, const DoubleArray& y, double Ts,
                                   const IdentifyRequest& r) {
  ident::IdentifyOptions opt;
  opt.structure = ident::parse_structure(r.structure);
  opt.detrend = ident::parse_detrend(r.detrend);
  if (!(r.validate >= 0.0 && r.validate < 1.0)) {
    throw std::invalid_argument("validate must be a fraction in [0, 1), got " + std::to_string(r.validate));
  }
  opt.transient_s = r.cut_s;
  opt.validation_fraction = r.validate;
  opt.validation.prediction_horizon = r.horizon;
  opt.delay.max_delay = r.max_delay;
  int fixed_degree = -1;
  if (r.fixed_D) {
    if (opt.structure != ModelStructure::bj && opt.structure != ModelStructure::armax) {
      throw std::invalid_argument("fixed_D needs structure 'bj' (or 'armax'), not " + r.structure);
    }
    opt.pem.fixed_D = poly::Polynomial(*r.fixed_D);
    fixed_degree = opt.pem.fixed_D->trimmed().degree();
  }
  int nk = 0;
  if (const auto* text = std::get_if<std::string>(&r.nk)) {
    if (*text != "auto")
      throw std::invalid_argument("nk must be a delay in samples >= 0 or 'auto', got '" + *text + "'");
    opt.auto_delay = true;
  } else {
    nk = std::get<int>(r.nk);
    if (nk < 0)
      throw std::invalid_argument("nk must be a delay in samples >= 0 or 'auto', got " + std::to_string(nk));
  }
  opt.orders = orders_for(r, opt.structure, nk, fixed_degree);
  ident::Dataset data(to_vector(u, "u"), to_vector(y, "y"), Ts);
  py::gil_scoped_release unlocked;  // estimation may iterate for a while
  return ident::identify(data, opt);
}

py::array_t<double> coeffs(const poly::Polynomial& p) {
  return to_array(std::vector<double>(p.coefficient_vector()));
}

}  // namespace

void bind_ident(py::module_& m) {
  m.def(
      "prbs",
      [](int samples, int hold_samples, double mean, double amplitude, int period_samples,
         std::uint32_t seed) {
        ident::PrbsOptions o;
        o.samples = samples;
        o.hold_samples = hold_samples;
        o.mean = mean;
        o.amplitude = amplitude;
        o.period_samples = period_samples;
        o.seed = seed;
        return to_array(ident::prbs(o));
      },
      py::arg("samples"), py::arg("hold_samples"), py::arg("mean"), py::arg("amplitude"),
      py::arg("period_samples") = 0, py::arg("seed") = 1,
      "Pseudo-random binary test signal (thesis §5.7.2): a maximum-length sequence switching between mean +- "
      "amplitude, each level held at least hold_samples; period_samples 0 = samples. The signal of "
      "`fesctl prbs`.");

  py::class_<ident::Identification>(
      m, "Identification",
      "An identified model A y = q^-nk B/F u + C/D e (thesis Table 2.1, Schauer et al. 2002 (1)) with its "
      "covariance, fits and optimizer status; the numbers `fesctl identify --json` prints.")
      .def_property_readonly(
          "A", [](const ident::Identification& r) { return coeffs(r.estimate.model.A); },
          "A(q^-1), lowest power first.")
      .def_property_readonly(
          "B", [](const ident::Identification& r) { return coeffs(r.estimate.model.B); },
          "B(q^-1), lowest power first.")
      .def_property_readonly(
          "C", [](const ident::Identification& r) { return coeffs(r.estimate.model.C); },
          "C(q^-1), lowest power first.")
      .def_property_readonly(
          "D", [](const ident::Identification& r) { return coeffs(r.estimate.model.D); },
          "D(q^-1), lowest power first.")
      .def_property_readonly(
          "F", [](const ident::Identification& r) { return coeffs(r.estimate.model.F); },
          "F(q^-1), lowest power first.")
      .def_property_readonly(
          "nk", [](const ident::Identification& r) { return r.orders.nk; },
          "Input delay in samples actually used (from correlation analysis with nk='auto').")
      .def_property_readonly(
          "structure",
          [](const ident::Identification& r) { return ident::to_string(r.estimate.model.structure); },
          "'arx', 'armax', 'oe' or 'bj'.")
      .def_property_readonly(
          "orders",
          [](const ident::Identification& r) {
            py::dict d;
            d["na"] = r.orders.na;
            d["nb"] = r.orders.nb;
            d["nc"] = r.orders.nc;
            d["nd"] = r.orders.nd;
            d["nf"] = r.orders.nf;
            return d;
          },
          "Polynomial degrees na, nb, nc, nd, nf (thesis (2.2)-(2.3)).")
      .def_property_readonly(
          "Ts", [](const ident::Identification& r) { return r.estimate.model.Ts_s; }, "Sample time in s.")
      .def_property_readonly(
          "fit_percent", [](const ident::Identification& r) { return r.validation.fit_percent; },
          "Simulation fit 100 (1 - |y - y_sim| / |y - mean y|) on the validation part (or the estimation "
          "data).")
      .def_property_readonly(
          "prediction_fit_percent",
          [](const ident::Identification& r) { return r.validation.prediction_fit_percent; },
          "k-step prediction fit, k = the horizon.")
      .def_property_readonly(
          "fit_percent_estimation", [](const ident::Identification& r) { return r.estimate.fit_percent; },
          "Simulation fit on the estimation data.")
      .def_property_readonly(
          "covariance", [](const ident::Identification& r) { return r.estimate.covariance; },
          "Covariance lambda (J^T J)^-1 of the free parameters (Ljung (9.17)), in the order of `parameters`.")
      .def_property_readonly(
          "parameters", [](const ident::Identification& r) { return r.estimate.parameter_names; },
          "Names of the free parameters, e.g. ['f1', 'b0'].")
      .def_property_readonly(
          "std",
          [](const ident::Identification& r) {
            py::dict d;
            d["A"] = r.estimate.std_dev.A;
            d["B"] = r.estimate.std_dev.B;
            d["C"] = r.estimate.std_dev.C;
            d["D"] = r.estimate.std_dev.D;
            d["F"] = r.estimate.std_dev.F;
            return d;
          },
          "One standard deviation of each coefficient of A, B, C, D, F (0 for fixed ones).")
      .def_property_readonly(
          "noise_variance", [](const ident::Identification& r) { return r.estimate.model.noise_variance; },
          "Variance lambda of the white noise e.")
      .def_property_readonly(
          "converged", [](const ident::Identification& r) { return r.estimate.converged; },
          "True when the estimator converged (or the estimate is closed-form); see `termination`.")
      .def_property_readonly(
          "termination",
          [](const ident::Identification& r) { return ident::to_string(r.estimate.termination); },
          "How the estimator stopped, e.g. 'converged', 'closed_form', 'max_iterations'.")
      .def_property_readonly(
          "termination_detail", [](const ident::Identification& r) { return r.estimate.termination_detail; },
          "One sentence on why the estimator stopped.")
      .def_property_readonly(
          "iterations", [](const ident::Identification& r) { return r.estimate.iterations; },
          "Gauss-Newton iterations of the prediction-error minimisation.")
      .def_property_readonly(
          "loss", [](const ident::Identification& r) { return r.estimate.loss; },
          "Mean squared one-step prediction error over the samples used.")
      .def_property_readonly(
          "model", [](const ident::Identification& r) { return r.estimate.model.plant(); },
          "The input transfer function q^-nk B/(A F) (thesis (2.1)) as a Model.");

  m.def(
      "identify",
      [](const DoubleArray& u, const DoubleArray& y, double Ts, const std::string& structure,
         std::optional<int> na, std::optional<int> nb, std::optional<int> nc, std::optional<int> nd,
         std::optional<int> nf, std::variant<int, std::string> nk, const std::string& detrend, double cut_s,
         double validate, int horizon, int max_delay, std::optional<std::vector<double>> fixed_D) {
        IdentifyRequest r{structure, na,    nb,       nc,      nd,        nf,     nk,
                          detrend,   cut_s, validate, horizon, max_delay, fixed_D};
        return run_identify(u, y, Ts, r);
      },
      py::arg("u"), py::arg("y"), py::arg("Ts"), py::arg("structure") = "oe", py::arg("na") = py::none(),
      py::arg("nb") = py::none(), py::arg("nc") = py::none(), py::arg("nd") = py::none(),
      py::arg("nf") = py::none(), py::arg("nk") = "auto", py::arg("detrend") = "mean", py::arg("cut_s") = 0.0,
      py::arg("validate") = 0.0, py::arg("horizon") = 10, py::arg("max_delay") = 20,
      py::arg("fixed_D") = py::none(),
      "Identify A y = q^-nk B/F u + C/D e from the input u and output y sampled every Ts s, as `fesctl "
      "identify` (thesis §5.7.2-5.7.3, Table 2.1; Schauer et al. 2002 (1)). structure: 'arx', 'armax', 'oe', "
      "'bj'. Orders are polynomial DEGREES (thesis (2.2)-(2.3); nb = 0 is one coefficient b0); an order the "
      "structure has defaults to 1 (nb to 0), one it does not have raises ValueError. nk: samples or 'auto' "
      "(correlation analysis up to max_delay). detrend: 'none', 'mean', 'linear'. cut_s drops a start-up "
      "transient, validate is the fraction kept for validation, horizon the k of the k-step prediction fit, "
      "fixed_D a known disturbance polynomial (Schauer et al. 2002 (2)). Returns an Identification.");
}

}  // namespace fesctl::python
