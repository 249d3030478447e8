// The drop-foot session on devices: the calibration adapters of foot_calibration.hpp, the
// checks before a port opens (foot_devices.hpp), and the L_inv experiment of §5.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"
#include "fesctl/sessions/drop_foot/foot_calibration.hpp"
#include "fesctl/sessions/drop_foot/foot_devices.hpp"
#include "fesctl/sessions/drop_foot/simulated_foot_devices.hpp"

namespace fesctl::sessions {
namespace {

DropFootConfig example() { return load_drop_foot_config("examples/drop_foot.toml"); }

TEST(DropFootDevices, CalibrationMapsTheNormalisedUnitsByHand) {
  // By hand (§3): pw = 20 + u (300 - 20): u = 0.5 -> 160 us, u = 1 -> 300 us, u = 0 -> no pulse.
  SimulatedFootWorld world(plants::FootParameters{});
  SimulatedCalibratedFootStimulator device(world, 20.0, 300.0);
  FootCalibration cal;
  CalibratedFootStimulator stim(device, cal, kFootFullScalePulseWidthUs);
  EXPECT_DOUBLE_EQ(stim.pulse_width_us(0.5), 160.0);
  EXPECT_DOUBLE_EQ(stim.pulse_width_us(1.0), 300.0);
  EXPECT_DOUBLE_EQ(stim.pulse_width_us(0.0), 0.0);
  const devices::ChannelPulse half{30.0, 0.5 * kFootFullScalePulseWidthUs, devices::PulseMode::single};
  stim.update(std::span<const devices::ChannelPulse>(&half, 1));
  EXPECT_DOUBLE_EQ(device.last_pulse_width_us(), 160.0);
  EXPECT_DOUBLE_EQ(device.last_current_mA(), 20.0);  // the calibrated 20 mA, whatever the rig asked
  // y = (pitch - min)/(max - min): -30 .. 15 deg, -7.5 deg -> 0.5
  SimulatedFootImu imu(world, -30.0, 15.0);
  NormalisedPitchInput pitch(imu, -30.0, 15.0);
  EXPECT_NEAR(pitch.read().angle_rad, world.last_measurement(), 1e-15);
  EXPECT_THROW(NormalisedPitchInput(imu, 15.0, -30.0), std::invalid_argument);
  FootCalibration inverted;
  inverted.pulse_width_min_us = 300.0;
  EXPECT_THROW(CalibratedFootStimulator(device, inverted, kFootFullScalePulseWidthUs), std::invalid_argument);
}

TEST(DropFootDevices, HardwarePathGivesTheStridesOfTheVirtualFoot) {
  // The session through the adapters (microseconds at 20 mA out, degrees in) on the
  // virtual foot behind device units: the same passes as on the simulated devices.
  DropFootConfig c = example();
  c.strides = 6;
  const DropFootResult direct = run_drop_foot_session(c);

  plants::FootParameters fp = c.foot;
  fp.seed = static_cast<unsigned>(c.seed);
  SimulatedFootWorld world(fp);
  SimulatedCalibratedFootStimulator device(world, c.calibration.pulse_width_min_us,
                                           c.calibration.pulse_width_max_us);
  SimulatedFootImu imu(world, c.geometry.pitch_min_deg, c.geometry.pitch_max_deg);
  CalibratedFootStimulator stim(device, c.calibration, kFootFullScalePulseWidthUs);
  NormalisedPitchInput pitch(imu, c.geometry.pitch_min_deg, c.geometry.pitch_max_deg);
  FootWorldClock clock(world);
  FootDevices d{stim, pitch, clock, &world, "test"};
  const DropFootResult via = run_drop_foot_session(c, d, "");
  ASSERT_EQ(via.strides.size(), direct.strides.size());
  for (std::size_t j = 0; j < via.strides.size(); ++j) {
    EXPECT_EQ(via.strides[j].pass_length, direct.strides[j].pass_length) << j;
    EXPECT_NEAR(via.strides[j].error_l1_measured, direct.strides[j].error_l1_measured, 1e-9) << j;
  }
  EXPECT_NEAR(via.model.fit_percent, direct.model.fit_percent, 1e-6);
}

TEST(DropFootDevices, OnRealDevicesNothingOnlySimulationKnowsIsReported) {
  DropFootConfig c = example();
  c.strides = 3;
  plants::FootParameters fp = c.foot;
  SimulatedFootWorld world(fp);
  SimulatedCalibratedFootStimulator device(world, c.calibration.pulse_width_min_us,
                                           c.calibration.pulse_width_max_us);
  SimulatedFootImu imu(world, c.geometry.pitch_min_deg, c.geometry.pitch_max_deg);
  CalibratedFootStimulator stim(device, c.calibration, kFootFullScalePulseWidthUs);
  NormalisedPitchInput pitch(imu, c.geometry.pitch_min_deg, c.geometry.pitch_max_deg);
  FootWorldClock clock(world);
  FootDevices d{stim, pitch, clock, nullptr, "rehastim2:/dev/x+razor_imu:/dev/y"};  // as on hardware
  const DropFootResult r = run_drop_foot_session(c, d, "");
  EXPECT_FALSE(r.simulated);
  ASSERT_EQ(r.strides.size(), 3u);
  for (const DropFootStride& s : r.strides) {
    EXPECT_TRUE(s.angle_mpl.empty());
    EXPECT_GT(s.pass_length, 0);
  }
  ASSERT_TRUE(r.full_pass_condition.has_value());
  EXPECT_TRUE(r.full_pass_condition->record.has_value());
}

TEST(DropFootDevices, LimitsAndRolesAreCheckedBeforeAnyPortOpens) {
  DropFootConfig c = example();
  const std::string spec = "rehastim1:/nonexistent/stim+razor_imu:/nonexistent/imu";
  c.calibration.pulse_width_max_us = 600.0;  // the RehaStim delivers at most 500 us
  try {
    (void)open_foot_devices(c, spec);
    FAIL() << "accepted 600 us";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.pulse_width_max_us"), std::string::npos) << e.what();
  }
  c = example();
  try {
    (void)open_foot_devices(c, "rehastim1:/nonexistent/stim");
    FAIL() << "accepted a spec without a pitch sensor";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("foot-pitch sensor"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)check_foot_devices(c, spec));
  // everything checked: now the port is opened, and its error names it
  try {
    (void)open_foot_devices(c, spec);
    FAIL() << "opened a missing port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/stim"), std::string::npos) << e.what();
  }
}

