#include "fesctl/ident/filtering.hpp"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "fesctl/ident/statistics.hpp"

namespace fesctl::ident::detail {
namespace {

TEST(Filtering, FirstOrderRecursionByHand) {
  // y = 2 / (1 - 0.5 q^-1) x, x = {1, 0, 0, 1}: y = {2, 1, 0.5, 2.25}.
  const std::vector<double> y = filter({2.0}, {1.0, -0.5}, {1, 0, 0, 1});
  const std::vector<double> expected{2.0, 1.0, 0.5, 2.25};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(y[i], expected[i]);
  EXPECT_EQ(delayed({1, 2, 3}, 2), (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(multiply({1, -1}, {1, 1}), (std::vector<double>{1, 0, -1}));
}

TEST(Filtering, ReflectionKeepsTheSpectrumShape) {
  // C = (1 - 1.25 q^-1)(1 - 0.5 q^-1): the root 1.25 goes to 0.8 (radius 1); the spectrum
  // |C(e^jw)|^2 changes only by the constant factor |1.25|^2.
  const std::vector<double> c = multiply({1, -1.25}, {1, -0.5});
  const std::vector<double> r = reflect_into_disc(c, 1.0);
  EXPECT_NEAR(r[1], -(0.8 + 0.5), 1e-12);
  EXPECT_NEAR(r[2], 0.4, 1e-12);
  EXPECT_LT(max_root_radius(r), 1.0);
  auto mag2 = [](const std::vector<double>& p, double w) {
    std::complex<double> s = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) s += p[i] * std::polar(1.0, -w * static_cast<double>(i));
    return std::norm(s);
  };
  for (double w : {0.1, 0.7, 2.0, 3.0}) EXPECT_NEAR(mag2(c, w) / mag2(r, w), 1.5625, 1e-10);
  EXPECT_EQ(reflect_into_disc({1, -0.5}, 0.99), (std::vector<double>{1, -0.5}));
}

TEST(Statistics, ChiSquareAndNormalQuantilesAgainstScipy) {
  // scipy.stats: chi2.sf(30, 25) = 0.22428900483440378, chi2.sf(5, 3) = 0.1717971442967335,
  // chi2.sf(100, 60) = 0.0009168288614560842, norm.ppf(0.995) = 2.5758293035489004,
  // norm.ppf(0.9995) = 3.2905267314919255.
  EXPECT_NEAR(chi_square_survival(30, 25), 0.22428900483440378, 1e-12);
  EXPECT_NEAR(chi_square_survival(5, 3), 0.1717971442967335, 1e-12);
  EXPECT_NEAR(chi_square_survival(100, 60), 0.0009168288614560842, 1e-14);
  EXPECT_NEAR(two_sided_normal_quantile(0.99), 2.5758293035489004, 1e-10);
  EXPECT_NEAR(two_sided_normal_quantile(0.999), 3.2905267314919255, 1e-10);
}

}  // namespace
}  // namespace fesctl::ident::detail
