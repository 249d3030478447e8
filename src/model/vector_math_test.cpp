#include "fesctl/model/vector_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace fesctl::model {
namespace {

// Distance in units in the last place between two finite doubles of one sign.
std::int64_t ulps(double a, double b) {
  std::int64_t ia = 0, ib = 0;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}

// Second method: std::log10 and std::atan2 element by element (glibc's scalar libm, within
// 2 ulp of exact); libmvec is documented within 4 ulp, so the two agree within 6. The inputs
// span the dB range of a frequency response (|H|^2 from 1e-300 to 1e300) and every quadrant;
// odd lengths exercise the scalar tail.
TEST(VectorMath, Log10AgreesWithTheScalarLibrary) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0), mantissa(1.0, 10.0);
  std::vector<double> x(10001), out(x.size());
  for (double& v : x) v = mantissa(rng) * std::pow(10.0, exponent(rng));
  log10_each(x, out);
  std::int64_t worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ref = std::log10(x[i]);
    ASSERT_EQ(std::signbit(out[i]), std::signbit(ref)) << x[i];
    worst = std::max(worst, ulps(out[i], ref));
  }
  EXPECT_LE(worst, 6);
}

TEST(VectorMath, Atan2AgreesWithTheScalarLibraryInEveryQuadrant) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  std::vector<double> y(9999), x(y.size()), out(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    y[i] = coord(rng);
    x[i] = coord(rng);
  }
  y[0] = 1e-12;  // near the positive real axis, as a phase near 0
  x[1] = -1e-12;
  atan2_each(y, x, out);
  double worst = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double ref = std::atan2(y[i], x[i]);
    worst = std::max(worst, std::abs(out[i] - ref) / std::abs(ref));
  }
  EXPECT_LE(worst, 6.0 * std::numeric_limits<double>::epsilon());
}

// The values a frequency response can meet at its edges: what std:: gives.
TEST(VectorMath, SpecialValuesAsTheScalarLibrary) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> x = {0.0, 1.0, 10.0, inf, -1.0, nan};
  std::vector<double> out(x.size());
  log10_each(x, out);
  EXPECT_EQ(out[0], -inf);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 1.0);
  EXPECT_EQ(out[3], inf);
  EXPECT_TRUE(std::isnan(out[4]));
  EXPECT_TRUE(std::isnan(out[5]));
  const std::vector<double> ys = {0.0, 0.0, 1.0, -1.0, 0.0, nan}, xs = {1.0, -1.0, 0.0, 0.0, 0.0, 1.0};
  std::vector<double> a(ys.size());
  atan2_each(ys, xs, a);
  for (std::size_t i = 0; i + 1 < ys.size(); ++i) EXPECT_EQ(a[i], std::atan2(ys[i], xs[i])) << i;
  EXPECT_TRUE(std::isnan(a[5]));
}

}  // namespace
}  // namespace fesctl::model