// Mean and standard error of the max-pass-length errors of strides from..end.
std::pair<double, double> settled_error(const DropFootResult& r, std::size_t from) {
  std::vector<double> e;
  for (std::size_t j = from; j < r.strides.size(); ++j) e.push_back(r.strides[j].error_l1_mpl);
  const double mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
  double ss = 0.0;
  for (double x : e) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(e.size() - 1) / static_cast<double>(e.size()))};
}

TEST(DropFootDevices, InversionLearningMatrixGivesNoSignificantGainOverDiagonal) {
  // §5: L_inv (designed by min gamma, far smaller gamma than L_diag(0.6)) did not learn
  // significantly better than L_diag in the experiments. On the virtual foot: after the
  // first strides both settle at the level set by the stride-to-stride variation, and
  // L_inv's mean error is not below L_diag's by more than two standard errors (one-sided:
  // the claim is "no gain", a larger gain may pass more noise).
  DropFootConfig diag = example();
  diag.strides = 16;
  DropFootConfig inv = diag;
  inv.learning.learning_matrix = "inversion";
  const DropFootResult rd = run_drop_foot_session(diag);
  const DropFootResult ri = run_drop_foot_session(inv);
  EXPECT_LT(ri.design.gamma, 0.5 * rd.design.gamma);  // the theory promises much more
  const auto [mean_d, se_d] = settled_error(rd, 6);
  const auto [mean_i, se_i] = settled_error(ri, 6);
  EXPECT_GT(mean_i, mean_d - 2.0 * std::hypot(se_d, se_i))
      << "L_diag " << mean_d << " +- " << se_d << ", L_inv " << mean_i << " +- " << se_i;
  EXPECT_GT(rd.full_from_stride(), 0);
}

}  // namespace
}  // namespace fesctl::sessions
