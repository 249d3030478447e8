#include "fesctl/ident/pem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/filtering.hpp"
#include "fesctl/ident/parameterization.hpp"
#include "fesctl/ident/validation.hpp"

namespace fesctl::ident {

void PemOptions::validate() const {
  if (max_iterations < 1 || max_iterations > 10000) {
    throw std::invalid_argument(fmt::format("pem: max_iterations must be in 1..10000, got {}", max_iterations));
  }
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) {
    throw std::invalid_argument(fmt::format("pem: relative_tolerance must be in (0, 1), got {}", relative_tolerance));
  }
  if (!(stability_radius > 0.5 && stability_radius < 1.0)) {
    throw std::invalid_argument(fmt::format("pem: stability_radius must be in (0.5, 1), got {}", stability_radius));
  }
  if (fixed_D) {
    if (std::abs((*fixed_D)[0] - 1.0) > 1e-12) {
      throw std::invalid_argument(fmt::format("pem: fixed D must be monic (d0 = 1), got d0 = {}", (*fixed_D)[0]));
    }
  }
}

std::size_t startup_samples(const ModelOrders& o) {
  const int n = o.na + o.nb + o.nc + o.nd + o.nf + o.nk;
  return static_cast<std::size_t>(n);
}

namespace {

using detail::filter;

struct Problem {
  const Dataset* data = nullptr;
  detail::Parameterization par;
  std::vector<double> ud;  // u(k - nk)
  std::size_t n0 = 0;
  std::size_t valid_from = 0;  // deg A + deg D: first sample of a trusted FIR part
  double radius = 0.999;
};

struct Evaluation {
  std::vector<double> w, v, eps;
  double V = 0.0;
};

Evaluation evaluate(const Problem& pr, const PolynomialModel& m) {
  Evaluation ev;
  ev.w = filter(m.B.coefficient_vector(), m.F.coefficient_vector(), pr.ud);
  ev.v = filter(m.A.coefficient_vector(), {1.0}, pr.data->y());
  for (std::size_t t = 0; t < ev.v.size(); ++t) ev.v[t] -= ev.w[t];
  ev.eps = detail::filter_valid(m.D.coefficient_vector(), m.C.coefficient_vector(), ev.v, pr.valid_from);
  double s = 0.0;
  for (std::size_t t = pr.n0; t < ev.eps.size(); ++t) s += ev.eps[t] * ev.eps[t];
  ev.V = s / static_cast<double>(ev.eps.size() - pr.n0);
  if (!std::isfinite(ev.V)) ev.V = std::numeric_limits<double>::infinity();
  return ev;
}

Eigen::MatrixXd jacobian(const Problem& pr, const PolynomialModel& m, const Evaluation& ev) {
  const ModelOrders& o = pr.par.orders;
  const std::size_t N = ev.eps.size();
  const auto rows = static_cast<Eigen::Index>(N - pr.n0);
  Eigen::MatrixXd J(rows, pr.par.size());
  Eigen::Index col = 0;
  // Each column is the derivative of s = D (A y - w) (trusted from valid_from on, like
  // eps itself) filtered by 1/C; the lag is applied before the windowing.
  std::vector<double> shifted(N);
  auto fill = [&](const std::vector<double>& base, int first_lag, int count, double sign,
                  bool windowed) {
    for (int i = 0; i < count; ++i, ++col) {
      const int lag_samples = first_lag + i;
      const auto lag = static_cast<std::size_t>(lag_samples);
      for (std::size_t t = 0; t < N; ++t) {
        shifted[t] = (t >= lag && (!windowed || t >= pr.valid_from)) ? sign * base[t - lag] : 0.0;
      }
      const std::vector<double> column = filter({1.0}, m.C.coefficient_vector(), shifted);
      for (std::size_t t = pr.n0; t < N; ++t) J(static_cast<Eigen::Index>(t - pr.n0), col) = column[t];
    }
  };
  if (o.na > 0) fill(filter(m.D.coefficient_vector(), {1.0}, pr.data->y()), 1, o.na, 1.0, true);
  fill(filter(m.D.coefficient_vector(), m.F.coefficient_vector(), pr.ud), 0, o.nb + 1, -1.0, true);
  if (o.nc > 0) fill(ev.eps, 1, o.nc, -1.0, false);
  if (pr.par.nd_free() > 0) fill(ev.v, 1, pr.par.nd_free(), 1.0, true);
  if (o.nf > 0) fill(filter(m.D.coefficient_vector(), m.F.coefficient_vector(), ev.w), 1, o.nf, 1.0, true);
  return J;
}

// Stability projection: reflect C and an estimated D into the disc; false when F is
// unstable (the step is then rejected).
bool project(const Problem& pr, PolynomialModel& m) {
  m.C = Polynomial(detail::reflect_into_disc(m.C.coefficient_vector(), pr.radius));
  if (pr.par.nd_free() > 0) m.D = Polynomial(detail::reflect_into_disc(m.D.coefficient_vector(), pr.radius));
  return detail::max_root_radius(m.F.coefficient_vector()) <= pr.radius;
}

struct Stop {
  Termination reason = Termination::iteration_limit;
  std::string detail;
};

// A root held at the stability bound (projection keeps F, C, D inside |z| <= radius): the
// loss wants it further out, so the point is a constrained one, not a minimum. The margin is
// a small fraction of the distance from the bound to the unit circle.
std::optional<std::string> root_at_bound(const Problem& pr, const PolynomialModel& m) {
  const double near = pr.radius - 0.01 * (1.0 - pr.radius);
  auto check = [&](const Polynomial& p, const char* name) -> std::optional<std::string> {
    if (p.size() < 2) return std::nullopt;
    const double r = detail::max_root_radius(p.coefficient_vector());
    if (r >= near) {
      return fmt::format("a root of {} has |z| = {:.6f}, at the stability bound {} (the data ask for a "
                         "root on or outside the unit circle, e.g. an integrating plant)",
                         name, r, pr.radius);
    }
    return std::nullopt;
  };
  if (pr.par.orders.nf > 0) {
    if (auto s = check(m.F, "F")) return s;
  }
  if (pr.par.orders.nc > 0) {
    if (auto s = check(m.C, "C")) return s;
  }
  if (pr.par.nd_free() > 0) return check(m.D, "D");
  return std::nullopt;
}

Estimate finish(const Problem& pr, const PolynomialModel& m, const Evaluation& ev, int iterations,
                Stop stop, const std::string& start) {
  const Eigen::MatrixXd J = jacobian(pr, m, ev);
  const Eigen::MatrixXd H = J.transpose() * J;
  const auto p = static_cast<double>(pr.par.size());
  const double n_used = static_cast<double>(ev.eps.size() - pr.n0);
  Estimate est;
  est.model = m;
  est.theta = pr.par.from_model(m);
  const double lambda = ev.V * n_used / (n_used - p);
  est.model.noise_variance = lambda;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
  est.covariance = lu.isInvertible()
                       ? Eigen::MatrixXd(lambda * lu.inverse())
                       : Eigen::MatrixXd(Eigen::MatrixXd::Constant(H.rows(), H.cols(),
                                                                   std::numeric_limits<double>::infinity()));
  est.std_dev = pr.par.std_dev(est.covariance);
  est.parameter_names = pr.par.names();
  est.loss = ev.V;
  est.samples_used = static_cast<std::size_t>(n_used);
  est.fit_percent = fit_percent(pr.data->y(), m.simulate(pr.data->u()));
  est.iterations = iterations;
  // Whatever stopped the iteration, a root at the bound means the minimum was not reached.
  if (auto bound = root_at_bound(pr, m)) stop = {Termination::at_bound, *bound};
  // A plant whose every B coefficient is within 2 sigma of zero is no plant model at all.
  bool b_significant = false;
  for (int i = 0; i < m.B.size(); ++i) {
    const double sd = i < static_cast<int>(est.std_dev.B.size()) ? est.std_dev.B[static_cast<std::size_t>(i)] : 0.0;
    if (!(std::abs(m.B[i]) < 2.0 * sd)) b_significant = b_significant || m.B[i] != 0.0;
  }
  if (!b_significant) {
    stop = {Termination::unidentifiable,
            fmt::format("B = {} is within two standard deviations of zero: the data, weighted by the "
                        "criterion, do not determine the plant",
                        m.B.to_string())};
  }
  est.termination = stop.reason;
  est.termination_detail = std::move(stop.detail);
  est.converged = stop.reason == Termination::converged;
  est.start = start;
  return est;
}

Estimate levenberg_marquardt(const Problem& pr, PolynomialModel m, const std::string& start,
                             const PemOptions& opt) {
  // A starting point may be unstable: reflect F as well, then project as usual.
  m.F = Polynomial(detail::reflect_into_disc(m.F.coefficient_vector(), pr.radius * pr.radius));
  project(pr, m);
  Eigen::VectorXd theta = pr.par.from_model(m);
  Evaluation ev = evaluate(pr, m);
  double mu = 1e-3;
  std::optional<Stop> stop;
  int it = 0;
  for (; it < opt.max_iterations && !stop; ++it) {
    const Eigen::MatrixXd J = jacobian(pr, m, ev);
    const Eigen::VectorXd g = J.transpose() * Eigen::Map<const Eigen::VectorXd>(
                                                  ev.eps.data() + pr.n0, J.rows());
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd scale = H.diagonal().cwiseMax(1e-12 * std::max(H.diagonal().maxCoeff(), 1e-300));
    const double sum_sq = ev.V * static_cast<double>(J.rows());
    // Decrease of the sum of squares that the undamped (Gauss-Newton) local model promises.
    // Only this one says "minimum reached": a damped step promises little merely because mu
    // is large, which is what happens when every step runs into the stability bound.
    auto promised_by = [&](const Eigen::VectorXd& delta) { return -g.dot(delta) - 0.5 * delta.dot(H * delta); };
    {
      Eigen::MatrixXd Hg = H;
      Hg.diagonal() += 1e-10 * scale;
      const Eigen::VectorXd gn = -Hg.ldlt().solve(g);
      const double promised = promised_by(gn);
      if (gn.allFinite() && promised < opt.relative_tolerance * sum_sq) {
        stop = Stop{Termination::converged,
                    fmt::format("Gauss-Newton promises a relative decrease of {:.2g} (tolerance {:.2g})",
                                promised / sum_sq, opt.relative_tolerance)};
        break;
      }
    }
    while (true) {
      Eigen::MatrixXd Hm = H;
      Hm.diagonal() += mu * scale;
      const Eigen::VectorXd delta = -Hm.ldlt().solve(g);
      PolynomialModel cand = pr.par.to_model(theta + delta, m.Ts_s);
      if (delta.allFinite() && project(pr, cand)) {
        Evaluation ev_c = evaluate(pr, cand);
        if (ev_c.V < ev.V) {
          const double decrease = (ev.V - ev_c.V) / ev.V;
          m = cand;
          theta = pr.par.from_model(m);
          ev = std::move(ev_c);
          mu = std::max(mu * 0.1, 1e-12);
          if (decrease < opt.relative_tolerance) {
            stop = Stop{Termination::converged,
                        fmt::format("an accepted step decreased the loss by a relative {:.2g} (tolerance {:.2g})",
                                    decrease, opt.relative_tolerance)};
          }
          break;
        }
      }
      mu *= 10.0;
      if (mu > 1e12) {
        stop = Stop{Termination::stalled,
                    fmt::format("no step decreases the loss although Gauss-Newton promises a relative "
                                "decrease of {:.2g} (damping exhausted at iteration {})",
                                promised_by(-(H + 1e-10 * Eigen::MatrixXd(scale.asDiagonal())).ldlt().solve(g)) / sum_sq,
                                it + 1)};
        break;
      }
    }
  }
  if (!stop) {
    stop = Stop{Termination::iteration_limit,
                fmt::format("max_iterations = {} used up while the loss was still decreasing", opt.max_iterations)};
  }
  return finish(pr, m, ev, it, *stop, start);
}

// Linear least squares for starting points: normal equations (fast; a start needs no
// last digits), falling back to a pivoting QR when they are not positive definite.
Eigen::VectorXd least_squares(const Eigen::MatrixXd& phi, const Eigen::VectorXd& Y) {
  Eigen::MatrixXd G(phi.cols(), phi.cols());
  G.setZero();
  G.selfadjointView<Eigen::Lower>().rankUpdate(phi.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(G);
  if (llt.info() == Eigen::Success) {
    Eigen::VectorXd th = llt.solve(phi.transpose() * Y);
    if (th.allFinite()) return th;
  }
  return phi.colPivHouseholderQr().solve(Y);
}

// Long ARX fit y = -a y(t-i) + b u(t-nk-i) (orders nh, nh) and its residuals e(t), with
// e = 0 before the first full regressor row: the innovations estimate.
std::vector<double> long_arx_innovations(const Dataset& d, int nh, int nk) {
  const std::size_t n = d.size();
  const int first_full_row = nh + nk;
  const auto t0 = static_cast<std::size_t>(first_full_row);
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(n - t0), 2 * nh + 1);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(n - t0));
  for (std::size_t t = t0; t < n; ++t) {
    const auto r = static_cast<Eigen::Index>(t - t0);
    Eigen::Index c = 0;
    Y(r) = d.y()[t];
    for (int i = 1; i <= nh; ++i) phi(r, c++) = -d.y()[t - static_cast<std::size_t>(i)];
    for (int i = 0; i <= nh; ++i) phi(r, c++) = d.u()[t - static_cast<std::size_t>(nk + i)];
  }
  const Eigen::VectorXd th = least_squares(phi, Y);
  const Eigen::VectorXd res = Y - phi * th;
  std::vector<double> e(n, 0.0);
  for (std::size_t t = t0; t < n; ++t) e[t] = res(static_cast<Eigen::Index>(t - t0));
  return e;
}

