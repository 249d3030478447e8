#include "fesctl/plants/foot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace fesctl::plants {
namespace {

FootParameters deterministic() {
  FootParameters p;
  p.sensor_noise_std = 0.0;
  p.stride_gain_std = 0.0;
  p.stride_offset_std = 0.0;
  p.fatigue_time_constant_s = 1e9;
  return p;
}

std::vector<double> step_response(VirtualFoot& foot, double u, int samples) {
  std::vector<double> y;
  for (int k = 0; k < samples; ++k) y.push_back(foot.step(u));
  return y;
}

TEST(VirtualFoot, StepResponseIsCloseToTheIdentifiedModel) {
  // (7): q^-10 (1.0494 - 1.0174 q^-1)/(1 - 0.9816 q^-1) jumps to 1.0494 after the delay
  // and creeps to 0.032/0.0184 = 1.739, ratio 1.657. Hand for the foot: the recruitment
  // slope is 1/(0.95 - 0.08) = 1.1494, so a step to u = 0.5 (rho = 0.4828) settles at
  // 1.75 * 0.4828 = 0.8448 and first reaches 0.8448/1.678 = 0.5035.
  VirtualFoot foot(deterministic());
  foot.begin_stride();
  const std::vector<double> y = step_response(foot, 0.5, 500);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(y[static_cast<std::size_t>(k)], 0.0) << k;  // delay
  EXPECT_GT(y[12], 0.2);
  EXPECT_NEAR(y[499], 1.75 * (0.5 - 0.08) / 0.87, 2e-3);
  // The plateau after the fast rise (~0.2 s) is near the fast gain ...
  EXPECT_NEAR(y[20], 0.5035, 0.06);
  // ... and the remainder creeps with time constant ~1.08 s (pole 0.9816 per 20 ms): after
  // 54 samples about 1/e of the gap is left.
  const double gap0 = y[499] - y[25], gap54 = y[499] - y[25 + 54];
  EXPECT_NEAR(gap54 / gap0, std::exp(-1.0), 0.06);
}

TEST(VirtualFoot, RecruitmentThresholdAndSaturation) {
  VirtualFoot below(deterministic());
  EXPECT_EQ(step_response(below, 0.07, 100).back(), 0.0);
  VirtualFoot sat(deterministic()), full(deterministic());
  EXPECT_DOUBLE_EQ(step_response(sat, 0.95, 100).back(), step_response(full, 1.0, 100).back());
  VirtualFoot nan(deterministic());
  EXPECT_EQ(nan.step(std::nan("")), 0.0);
}

TEST(VirtualFoot, FatigueLowersTheAngleAtConstantStimulation) {
  FootParameters p = deterministic();
  p.fatigue_time_constant_s = 200.0;
  VirtualFoot foot(p);
  const std::vector<double> y = step_response(foot, 0.6, 3000);  // 60 s
  EXPECT_LT(foot.fatigue(), 0.9);
  EXPECT_LT(y.back(), y[250] * 0.95);
  // Rest recovers it.
  const double tired = foot.fatigue();
  step_response(foot, 0.0, 3000);
  EXPECT_GT(foot.fatigue(), tired);
}

TEST(VirtualFoot, ACopyReproducesTheSameNoisyFuture) {
  VirtualFoot foot;  // noise and stride variability on
  foot.begin_stride();
  step_response(foot, 0.3, 20);
  VirtualFoot copy = foot;
  const std::vector<double> a = step_response(foot, 0.5, 30);
  const std::vector<double> b = step_response(copy, 0.5, 30);
  EXPECT_EQ(a, b);
}

TEST(VirtualFoot, SensorNoiseAndStrideVariabilityHaveTheirStandardDeviations) {
  FootParameters p;
  p.stride_gain_std = 0.0;
  p.stride_offset_std = 0.0;
  VirtualFoot foot(p);
  double sum = 0.0, sum2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const double y = foot.step(0.0);
    sum += y;
    sum2 += y * y;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.01, 0.0008);
  FootParameters q;
  VirtualFoot strides(q);
  double g = 0.0, g2 = 0.0;
  for (int i = 0; i < 2000; ++i) {
    strides.begin_stride();
    g += strides.stride_gain();
    g2 += strides.stride_gain() * strides.stride_gain();
  }
  EXPECT_NEAR(std::sqrt(g2 / 2000 - (g / 2000) * (g / 2000)), 0.04, 0.004);
}

TEST(VirtualFoot, ParametersAreValidatedByName) {
  FootParameters p;
  p.recruitment_saturation = 0.05;
  try {
    VirtualFoot foot(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recruitment_saturation"), std::string::npos);
  }
  p = FootParameters{};
  p.substeps = 1;
  EXPECT_THROW(VirtualFoot{p}, std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants

namespace fesctl::plants {
namespace {

TEST(VirtualFoot, SigmoidRecruitmentIsTheSmoothstepBlend) {
  // Hand: with sigma = 1, u = u_thr + 0.25 (u_sat - u_thr) recruits 0.25^2 (3 - 0.5) =
  // 0.15625 instead of 0.25; the static angle scales the same way.
  FootParameters p = deterministic();
  FootParameters q = p;
  q.recruitment_sigmoid = 1.0;
  const double u = 0.08 + 0.25 * 0.87;
  VirtualFoot linear(p), sigmoid(q);
  const double y_linear = step_response(linear, u, 600).back();
  const double y_sigmoid = step_response(sigmoid, u, 600).back();
  EXPECT_NEAR(y_sigmoid / y_linear, 0.15625 / 0.25, 1e-3);
  FootParameters bad = p;
  bad.recruitment_sigmoid = 1.5;
  EXPECT_THROW(VirtualFoot{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::plants
