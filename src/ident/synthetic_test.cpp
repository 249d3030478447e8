#include "fesctl/ident/synthetic.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace fesctl::ident {
namespace {

TEST(Synthetic, NoiseIsReproducibleWithTheRightVariance) {
  const std::vector<double> a = white_noise(20000, 0.5, 3);
  EXPECT_EQ(a, white_noise(20000, 0.5, 3));
  EXPECT_NE(a, white_noise(20000, 0.5, 4));
  double s = 0.0;
  for (double v : a) s += v * v;
  // Sample variance of 20000 normals: relative std sqrt(2/20000) = 1 %.
  EXPECT_NEAR(s / 20000.0, 0.25, 0.25 * 0.04);
}

TEST(Synthetic, NoiseFreeFirstOrderStepByHand) {
  // y = 0.5 q^-1 / (1 - 0.9 q^-1) u, u = 1: y(k) = 5 (1 - 0.9^k).
  PolynomialModel m;
  m.A = Polynomial{1.0, -0.9};
  m.B = Polynomial{0.5};
  m.nk = 1;
  m.Ts_s = 0.1;
  const Dataset d = simulate_model(m, std::vector<double>(30, 1.0), 0.0, 1);
  for (std::size_t k = 0; k < 30; ++k) EXPECT_NEAR(d.y()[k], 5.0 * (1.0 - std::pow(0.9, static_cast<double>(k))), 1e-12);
  EXPECT_DOUBLE_EQ(d.Ts_s(), 0.1);
}

}  // namespace
}  // namespace fesctl::ident