// Long-AR residuals of s: the innovations estimate of the Hannan-Rissanen method.
std::vector<double> long_ar_innovations(const std::vector<double>& s, int order) {
  const std::size_t n = s.size();
  const auto t0 = static_cast<std::size_t>(order);
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(n - t0), order);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(n - t0));
  for (std::size_t t = t0; t < n; ++t) {
    const auto r = static_cast<Eigen::Index>(t - t0);
    Y(r) = s[t];
    for (int i = 1; i <= order; ++i) phi(r, i - 1) = -s[t - static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd alpha = least_squares(phi, Y);
  std::vector<double> a(static_cast<std::size_t>(order) + 1, 1.0);
  for (int i = 1; i <= order; ++i) a[static_cast<std::size_t>(i)] = alpha(i - 1);
  return filter(a, {1.0}, s);
}

// Long-model order: enough for 1/C to decay (a few times the orders involved), bounded by
// the record length.
int long_order(std::size_t n, int orders) {
  const int by_orders = std::clamp(2 * orders + 2, 4, 20);
  return std::max(1, std::min(by_orders, static_cast<int>(n / 40)));
}

// Hannan-Rissanen ARMAX start for (y, u): regress y on its past, the input and the
// innovations of a long ARX fit.
PolynomialModel hannan_rissanen_armax(const Dataset& d, const ModelOrders& o) {
  const int nh = std::max(long_order(d.size(), o.na + o.nc), o.nb);
  const std::vector<double> e = long_arx_innovations(d, nh, o.nk);
  const std::size_t t0 = static_cast<std::size_t>(std::max({o.na, o.nk + o.nb, 2 * nh + o.nk}));
  const std::size_t n = d.size();
  const int p = o.na + o.nb + 1 + o.nc;
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(n - t0), p);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(n - t0));
  for (std::size_t t = t0; t < n; ++t) {
    const auto r = static_cast<Eigen::Index>(t - t0);
    Eigen::Index c = 0;
    Y(r) = d.y()[t];
    for (int i = 1; i <= o.na; ++i) phi(r, c++) = -d.y()[t - static_cast<std::size_t>(i)];
    for (int i = 0; i <= o.nb; ++i) phi(r, c++) = d.u()[t - static_cast<std::size_t>(o.nk + i)];
    for (int i = 1; i <= o.nc; ++i) phi(r, c++) = e[t - static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd th = least_squares(phi, Y);
  PolynomialModel m;
  m.structure = ModelStructure::armax;
  std::vector<double> a(static_cast<std::size_t>(o.na) + 1, 1.0), b(static_cast<std::size_t>(o.nb) + 1),
      c(static_cast<std::size_t>(o.nc) + 1, 1.0);
  Eigen::Index k = 0;
  for (int i = 1; i <= o.na; ++i) a[static_cast<std::size_t>(i)] = th(k++);
  for (int i = 0; i <= o.nb; ++i) b[static_cast<std::size_t>(i)] = th(k++);
  for (int i = 1; i <= o.nc; ++i) c[static_cast<std::size_t>(i)] = th(k++);
  m.A = Polynomial(a);
  m.B = Polynomial(b);
  m.C = Polynomial(c);
  m.nk = o.nk;
  m.Ts_s = d.Ts_s();
  return m;
}

// Noise polynomials C (nc) and D (nd, or the fixed one) for the output disturbance r by
// Hannan-Rissanen: D r = C e.
void noise_start(const std::vector<double>& r, int nc, int nd, const std::vector<double>& fixed_D,
                 PolynomialModel& m) {
  const bool fixed = !fixed_D.empty();
  const std::vector<double> s = fixed ? filter(fixed_D, {1.0}, r) : r;
  const int nd_free = fixed ? 0 : nd;
  std::vector<double> one(static_cast<std::size_t>(nd) + 1, 0.0);
  one[0] = 1.0;
  m.D = fixed ? Polynomial(fixed_D) : Polynomial(one);
  if (nc == 0 && nd_free == 0) return;
  const int nh = long_order(s.size(), nc + nd_free);
  const std::vector<double> e = long_ar_innovations(s, nh);
  const int first_full_row = nh + std::max(nc, nd_free) + (fixed ? static_cast<int>(fixed_D.size()) : 0);
  const auto t0 = static_cast<std::size_t>(first_full_row);
  const std::size_t n = s.size();
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(n - t0), nc + nd_free);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(n - t0));
  for (std::size_t t = t0; t < n; ++t) {
    const auto row = static_cast<Eigen::Index>(t - t0);
    Eigen::Index c = 0;
    Y(row) = s[t] - e[t];
    for (int i = 1; i <= nd_free; ++i) phi(row, c++) = -s[t - static_cast<std::size_t>(i)];
    for (int i = 1; i <= nc; ++i) phi(row, c++) = e[t - static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd th = least_squares(phi, Y);
  std::vector<double> dd(static_cast<std::size_t>(nd_free) + 1, 1.0), cc(static_cast<std::size_t>(nc) + 1, 1.0);
  Eigen::Index k = 0;
  for (int i = 1; i <= nd_free; ++i) dd[static_cast<std::size_t>(i)] = th(k++);
  for (int i = 1; i <= nc; ++i) cc[static_cast<std::size_t>(i)] = th(k++);
  if (!fixed) m.D = Polynomial(detail::reflect_into_disc(dd, 0.98));
  m.C = Polynomial(detail::reflect_into_disc(cc, 0.98));
}

// Data filtered by a fixed D: D(A y - B/F u) = A (D y) - B/F (D u).
Dataset filtered_by(const Dataset& d, const std::vector<double>& D) {
  return Dataset(filter(D, {1.0}, d.u()), filter(D, {1.0}, d.y()), d.Ts_s(), d.input(), d.output());
}

void check_length(const char* who, std::size_t n, std::size_t n0, int p) {
  const std::size_t need = n0 + 2 * static_cast<std::size_t>(p) + 20;
  if (n < need) {
    throw std::invalid_argument(fmt::format(
        "{}: {} samples are too few for {} parameters (need at least {})", who, n, p, need));
  }
}

Problem make_problem(const Dataset& data, ModelStructure s, const ModelOrders& orders,
                     const PemOptions& opt, const char* who) {
  opt.validate();
  ModelOrders o = orders;
  std::vector<double> fixed;
  if (opt.fixed_D) {
    if (s != ModelStructure::armax && s != ModelStructure::bj) {
      throw std::invalid_argument(fmt::format("{}: a fixed D needs structure armax or bj, not {}", who,
                                              ident::to_string(s)));
    }
    fixed = opt.fixed_D->trimmed().coefficient_vector();
    const int deg = static_cast<int>(fixed.size()) - 1;
    if (o.nd != 0 && o.nd != deg) {
      throw std::invalid_argument(fmt::format("{}: nd = {} but the fixed D has degree {}", who, o.nd, deg));
    }
    o.nd = deg;
    if (s == ModelStructure::armax) {
      // validate() forbids nd for ARMAX; the fixed D makes it ARARMAX (thesis Table 2.1).
      ModelOrders check = o;
      check.nd = 0;
      check.validate(s);
    } else {
      o.validate(s);
    }
  } else {
    o.validate(s);
  }
  Problem pr;
  pr.data = &data;
  pr.par = detail::Parameterization{s, o, fixed};
  pr.ud = detail::delayed(data.u(), o.nk);
  pr.n0 = startup_samples(o);
  const int first_trusted = o.na + o.nd;
  pr.valid_from = static_cast<std::size_t>(first_trusted);
  pr.radius = opt.stability_radius;
  check_length(who, data.size(), pr.n0, pr.par.size());
  return pr;
}

// Lowest loss among the runs that converged; among all runs when none did (then the
// result says why it stopped).
Estimate best_of(const std::vector<Estimate>& runs) {
  std::size_t best = 0;
  auto better = [&](const Estimate& a, const Estimate& b) {
    if (a.converged != b.converged) return a.converged;
    return a.loss < b.loss;
  };
  for (std::size_t i = 1; i < runs.size(); ++i) {
    if (better(runs[i], runs[best])) best = i;
  }
  return runs[best];
}

PolynomialModel with_structure(PolynomialModel m, const Problem& pr) {
  m.structure = pr.par.structure;
  m.nk = pr.par.orders.nk;
  m.Ts_s = pr.data->Ts_s();
  if (!pr.par.fixed_D.empty()) m.D = Polynomial(pr.par.fixed_D);
  return m;
}

}  // namespace

