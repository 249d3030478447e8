#include "fesctl/control/rst.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "allocation_counter.hpp"
#include "control_test_support.hpp"
#include "fesctl/design/design.hpp"

namespace fesctl::control {
namespace {

// Schauer et al., at 2002: LQG cadence controller for M1 (rho = 0.1, t_obs = 1 s, t_rF = 2 s).
model::TransferFunction m1() {
  return model::TransferFunction(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
}
design::DesignSpec m1_spec(double rho = 0.1) {
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  s.rho = rho;
  s.observer_rise_time_s = 1.0;
  s.reference_rise_time_s = 2.0;
  return s;
}

// The plant: control_test_support.hpp (y_meas = y + d added by the loops below).
using test::Plant;

struct LoopRun {
  std::vector<double> y, u;
};

LoopRun simulate(const model::TransferFunction& g, Rst& c, const std::vector<double>& r, const std::vector<double>& d) {
  Plant p(g);
  LoopRun out;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double x = p.output();
    const double y = x + d[k];
    const double u = c.step(r[k], y);
    p.advance(x, u);
    out.y.push_back(y);
    out.u.push_back(u);
  }
  return out;
}

TEST(Rst, MatchesClosedLoopTransferFunctionsWithoutSaturation) {
  const design::Design des = design::design_controller(m1(), m1_spec());
  Rst c(des.rst);
  const std::size_t n = 1200;
  std::vector<double> r(n), d(n);
  for (std::size_t k = 0; k < n; ++k) {
    r[k] = k < 20 ? 40.0 : (k < 600 ? 60.0 : 45.0);
    d[k] = (k >= 300 ? -3.0 : 0.0) + 2.0 * std::sin(5.24 * 0.05 * static_cast<double>(k));
  }
  const LoopRun run = simulate(m1(), c, r, d);
  // Second path: y = T_r r + S d and u = (A T/P) r - W d from the closed-loop polynomials
  // (2.9)-(2.10), filtered by model::TransferFunction.
  const design::ClosedLoop loop(m1(), des.rst);
  const poly::Polynomial& P = loop.characteristic();
  const model::TransferFunction g = m1();
  const poly::Polynomial A = g.A();
  const poly::Polynomial Bd = g.delayed_numerator();
  const auto y_r = model::TransferFunction(Bd * des.rst.T, P, 0, 0.05).simulate(r);
  const auto y_d = model::TransferFunction(A * des.rst.R, P, 0, 0.05).simulate(d);
  const auto u_r = model::TransferFunction(A * des.rst.T, P, 0, 0.05).simulate(r);
  const auto u_d = model::TransferFunction(A * des.rst.S, P, 0, 0.05).simulate(d);
  // Tolerance: both paths are direct-form recursions of degree 8 with poles clustered near
  // z = 0.98; their rounding errors differ by ~1e-8 relative.
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_NEAR(run.y[k], y_r[k] + y_d[k], 1e-7 * 60.0) << "k = " << k;
    ASSERT_NEAR(run.u[k], u_r[k] - u_d[k], 1e-7 * std::max(1.0, std::abs(run.u[k]))) << "k = " << k;
  }
  // Bild 12 in the time domain: after the transients the sinusoid at 5.24 rad/s is absent from
  // the pulse width.
  double u_ripple = 0.0;
  for (std::size_t k = 1000; k < n; ++k) u_ripple = std::max(u_ripple, std::abs(run.u[k] - run.u[k - 1]));
  EXPECT_LT(u_ripple, 1e-3);
  EXPECT_EQ(c.saturation_count(), 0u);
}

TEST(Rst, AntiWindupUnderSaturation) {
  design::DesignSpec s = m1_spec();
  s.u_min = 0.0;
  s.u_max = 300.0;  // pulse width limits, us
  const design::Design des = design::design_controller(m1(), s);
  Rst aw(des.rst);
  // The same controller without the windup observer: R ū = T r - S y on the unsaturated ū.
  class Windup {
   public:
    explicit Windup(const design::RstPolynomials& p) : p_(p), r_(p.T.size()), y_(p.S.size()), v_(p.R.size()) {}
    double step(double r, double y) {
      shift(r_, r);
      shift(y_, y);
      double v = 0.0;
      for (int i = 0; i < p_.T.size(); ++i) v += p_.T[i] * r_[i];
      for (int i = 0; i < p_.S.size(); ++i) v -= p_.S[i] * y_[i];
      for (int i = 1; i < p_.R.size(); ++i) v -= p_.R[i] * v_[i - 1];
      shift(v_, v);
      return std::clamp(v, p_.u_min, p_.u_max);
    }

   private:
    static void shift(std::vector<double>& h, double x) {
      for (std::size_t i = h.size() - 1; i > 0; --i) h[i] = h[i - 1];
      h[0] = x;
    }
    design::RstPolynomials p_;
    std::vector<double> r_, y_, v_;
  };
  Windup wu(des.rst);
  const std::size_t n = 2000;
  std::vector<double> r(n, 60.0), d(n, 0.0);  // 0 -> 60 rpm needs 257 us in steady state
  Plant p1(m1()), p2(m1());
  double y1max = 0.0, y2max = 0.0, umin = 1e9, umax = -1e9;
  for (std::size_t k = 0; k < n; ++k) {
    const double y1 = p1.output(), y2 = p2.output();
    const double u1 = aw.step(r[k], y1), u2 = wu.step(r[k], y2);
    p1.advance(y1, u1);
    p2.advance(y2, u2);
    y1max = std::max(y1max, y1);
    y2max = std::max(y2max, y2);
    umin = std::min(umin, u1);
    umax = std::max(umax, u1);
  }
  EXPECT_GT(aw.saturation_count(), 0u);
  // The recorded signals satisfy (2.76) at every sample, saturated or not.
  {
    Rst c(des.rst);
    Plant p(m1());
    std::vector<double> rr, yy, uu, vv;
    for (std::size_t k = 0; k < 600; ++k) {
      const double y = p.output();
      const double u = c.step(60.0, y);
      p.advance(y, u);
      rr.push_back(60.0);
      yy.push_back(y);
      uu.push_back(u);
      vv.push_back(c.unsaturated_output());
    }
    const auto& P = des.rst;
    auto at = [](const std::vector<double>& x, std::size_t k, int i) {
      return static_cast<int>(k) - i >= 0 ? x[k - static_cast<std::size_t>(i)] : 0.0;
    };
    for (std::size_t k = 0; k < rr.size(); ++k) {
      double lhs = 0.0, rhs = 0.0;
      for (int i = 0; i < P.A_aw.size(); ++i) lhs += P.A_aw[i] * at(vv, k, i);
      for (int i = 0; i < P.T.size(); ++i) rhs += P.T[i] * at(rr, k, i);
      for (int i = 0; i < P.S.size(); ++i) rhs -= P.S[i] * at(yy, k, i);
      for (int i = 1; i < std::max(P.A_aw.size(), P.R.size()); ++i) rhs += (P.A_aw[i] - P.R[i]) * at(uu, k, i);
      ASSERT_NEAR(lhs, rhs, 1e-9 * std::max(1.0, std::abs(lhs))) << "k = " << k;
      ASSERT_EQ(uu[k], std::clamp(vv[k], 0.0, 300.0));
    }
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LE(umax, 300.0);
  // Anti-windup (2.76): little overshoot; the windup controller overshoots far more.
  EXPECT_LT(y1max, 60.0 * 1.05);
  EXPECT_GT(y2max - 60.0, 3.0 * (y1max - 60.0));
  // Both settle at the reference (integral action).
  EXPECT_NEAR(p1.output(), 60.0, 1e-3);
}

TEST(Rst, RepetitivePluginRejectsThePeriodicDisturbanceAsAnalysed) {
  // Thesis §5.7 motor cadence controller with the plug-in (N = 75, k_r = 0.2, Q = fir3) run by
  // the run-time Rst against the plant (5.34) with a periodic output disturbance; the number
  // of periods until the ripple stays below 10 % of the feedback-only ripple must equal the
  // design's analysis (same linear loop, computed there by filtering with S).
  const model::TransferFunction motor = test::motor_cadence_model();
  const design::Design d = design::design_controller(motor, test::motor_cadence_spec(75));
  ASSERT_TRUE(d.analysis->periods_to_10pct);
  const int N = 75, periods = 200;
  std::vector<double> r(static_cast<std::size_t>(N * periods), 0.0), dist(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double ph = 2.0 * 3.141592653589793 * static_cast<double>(k % N) / N;
    dist[k] = std::sin(ph) + 0.5 * std::sin(2.0 * ph + 1.0);
  }
  Rst with_plugin(d.rst), feedback_only(d.feedback_rst);
  const LoopRun a = simulate(motor, with_plugin, r, dist);
  const LoopRun b = simulate(motor, feedback_only, r, dist);
  auto rms = [&](const std::vector<double>& y, int p) {
    double acc = 0.0;
    for (int k = p * N; k < (p + 1) * N; ++k) acc += y[static_cast<std::size_t>(k)] * y[static_cast<std::size_t>(k)];
    return std::sqrt(acc / N);
  };
  const double baseline = rms(b.y, periods - 1);
  int first = -1;
  for (int p = 0; p < periods; ++p) {
    if (rms(a.y, p) <= 0.1 * baseline) {
      if (first < 0) first = p + 1;
    } else {
      first = -1;
    }
  }
  EXPECT_EQ(first, *d.analysis->periods_to_10pct);
  // Q = (q + 2 + q^-1)/4 trades a small steady residual (|Q| < 1 above w = 0) for robustness.
  EXPECT_LT(rms(a.y, periods - 1), 0.05 * baseline);
}

TEST(Rst, SaturationBoundsAndLinearAgreementWhileUnsaturated) {
  // Limits that are never reached do not change a single sample.
  const design::Design des = design::design_controller(m1(), m1_spec());
  design::RstPolynomials limited = des.rst;
  limited.u_min = -1e6;
  limited.u_max = 1e6;
  Rst free(des.rst), lim(limited);
  std::vector<double> r(500, 50.0), d(500, 0.0);
  const LoopRun a = simulate(m1(), free, r, d), b = simulate(m1(), lim, r, d);
  for (std::size_t k = 0; k < r.size(); ++k) EXPECT_EQ(a.u[k], b.u[k]);
}

TEST(Rst, StepAndParameterChangeAllocateNothing) {
  const design::Design d1 = design::design_controller(m1(), m1_spec(0.1));
  const design::Design d2 = design::design_controller(m1(), m1_spec(1.0));
  Rst c(d1.rst, 16);
  double sink = 0.0;
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) sink += c.step(50.0, 0.01 * k);
  EXPECT_TRUE(c.set_parameters(d2.rst));
  for (int k = 0; k < 100; ++k) sink += c.step(50.0, 40.0);
  sink += c.step(std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(Rst, BumplessParameterChangeAtSteadyState) {
  // At a steady state y = r, u = u_ss every design with integral action and unity reference
  // gain satisfies R(1) u_ss = T(1) r - S(1) y = 0, so swapping designs keeps u = u_ss.
  const design::Design d1 = design::design_controller(m1(), m1_spec(0.1));
  const design::Design d2 = design::design_controller(m1(), m1_spec(1.0));
  Rst c(d1.rst, 16);
  Plant p(m1());
  double u = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double y = p.output();
    u = c.step(50.0, y);
    p.advance(y, u);
  }
  const double u_ss = 50.0 * (1.0 - 0.985) / 0.0035;  // hand: y = 50 needs u = 214.29 us
  EXPECT_NEAR(u, u_ss, 1e-6 * u_ss);
  ASSERT_TRUE(c.set_parameters(d2.rst));
  double max_dev = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double y = p.output();
    u = c.step(50.0, y);
    p.advance(y, u);
    max_dev = std::max(max_dev, std::abs(u - u_ss));
  }
  EXPECT_LT(max_dev, 1e-6 * u_ss);
}

TEST(Rst, ResetStartsFromAManualOutputWithoutABump) {
  const design::Design d = design::design_controller(m1(), m1_spec());
  Rst c(d.rst);
  c.reset(214.2857142857143, 50.0, 50.0);  // plant already at 50 rpm with 214.29 us
  EXPECT_NEAR(c.step(50.0, 50.0), 214.2857142857143, 1e-9);
}

TEST(Rst, RejectsNonFiniteInputsAndHoldsTheOutput) {
  const design::Design d = design::design_controller(m1(), m1_spec());
  Rst c(d.rst);
  const double u0 = c.step(50.0, 10.0);
  EXPECT_EQ(c.step(std::numeric_limits<double>::infinity(), 10.0), u0);
  EXPECT_EQ(c.step(50.0, std::numeric_limits<double>::quiet_NaN()), u0);
  EXPECT_EQ(c.rejected_input_count(), 2u);
}

// A rejected sample leaves no trace: from the next sample on the controller behaves exactly
// like one that never saw it (second controller, same finite sequence without the bad
// sample). Without the input guard a NaN would enter the histories and hold the output for
// deg S + 1 samples.
TEST(Rst, ARejectedSampleLeavesNoTraceInTheHistories) {
  const design::Design d = design::design_controller(m1(), m1_spec());
  Rst with_bad(d.rst), reference(d.rst);
  for (int k = 0; k < 20; ++k) {
    const double y = 10.0 + 0.5 * k;
    EXPECT_EQ(with_bad.step(50.0, y), reference.step(50.0, y));
  }
  const double held = with_bad.step(50.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(with_bad.step(std::numeric_limits<double>::infinity(), 20.0), held);
  for (int k = 20; k < 60; ++k) {
    const double y = 10.0 + 0.5 * k;
    const double u_ref = reference.step(50.0, y);
    EXPECT_EQ(with_bad.step(50.0, y), u_ref) << "sample " << k;
    EXPECT_TRUE(std::isfinite(u_ref));
  }
  EXPECT_EQ(with_bad.rejected_input_count(), 2u);
  EXPECT_EQ(reference.rejected_input_count(), 0u);
}

TEST(Rst, SetParametersRefusesWhatItCannotHold) {
  const design::Design d = design::design_controller(m1(), m1_spec());
  Rst c(d.rst);  // capacity = longest polynomial of this design (8)
  design::RstPolynomials big = d.rst;
  big.R = big.R * poly::Polynomial{1.0, -0.5, 0.1};
  EXPECT_FALSE(c.set_parameters(big));
  design::RstPolynomials not_monic = d.rst;
  not_monic.R = not_monic.R * 2.0;
  EXPECT_FALSE(c.set_parameters(not_monic));
  // The old controller keeps running.
  EXPECT_TRUE(std::isfinite(c.step(50.0, 40.0)));
  EXPECT_THROW(Rst(d.rst, 3), std::invalid_argument);
  design::RstPolynomials bad = d.rst;
  bad.A_aw = poly::Polynomial{1.0, -1.5};  // unstable observer
  EXPECT_THROW(Rst{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::control
