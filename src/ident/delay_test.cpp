#include "fesctl/ident/delay.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"

namespace fesctl::ident {
namespace {

std::vector<double> held_prbs(int n, int hold, std::uint32_t seed) {
  PrbsOptions p;
  p.samples = n;
  p.hold_samples = hold;
  p.mean = 300.0;
  p.amplitude = 60.0;
  p.seed = seed;
  return prbs(p);
}

TEST(Delay, FindsThreeStepsForTheCadenceModel) {
  // Schauer et al. 2002 §4.1 / Table 2 M1: 0.0035 q^-3 / (1 - 0.985 q^-1); nk = 3 found by
  // correlation analysis. PRBS held for 50 samples as in the thesis' Test PRBS.
  PolynomialModel m;
  m.B = Polynomial{0.0035};
  m.A = Polynomial{1.0, -0.985};
  m.nk = 3;
  m.Ts_s = 0.05;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const Dataset d = simulate_model(m, held_prbs(4000, 50, seed), 0.05, 100 + seed);
    const DelayEstimate est = estimate_delay(d);
    EXPECT_EQ(est.nk, 3) << "seed " << seed;
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(est.correlation[static_cast<std::size_t>(k)]), est.bound * 1.5);
  }
}

TEST(Delay, FindsDelaysOneToSixOfASecondOrderPlant) {
  for (int nk = 1; nk <= 6; ++nk) {
    PolynomialModel m;
    m.A = Polynomial{1.0, -1.5, 0.7};
    m.B = Polynomial{1.0, 0.5};
    m.nk = nk;
    m.Ts_s = 0.1;
    const Dataset d = simulate_model(m, held_prbs(2000, 2, 9), 20.0, static_cast<std::uint32_t>(nk));
    EXPECT_EQ(estimate_delay(d).nk, nk);
  }
}

TEST(Delay, NoCorrelationIsAnErrorNamingTheSignals) {
  const std::vector<double> u = held_prbs(1000, 3, 2);
  const Dataset d(u, white_noise(1000, 1.0, 3), 0.05, {"pw", "us"}, {"cadence", "rpm"});
  EXPECT_THAT([&] { estimate_delay(d); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("'cadence'")));
  DelayOptions bad;
  bad.max_delay = -1;
  EXPECT_THROW(estimate_delay(d, bad), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