Estimate armax(const Dataset& data, const ModelOrders& orders, const PemOptions& opt) {
  const Problem pr = make_problem(data, ModelStructure::armax, orders, opt, "armax");
  const ModelOrders& o = pr.par.orders;
  const Dataset work = pr.par.fixed_D.empty() ? data : filtered_by(data, pr.par.fixed_D);
  std::vector<Estimate> runs;
  runs.push_back(levenberg_marquardt(pr, with_structure(hannan_rissanen_armax(work, o), pr),
                                     "hannan-rissanen", opt));
  if (opt.multiple_starts) {
    PolynomialModel m = with_structure(arx(work, ModelOrders{o.na, o.nb, 0, 0, 0, o.nk}).model, pr);
    std::vector<double> c(static_cast<std::size_t>(o.nc) + 1, 0.0);
    c[0] = 1.0;
    m.C = Polynomial(c);
    runs.push_back(levenberg_marquardt(pr, m, "arx", opt));
  }
  return best_of(runs);
}

namespace {
std::vector<double> monic_one(int n) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
  c[0] = 1.0;
  return c;
}

// B/F start for OE and BJ from ARX or IV on (possibly D-filtered) data.
PolynomialModel plant_start(const Dataset& work, const ModelOrders& o, bool use_iv, const Problem& pr) {
  const ModelOrders eq{o.nf, o.nb, 0, 0, 0, o.nk};
  const Estimate e = use_iv ? iv(work, eq) : arx(work, eq);
  PolynomialModel m;
  m.B = e.model.B;
  m.F = Polynomial(detail::reflect_into_disc(e.model.A.coefficient_vector(), 0.99));
  m.A = Polynomial{1.0};
  m.C = Polynomial(monic_one(o.nc));
  m.D = Polynomial(monic_one(pr.par.nd_free()));
  return with_structure(m, pr);
}
}  // namespace

