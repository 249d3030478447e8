#include "fesctl/ident/dataset.hpp"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fesctl::ident {
namespace {

using ::testing::HasSubstr;

TEST(Dataset, KeepsSignalsSampleTimeAndNames) {
  const Dataset d({1, 2, 3}, {4, 5, 6}, 0.05, {"pulse_width", "us"}, {"cadence", "rpm"});
  EXPECT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d.Ts_s(), 0.05);
  EXPECT_DOUBLE_EQ(d.duration_s(), 0.15);
  EXPECT_EQ(d.input().unit, "us");
  EXPECT_EQ(d.output().name, "cadence");
}

TEST(Dataset, RejectsBadInputNamingTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    Dataset({1, nan, 3}, {1, 2, 3}, 0.05, {"pw", ""});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'pw'"));
    EXPECT_THAT(e.what(), HasSubstr("sample 1"));
  }
  EXPECT_THROW(Dataset({1, 2}, {1, 2, 3}, 0.05), std::invalid_argument);
  EXPECT_THROW(Dataset({1}, {1}, 0.05), std::invalid_argument);
  try {
    Dataset({1, 2}, {1, 2}, -0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("-0.1"));
  }
}

TEST(Dataset, SliceSplitAndTransient) {
  std::vector<double> u(100), y(100);
  for (int k = 0; k < 100; ++k) {
    u[static_cast<std::size_t>(k)] = k;
    y[static_cast<std::size_t>(k)] = -k;
  }
  const Dataset d(u, y, 0.02);
  const auto [est, val] = d.split(0.3);
  EXPECT_EQ(est.size(), 70u);
  EXPECT_EQ(val.size(), 30u);
  EXPECT_DOUBLE_EQ(val.u().front(), 70.0);
  // Schauer thesis §5.7.3 drops the first second: 1 s / 0.02 s = 50 samples.
  const Dataset cut = d.without_transient(1.0);
  EXPECT_EQ(cut.size(), 50u);
  EXPECT_DOUBLE_EQ(cut.y().front(), -50.0);
  EXPECT_THROW(d.without_transient(2.0), std::invalid_argument);
  EXPECT_THROW(d.split(1.0), std::invalid_argument);
  EXPECT_THROW(d.slice(5, 5), std::invalid_argument);
  EXPECT_THROW(d.slice(0, 101), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident
