#include "fesctl/ident/preprocess.hpp"

#include <gtest/gtest.h>

namespace fesctl::ident {
namespace {

TEST(Detrend, LinearRemovesAnExactLine) {
  // Hand: x(k) = 3 - 0.5 k is its own least-squares line.
  std::vector<double> x(50);
  for (int k = 0; k < 50; ++k) x[static_cast<std::size_t>(k)] = 3.0 - 0.5 * k;
  const Trend t = fit_trend(x, Detrend::linear);
  EXPECT_NEAR(t.offset, 3.0, 1e-12);
  EXPECT_NEAR(t.slope_per_sample, -0.5, 1e-14);
  for (double r : remove_trend(x, t)) EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(Detrend, HandCaseOnFourPoints) {
  // Hand: x = {1, 3, 2, 6}, k = {0..3}: kbar = 1.5, mean = 3,
  // slope = sum (k - 1.5)(x - 3) / sum (k - 1.5)^2 = (3 + 0 - 0.5 + 4.5) / 5 = 1.4,
  // offset = 3 - 1.4 * 1.5 = 0.9.
  const Trend t = fit_trend({1, 3, 2, 6}, Detrend::linear);
  EXPECT_NEAR(t.slope_per_sample, 1.4, 1e-14);
  EXPECT_NEAR(t.offset, 0.9, 1e-14);
  EXPECT_NEAR(fit_trend({1, 3, 2, 6}, Detrend::mean).offset, 3.0, 1e-15);
  EXPECT_EQ(fit_trend({1, 3, 2, 6}, Detrend::none).offset, 0.0);
}

TEST(Detrend, DatasetDetrendsBothSignals) {
  const Dataset d({1, 2, 3, 4}, {10, 10, 10, 14}, 0.1);
  const DetrendedDataset r = detrend(d, Detrend::mean);
  EXPECT_NEAR(r.data.u()[0], -1.5, 1e-15);
  EXPECT_NEAR(r.data.y()[3], 3.0, 1e-15);
  EXPECT_NEAR(r.output_trend.offset, 11.0, 1e-15);
  EXPECT_EQ(parse_detrend("linear"), Detrend::linear);
  EXPECT_THROW(parse_detrend("quadratic"), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
