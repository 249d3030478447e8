#include "fesctl/plants/foot_swing_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fesctl::plants {
namespace {

TEST(FootSwingGeometry, ToeContactCurveAtHeelStrikeByHand) {
  // Hand: s = 1: h = h_end = 0.03 m, theta_c = -asin(0.03/0.15) = -11.5370 deg,
  // normalised (-11.5370 + 30)/45 = 0.410289.
  const FootSwingGeometry g;
  const std::vector<double> c = g.toe_contact_curve(40);
  EXPECT_NEAR(g.ankle_height_m(1.0), 0.03, 1e-15);
  EXPECT_NEAR(c.back(), (-std::asin(0.2) * 180.0 / std::numbers::pi + 30.0) / 45.0, 1e-12);
  EXPECT_NEAR(c.back(), 0.410289, 1e-6);
}

TEST(FootSwingGeometry, ToesTouchTheGroundExactlyOnTheCurve) {
  // Property: at theta_c the toe height h + l sin(theta) is zero wherever h < l.
  const FootSwingGeometry g;
  for (int k = 1; k <= 40; ++k) {
    const double s = k / 40.0;
    const double h = g.ankle_height_m(s);
    if (h >= g.foot_length_m) continue;
    EXPECT_NEAR(h + g.foot_length_m * std::sin(g.toe_contact_pitch_rad(s)), 0.0, 1e-12);
    EXPECT_NEAR(g.pitch_rad(g.toe_contact_curve(40)[static_cast<std::size_t>(k - 1)]),
                g.toe_contact_pitch_rad(s), 1e-12);
  }
}

TEST(FootSwingGeometry, CurveRisesTowardsHeelStrikeAndStaysBelowTheReference) {
  // The ankle descends towards heel strike, so late in the swing a relaxed foot (0)
  // touches the ground (Bild 1), while the natural reference keeps a margin Delta > 0.
  const FootSwingGeometry g;
  const std::vector<double> c = g.toe_contact_curve(40);
  const std::vector<double> r = SwingReferenceShape{}.samples(40);
  EXPECT_LT(c.front(), -1.0);
  EXPECT_GT(c.back(), 0.3);
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_GE(c[k], c[k - 1]);
  double delta = 1e9;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) delta = std::min(delta, r[k] - c[k + 1]);
  EXPECT_GT(delta, 0.15);  // Delta = min_k r(k) - c(k+1) of §2.2
}

TEST(FootSwingGeometry, ReferenceShapeByHand) {
  const SwingReferenceShape shape;  // start 0.1, peak 0.7 at s = 0.45, end 0.62
  const std::vector<double> r = shape.samples(40);
  EXPECT_NEAR(r[17], 0.7, 1e-12);  // s = 18/40 = 0.45
  EXPECT_NEAR(r[39], 0.62, 1e-12);
  EXPECT_NEAR(r[8], 0.1 + 0.6 * 0.5 * (1 - std::cos(std::numbers::pi * 0.225 / 0.45)), 1e-12);
}

TEST(FootSwingGeometry, BadValuesAreNamed) {
  FootSwingGeometry g;
  g.foot_length_m = 0.0;
  try {
    g.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("foot_length_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace fesctl::plants
