#include "fesctl/model/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "fesctl/model/filter.hpp"

namespace fesctl::model {
namespace {

// D(q^-1) d(k) for k >= deg D must vanish (thesis (2.27)-(2.28)): the internal-model law.
double annihilation_error(const Polynomial& D, const std::function<double(int)>& d, int n) {
  double worst = 0.0;
  for (int k = D.degree(); k < n; ++k) {
    double acc = 0.0;
    for (int i = 0; i <= D.degree(); ++i) acc += D[i] * d(k - i);
    worst = std::max(worst, std::abs(acc));
  }
  return worst;
}

TEST(Disturbance, CoefficientsOfTable22) {
  EXPECT_EQ(constant_disturbance().coefficient_vector(), (std::vector<double>{1, -1}));
  EXPECT_EQ(ramp_disturbance().coefficient_vector(), (std::vector<double>{1, -2, 1}));
  EXPECT_EQ(parabola_disturbance().coefficient_vector(), (std::vector<double>{1, -3, 3, -1}));
  // Hand: ripple at omega = 2 pi rad/s, Ts = 0.05 s: 2 cos(0.1 pi) = 1.9021130325903071.
  const Polynomial s = sinusoid_disturbance(2.0 * std::numbers::pi, 0.05);
  EXPECT_NEAR(s[1], -1.9021130325903071, 1e-15);
  EXPECT_EQ(s[2], 1.0);
  const Polynomial p = periodic_disturbance(75);
  EXPECT_EQ(p.degree(), 75);
  EXPECT_EQ(p[75], -1.0);
  EXPECT_EQ(p[0], 1.0);
}

TEST(Disturbance, AnnihilatesItsSignalClass) {
  EXPECT_LT(annihilation_error(constant_disturbance(), [](int) { return 3.7; }, 50), 1e-15);
  EXPECT_LT(annihilation_error(ramp_disturbance(), [](int k) { return 1.0 + 0.5 * k; }, 50), 1e-12);
  EXPECT_LT(annihilation_error(parabola_disturbance(), [](int k) { return 1.0 - 0.5 * k + 0.02 * k * k; }, 50),
            1e-11);
  const double w = 7.0, Ts = 0.05;
  EXPECT_LT(annihilation_error(sinusoid_disturbance(w, Ts), [&](int k) { return 2.0 * std::sin(w * Ts * k + 0.3); }, 200),
            1e-13);
  EXPECT_LT(annihilation_error(periodic_disturbance(5), [](int k) { return std::vector<double>{1, 4, 2, 8, 5}[k % 5]; }, 60),
            1e-15);
  // And does not annihilate the next class up: a ramp passes 1 - q^-1 as a constant.
  EXPECT_NEAR(annihilation_error(constant_disturbance(), [](int k) { return 0.5 * k; }, 10), 0.5, 1e-15);
}

TEST(Disturbance, RejectsBadInput) {
  EXPECT_THROW(sinusoid_disturbance(-1.0, 0.05), std::invalid_argument);
  EXPECT_THROW(sinusoid_disturbance(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(periodic_disturbance(0), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::model