Estimate oe(const Dataset& data, const ModelOrders& orders, const PemOptions& opt) {
  const Problem pr = make_problem(data, ModelStructure::oe, orders, opt, "oe");
  const ModelOrders& o = pr.par.orders;
  std::vector<Estimate> runs;
  runs.push_back(levenberg_marquardt(pr, plant_start(data, o, true, pr), "iv", opt));
  if (opt.multiple_starts) runs.push_back(levenberg_marquardt(pr, plant_start(data, o, false, pr), "arx", opt));
  return best_of(runs);
}

Estimate bj(const Dataset& data, const ModelOrders& orders, const PemOptions& opt) {
  const Problem pr = make_problem(data, ModelStructure::bj, orders, opt, "bj");
  const ModelOrders& o = pr.par.orders;
  const Dataset work = pr.par.fixed_D.empty() ? data : filtered_by(data, pr.par.fixed_D);
  auto with_noise = [&](PolynomialModel m) {
    std::vector<double> r = data.y();
    const std::vector<double> x = m.simulate(data.u());
    for (std::size_t t = 0; t < r.size(); ++t) r[t] -= x[t];
    noise_start(r, o.nc, o.nd, pr.par.fixed_D, m);
    return with_structure(m, pr);
  };
  std::vector<Estimate> runs;
  runs.push_back(levenberg_marquardt(pr, with_noise(plant_start(work, o, true, pr)), "iv", opt));
  if (opt.multiple_starts) {
    runs.push_back(levenberg_marquardt(pr, with_noise(plant_start(work, o, false, pr)), "arx", opt));
    // Output-error fit of the plant first, then the noise model from its residuals.
    PemOptions oe_opt = opt;
    oe_opt.fixed_D.reset();
    oe_opt.multiple_starts = false;
    const Estimate plant_only = oe(work, ModelOrders{0, o.nb, 0, 0, o.nf, o.nk}, oe_opt);
    PolynomialModel m = plant_only.model;
    runs.push_back(levenberg_marquardt(pr, with_noise(m), "oe", opt));
    if (!pr.par.fixed_D.empty()) {
      // The starts above come from D-filtered data, which show the plant only through D's
      // high-pass (integrator and notch): a slow plant is nearly invisible there, and on the
      // virtual cyclist all three runs end in a local minimum with B ~ 0 (S1: B = -1.4e-4,
      // fit -0.0 %). Seed 000 §3.2 estimates H_p = B/F on the detrended, unfiltered data;
      // that plant with C from its residuals starts the joint fit next to the right minimum.
      const Estimate plant = oe(data, ModelOrders{0, o.nb, 0, 0, o.nf, o.nk}, oe_opt);
      runs.push_back(levenberg_marquardt(pr, with_noise(plant.model), "oe-unfiltered", opt));
    }
  }
  return best_of(runs);
}

Estimate refine(const Dataset& data, const PolynomialModel& start, const PemOptions& opt) {
  ModelOrders o = start.orders();
  PemOptions local = opt;
  if (opt.fixed_D) {
    o.nd = 0;
  }
  const Problem pr = make_problem(data, start.structure, o, local, "refine");
  return levenberg_marquardt(pr, with_structure(start, pr), "given", opt);
}

Estimate estimate(const Dataset& data, ModelStructure structure, const ModelOrders& orders,
                  const PemOptions& opt) {
  switch (structure) {
    case ModelStructure::arx:
      if (opt.fixed_D) {
        throw std::invalid_argument("estimate: a fixed D needs structure armax or bj, not arx");
      }
      return arx(data, orders);
    case ModelStructure::armax: return armax(data, orders, opt);
    case ModelStructure::oe: return oe(data, orders, opt);
    case ModelStructure::bj: return bj(data, orders, opt);
  }
  throw std::invalid_argument("estimate: unknown structure");
}

}  // namespace fesctl::ident
