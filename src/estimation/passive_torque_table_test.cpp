#include "fesctl/estimation/passive_torque_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "allocation_counter.hpp"

namespace fesctl::estimation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(PassiveTorqueTable, BinMeansOfAPassiveTrialMatchTheAnalyticAverage) {
  // Motor moment m_M = -(1 + 2 cos phi) on a dense uniform angle grid: bin k of width w
  // holds the mean of 1 + 2 cos over the bin, 1 + 2 cos(c_k) sin(w/2) / (w/2).
  std::vector<double> phi, m;
  for (int i = 0; i < 36000; ++i) {
    phi.push_back(0.005 + 0.01 * i);
    m.push_back(-(1.0 + 2.0 * std::cos(phi.back() * kDeg)));
  }
  const int bins = 36;
  const auto lut = PassiveTorqueTable::from_passive_trial(phi, m, bins);
  const double w = 2.0 * std::numbers::pi / bins;
  for (int k = 0; k < bins; ++k) {
    const double c = (k + 0.5) * w;
    EXPECT_NEAR(lut.values()[static_cast<std::size_t>(k)], 1.0 + 2.0 * std::cos(c) * std::sin(w / 2) / (w / 2), 1e-6);
  }
}

TEST(PassiveTorqueTable, InterpolatesLinearlyAndPeriodically) {
  const PassiveTorqueTable lut(std::vector<double>{0.0, 1.0, 2.0, 3.0});  // centres 45, 135, 225, 315
  EXPECT_DOUBLE_EQ(lut.lookup(45.0), 0.0);
  EXPECT_DOUBLE_EQ(lut.lookup(90.0), 0.5);
  EXPECT_DOUBLE_EQ(lut.lookup(315.0), 3.0);
  EXPECT_DOUBLE_EQ(lut.lookup(0.0), 1.5);    // midway between 315 (3) and 45 (0)
  EXPECT_DOUBLE_EQ(lut.lookup(360.0), 1.5);
  EXPECT_DOUBLE_EQ(lut.lookup(-45.0), 3.0);
  // (5.29): m_A = -m_M - LUT(phi).
  EXPECT_DOUBLE_EQ(lut.active_torque_Nm(-4.0, 135.0), 3.0);
}

TEST(PassiveTorqueTable, RejectsATrialThatMissesPartOfTheTurn) {
  const std::vector<double> phi{10.0, 20.0, 30.0}, m{1.0, 1.0, 1.0};
  EXPECT_THROW(PassiveTorqueTable::from_passive_trial(phi, m, 8), std::invalid_argument);
  EXPECT_THROW(PassiveTorqueTable::from_passive_trial(phi, std::vector<double>{1.0}, 8), std::invalid_argument);
}

TEST(PassiveTorqueTable, LookupAllocatesNothing) {
  const PassiveTorqueTable lut(std::vector<double>(72, 1.0));
  fesctl::testing::AllocationCounter counter;
  double s = 0.0;
  for (int k = 0; k < 100; ++k) s += lut.active_torque_Nm(0.1 * k, 3.7 * k);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_NEAR(s, -(0.1 * 4950) - 100.0, 1e-9);
}

}  // namespace
}  // namespace fesctl::estimation
