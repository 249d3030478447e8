#include "fesctl/plants/seeded_random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fesctl::plants {
namespace {

TEST(SeededRandom, SplitMix64ReferenceValues) {
  // Reference: SplitMix64 of Steele, Lea & Flood with state 0 (python: the same three
  // xor-shift-multiply steps on 0x9E3779B97F4A7C15 * k, k = 1, 2).
  SeededRandom r(0);
  EXPECT_EQ(r.next_bits(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(r.next_bits(), 0x6E789E6AA1B965F4ULL);
}

TEST(SeededRandom, NormalDeviatesHaveUnitVariance) {
  SeededRandom r(123);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);              // 4.5 standard errors
  EXPECT_NEAR(s2 / n, 1.0, 0.015);
  SeededRandom a(5), b(5);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.normal(), b.normal());
}

}  // namespace
}  // namespace fesctl::plants
