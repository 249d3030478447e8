#include "fesctl/ident/order_selection.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

TEST(OrderSelection, ArxRightOrderRanksFirstWrongOrderBelow) {
  PolynomialModel truth;
  truth.A = Polynomial{1.0, -1.5, 0.7};
  truth.B = Polynomial{1.0, 0.5};
  truth.nk = 1;
  truth.Ts_s = 0.05;
  PrbsOptions p;
  p.samples = 3000;
  p.hold_samples = 2;
  const Dataset d = simulate_model(truth, prbs(p), 0.5, 31);
  const auto [est, val] = d.split(0.3);
  OrderSearch search;
  search.structure = ModelStructure::arx;
  search.candidates = order_grid(ModelStructure::arx, ModelOrders{0, 0, 0, 0, 0, 1}, 3, 2);
  ASSERT_EQ(search.candidates.size(), 9u);
  const OrderComparison c = compare_orders(est, val, search);
  ASSERT_EQ(c.ranked.size(), 9u);
  EXPECT_EQ(c.ranked[0].orders.na, 2);
  EXPECT_EQ(c.ranked[0].orders.nb, 1);
  // Akaike's criterion agrees on this record.
  search.rank_by = RankBy::aic;
  const OrderComparison by_aic = compare_orders(est, val, search);
  EXPECT_EQ(by_aic.ranked[0].orders.na, 2);
  EXPECT_EQ(by_aic.ranked[0].orders.nb, 1);
  // Every under-parameterised candidate (na = 1, or nb = 0) ranks below the true order.
  for (std::size_t i = 1; i < c.ranked.size(); ++i) {
    const ModelOrders& o = c.ranked[i].orders;
    if (o.na < 2 || o.nb < 1) {
      EXPECT_LT(c.ranked[i].validation.fit_percent, c.ranked[0].validation.fit_percent - 0.5);
    }
    // A first-order model also predicts clearly worse (na = 3, nb = 0 can mimic b1 there).
    if (o.na == 1) {
      EXPECT_LT(c.ranked[i].validation.prediction_fit_percent, c.ranked[0].validation.prediction_fit_percent - 0.5);
    }
  }
}

TEST(OrderSelection, BoxJenkinsDegFOneTwoThreeAsInSchauer2002Bild9) {
  // Schauer et al. 2002 Bild 9: deg F = 1, 2, 3 with deg B = 1 describe the data about
  // equally well, so deg F = 1 (fewest parameters) is chosen. Truth here has deg F = 1.
  const double Ts = 0.05;
  const double fd = 50.0 / 60.0 * 2.0 * std::numbers::pi;
  const Polynomial D = Polynomial{1.0, -1.0} * Polynomial{1.0, -2.0 * std::cos(fd * Ts), 1.0};
  PolynomialModel truth;
  truth.structure = ModelStructure::bj;
  truth.B = Polynomial{0.002, 0.0015};
  truth.F = Polynomial{1.0, -0.985};
  truth.C = Polynomial{1.0, -0.6};
  truth.D = D;
  truth.nk = 3;
  truth.Ts_s = Ts;
  PrbsOptions p;
  p.samples = 4000;
  p.hold_samples = 50;
  p.amplitude = 60.0;
  p.seed = 5;
  const Dataset raw = simulate_model(truth, prbs(p), 0.05, 17);
  std::vector<double> y = raw.y();
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 2.0 * std::sin(fd * Ts * static_cast<double>(k)) - 0.001 * static_cast<double>(k);
  const Dataset d = detrend(Dataset(raw.u(), y, Ts), Detrend::linear).data;
  const auto [est, val] = d.split(0.3);
  OrderSearch search;
  search.structure = ModelStructure::bj;
  search.pem.fixed_D = D;
  for (int nf = 1; nf <= 3; ++nf) search.candidates.push_back(ModelOrders{0, 1, 1, 0, nf, 3});
  search.validation.prediction_horizon = 20;
  const OrderComparison c = compare_orders(est, val, search);
  ASSERT_EQ(c.ranked.size(), 3u);
  EXPECT_EQ(c.ranked[0].orders.nf, 1);
  // The validation here is a multi-step prediction (horizon 20 = 1 s), as in Bild 9.
  for (const auto& r : c.ranked) EXPECT_GT(r.validation.prediction_fit_percent, 50.0);
}

}  // namespace
}  // namespace fesctl::ident
