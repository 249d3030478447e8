#include "fesctl/model/transfer_function.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fesctl::model {
namespace {

using ::testing::HasSubstr;

TransferFunction m1() { return TransferFunction(Polynomial{0.0035}, Polynomial{1.0, -0.985}, 3, 0.05); }

TEST(TransferFunction, StepResponseOfM1) {
  // scipy.signal.lfilter([0,0,0,0.0035],[1,-0.985],ones(8))
  const std::vector<double> golden{0.0, 0.0, 0.0, 0.0035, 0.0069475, 0.01034329, 0.01368814, 0.01698282};
  const std::vector<double> y = m1().step_response(8);
  ASSERT_EQ(y.size(), golden.size());
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], golden[k], 5e-9) << k;
}

TEST(TransferFunction, DcGainAndPolesOfSeedModels) {
  // Hand: 0.0035 / (1 - 0.985) = 0.2333 (paper: 0.23 rpm/us); 0.0039/0.032 = 0.121875 (0.12).
  EXPECT_NEAR(m1().dc_gain(), 0.0035 / 0.015, 1e-12);
  const TransferFunction m2(Polynomial{0.0039}, Polynomial{1.0, -0.968}, 3, 0.05);
  EXPECT_NEAR(m2.dc_gain(), 0.121875, 1e-12);
  ASSERT_EQ(m1().poles().size(), 1u);
  EXPECT_NEAR(m1().poles()[0].real(), 0.985, 1e-15);
  EXPECT_TRUE(m1().zeros().empty());
  EXPECT_TRUE(m1().is_stable());
  EXPECT_EQ(m1().delayed_numerator().coefficient_vector(), (std::vector<double>{0, 0, 0, 0.0035}));
}

TEST(TransferFunction, FrequencyResponse) {
  // scipy.signal.freqz([0,0,0,0.0035],[1,-0.985], worN=[2.0*0.05])
  const Complex g = m1().frequency_response(2.0);
  EXPECT_NEAR(g.real(), -0.00348689, 1e-8);
  EXPECT_NEAR(g.imag(), -0.03470898, 1e-8);
  EXPECT_NEAR(m1().frequency_response(0.0).real(), m1().dc_gain(), 1e-12);
}

TEST(TransferFunction, NormalisesDenominator) {
  // scipy.signal.lfilter([0.5,0.2],[2,-1,0.3],[1,0,0,0,0,0])
  const TransferFunction g(Polynomial{0.5, 0.2}, Polynomial{2.0, -1.0, 0.3}, 0, 0.1);
  EXPECT_EQ(g.A()[0], 1.0);
  EXPECT_DOUBLE_EQ(g.A()[1], -0.5);
  const std::vector<double> golden{0.25, 0.225, 0.075, 0.00375, -0.009375, -0.00525};
  const std::vector<double> h = g.impulse_response(6);
  for (std::size_t k = 0; k < h.size(); ++k) EXPECT_NEAR(h[k], golden[k], 1e-15);
  // numpy.roots([1,-0.5,0.15]) = 0.25 +- 0.29580399j
  const std::vector<Complex> p = g.poles();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].imag(), 0.29580399, 1e-8);
  const TransferFunction unstable(Polynomial{1.0}, Polynomial{1.0, -1.2}, 1, 0.1);
  EXPECT_FALSE(unstable.is_stable());
}

TEST(TransferFunction, RejectsBadInput) {
  auto msg = [](auto f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(msg([] { TransferFunction(Polynomial{1.0}, Polynomial{1.0, -0.5}, 1, -0.05); }), HasSubstr("-0.05"));
  EXPECT_THAT(msg([] { TransferFunction(Polynomial{1.0}, Polynomial{1.0, -0.5}, 1, 0.0); }), HasSubstr("Ts_s"));
  EXPECT_THAT(msg([] {
                TransferFunction(Polynomial{1.0}, Polynomial{1.0}, 1, std::numeric_limits<double>::quiet_NaN());
              }),
              HasSubstr("Ts_s"));
  EXPECT_THAT(msg([] { TransferFunction(Polynomial{1.0}, Polynomial{1.0}, -2, 0.05); }), HasSubstr("-2"));
  EXPECT_THAT(msg([] { TransferFunction(Polynomial{1.0}, Polynomial{0.0, 1.0}, 0, 0.05); }), HasSubstr("a_0 = 0"));
  const TransferFunction integ(Polynomial{1.0}, Polynomial{1.0, -1.0}, 1, 0.05);
  EXPECT_THROW((void)integ.dc_gain(), std::domain_error);
  EXPECT_THROW((void)m1().step_response(-1), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::model
