#include "fesctl/model/noise_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fesctl/model/disturbance.hpp"

namespace fesctl::model {
namespace {

// Golden: scipy lfilter([0,0.5],[1,-0.8],u) + lfilter([1,0.3],[1,-0.8],e).
TEST(PolynomialModel, ArmaxSimulation) {
  const PolynomialModel m = PolynomialModel::armax(Polynomial{1.0, -0.8}, Polynomial{0.5}, Polynomial{1.0, 0.3}, 1, 0.05);
  EXPECT_EQ(m.structure(), ModelStructure::ARMAX);
  const std::vector<double> y = m.simulate({1, 0, 0, 1, 1}, {0.1, -0.2, 0.05, 0, 0.3});
  const std::vector<double> golden{0.1, 0.41000000000000003, 0.318, 0.2694000000000001, 1.01552};
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], golden[k], 1e-15) << k;
}

// Golden: scipy lfilter([0,0,0,0.0035],[1,-0.985],ones) + lfilter([1,0.5],[1,-0.9],impulse):
// Box-Jenkins as at 2002 eq. (1) with M1 as H_p.
TEST(PolynomialModel, BoxJenkinsSimulation) {
  const PolynomialModel m = PolynomialModel::box_jenkins(Polynomial{0.0035}, Polynomial{1.0, 0.5},
                                                         Polynomial{1.0, -0.9}, Polynomial{1.0, -0.985}, 3, 0.05);
  EXPECT_EQ(m.structure(), ModelStructure::BoxJenkins);
  const std::vector<double> y = m.simulate(std::vector<double>(6, 1.0), {1, 0, 0, 0, 0, 0});
  const std::vector<double> golden{1.0, 1.4, 1.26, 1.1375000000000002, 1.0275475000000003, 0.9288832875000002};
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], golden[k], 1e-15) << k;
  EXPECT_NEAR(m.plant().dc_gain(), 0.0035 / 0.015, 1e-12);
  EXPECT_EQ(m.plant().nk(), 3);
}

// Golden: scipy lfilter([0,1],[1,-0.5],u) + lfilter([1],conv([1,-0.5],[1,-0.2]),e).
TEST(PolynomialModel, ArarxSimulation) {
  const PolynomialModel m = PolynomialModel::ararx(Polynomial{1.0, -0.5}, Polynomial{1.0}, Polynomial{1.0, -0.2}, 1, 0.1);
  EXPECT_EQ(m.structure(), ModelStructure::ARARX);
  const std::vector<double> y = m.simulate(std::vector<double>(6, 1.0), {1, 0, 0, 0, 0, 0});
  const std::vector<double> golden{1.0, 1.7, 1.89, 1.9529999999999998, 1.9781, 1.9893699999999999};
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], golden[k], 1e-15) << k;
  EXPECT_TRUE(approx_equal(m.noise().A(), Polynomial{1.0, -0.7, 0.1}, 1e-15));
}

TEST(PolynomialModel, StructuresOfTable21) {
  const Polynomial A{1.0, -0.9}, B{0.2}, C{1.0, 0.4}, D = constant_disturbance();
  EXPECT_EQ(PolynomialModel::arx(A, B, 1, 0.05).structure(), ModelStructure::ARX);
  EXPECT_EQ(PolynomialModel::ararmax(A, B, C, D, 1, 0.05).structure(), ModelStructure::ARARMAX);
  EXPECT_EQ(PolynomialModel(A, B, C, Polynomial{1.0}, Polynomial{1.0}, 1, 0.05).structure(), ModelStructure::ARMAX);
  EXPECT_EQ(to_string(ModelStructure::BoxJenkins), "BJ");
  // ARX noise path is 1/A.
  EXPECT_TRUE(approx_equal(PolynomialModel::arx(A, B, 1, 0.05).noise().A(), A, 0.0));
}

TEST(PolynomialModel, RejectsBadInput) {
  const Polynomial A{1.0, -0.9}, B{0.2};
  EXPECT_THAT([&] { PolynomialModel::arx(Polynomial{2.0, -0.9}, B, 1, 0.05); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("A = 2")));
  EXPECT_THAT([&] { PolynomialModel::arx(A, B, 1, -0.05); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("-0.05")));
  EXPECT_THROW(PolynomialModel::arx(A, B, -1, 0.05), std::invalid_argument);
  EXPECT_THROW(PolynomialModel::arx(A, B, 1, 0.05).simulate({1.0}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::model
