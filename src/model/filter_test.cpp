#include "fesctl/model/filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "allocation_counter.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::model {
namespace {

TEST(Filter, MatchesTransferFunctionSimulation) {
  const TransferFunction g(Polynomial{0.5, -0.2}, Polynomial{1.0, -1.2, 0.5}, 2, 0.05);
  std::mt19937 gen(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> u(200);
  for (double& v : u) v = n(gen);
  const std::vector<double> a = g.simulate(u);
  const std::vector<double> b = filter(g.delayed_numerator(), g.A(), u);
  for (std::size_t k = 0; k < u.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-12) << k;
}

// Golden: scipy.signal.lfilter(b, a, x, zi=lfiltic(b, a, y=[0.7,-0.4], x=[0.5,1.5])),
// b = [0.3,0.2,0.1], a = [1,-0.6,0.08], x = [1,2,0,-1,0.5].
TEST(Filter, InitialConditionsFromHistory) {
  const FilterHistory h{{0.5, 1.5}, {0.7, -0.4}};
  const std::vector<double> y =
      filter(Polynomial{0.3, 0.2, 0.1}, Polynomial{1.0, -0.6, 0.08}, {1.0, 2.0, 0.0, -1.0, 0.5}, h);
  const std::vector<double> golden{1.002, 1.3952, 1.25696, 0.5425600000000002, 0.17497920000000008};
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], golden[k], 1e-15) << k;
}

TEST(Filter, NormalisesLeadingDenominator) {
  // 2 y(k) - y(k-1) = x(k): y = 0.5, 0.75, 0.875 for a unit step (hand).
  const std::vector<double> y = filter(Polynomial{1.0}, Polynomial{2.0, -1.0}, {1.0, 1.0, 1.0});
  EXPECT_DOUBLE_EQ(y[0], 0.5);
  EXPECT_DOUBLE_EQ(y[1], 0.75);
  EXPECT_DOUBLE_EQ(y[2], 0.875);
  EXPECT_THROW(filter(Polynomial{1.0}, Polynomial{0.0, 1.0}, {1.0}), std::invalid_argument);
}

TEST(StreamingFilter, SteadyStateStartsSettled) {
  StreamingFilter f(Polynomial{0.0, 0.0, 0.0, 0.0035}, Polynomial{1.0, -0.985});
  ASSERT_TRUE(f.set_steady_state(100.0));
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(f.step(100.0), 100.0 * 0.0035 / 0.015, 1e-12);
  StreamingFilter integ(Polynomial{1.0}, Polynomial{1.0, -1.0});
  EXPECT_FALSE(integ.set_steady_state(1.0));
}

TEST(StreamingFilter, StaticGainAndReset) {
  StreamingFilter f(Polynomial{2.0}, Polynomial{1.0});
  EXPECT_EQ(f.order(), 0);
  EXPECT_EQ(f.step(1.5), 3.0);
  StreamingFilter g(Polynomial{1.0}, Polynomial{1.0, -0.5});
  g.step(1.0);
  g.reset();
  EXPECT_EQ(g.step(0.0), 0.0);
}

TEST(StreamingFilter, StepAllocatesNothing) {
  StreamingFilter f(Polynomial{0.3, 0.2, 0.1}, Polynomial{1.0, -0.6, 0.08});
  const std::vector<double> past{0.5, 1.5};
  double acc = 0.0;
  {
    fesctl::testing::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) acc += f.step(std::sin(0.1 * k));
    f.reset();
    f.set_history(past, past);
    (void)f.set_steady_state(1.0);
    acc += f.step(1.0);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(acc));
}

}  // namespace
}  // namespace fesctl::model
