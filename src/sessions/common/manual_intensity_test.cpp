// The manual intensity from a dial (seed 000 §2.1, thesis §5.6): it never exceeds the
// limits, whatever the dial reports, and it drives the ergometer sessions.
#include "fesctl/sessions/common/manual_intensity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fesctl/devices/input_devices.hpp"
#include "fesctl/runtime/safety_supervisor.hpp"
#include "fesctl/sessions/ergometer_training/ergometer_training_config.hpp"
#include "fesctl/sessions/ergometer_training/ergometer_training_session.hpp"

namespace fesctl::sessions {
namespace {

TEST(ManualIntensity, DialIsClampedToItsFullScale) {
  // By hand: clamp(dial, 0, 1) * 400 us, 0 before start_s and for a non-finite reading.
  devices::SettableDial dial(0.25);
  const DialIntensity pw(dial, 400.0, 2.0);
  EXPECT_DOUBLE_EQ(pw.pulse_width_us(1.9), 0.0);
  EXPECT_DOUBLE_EQ(pw.pulse_width_us(2.0), 100.0);
  dial.set(3.0);  // a broken or mis-scaled dial
  EXPECT_DOUBLE_EQ(pw.pulse_width_us(5.0), 400.0);
  dial.set(-0.5);
  EXPECT_DOUBLE_EQ(pw.pulse_width_us(5.0), 0.0);
  dial.set(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(pw.pulse_width_us(5.0), 0.0);
  EXPECT_THROW(DialIntensity(dial, 0.0), std::invalid_argument);
}

TEST(ManualIntensity, TheSafetyLayerLimitsAnyDialSetting) {
  // Property: for dial readings over [-1, 3] and a full scale above the channel limit
  // (800 us vs 500 us), the supervisor's limited command never exceeds the limit.
  runtime::SafetyLimits limits;
  limits.max_pulse_width_us = 500.0;
  runtime::SafetySupervisor supervisor(limits);
  devices::SettableDial dial;
  const DialIntensity pw(dial, 800.0);
  long above = 0;
  for (int i = 0; i <= 400; ++i) {
    dial.set(-1.0 + 0.01 * i);
    const double commanded = pw.pulse_width_us(1.0);
    above += commanded > limits.max_pulse_width_us ? 1 : 0;
    const double sent = supervisor.limit_command(commanded, 0.02 * i);
    EXPECT_GE(sent, 0.0);
    EXPECT_LE(sent, limits.max_pulse_width_us);
  }
  EXPECT_GT(above, 0);  // the clamp was exercised
  EXPECT_EQ(supervisor.clamp_count(), above);
  EXPECT_FALSE(supervisor.stopped());
}

TEST(ManualIntensity, SessionDevicesAreSimWithAnOptionalDial) {
  EXPECT_EQ(open_session_dial("sim", "ergometer-isokinetic"), nullptr);
  EXPECT_THROW(open_session_dial("rehastim2:/dev/x", "ergometer-isokinetic"), std::invalid_argument);
  try {
    (void)open_session_dial("sim+arduino_dial:/nonexistent/dial", "ergometer-isokinetic");
    FAIL() << "opened a missing dial";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dial"), std::string::npos) << e.what();
  }
}

TEST(ManualIntensity, IsokineticSessionTakesItsIntensityFromTheDial) {
  // The dial turned beyond its range: the pulse width stays at the loop's limit; the dial
  // at the file's setting (300 of 500 us = 0.6) gives the file's pulse width.
  IsokineticConfig c = load_isokinetic_config("examples/ergometer_isokinetic.toml");
  c.passive_s = 12.0;  // past the EKF's settling (5 s) for the passive-torque table
  c.settle_s = 2.0;
  c.duration_s = 16.0;
  devices::SettableDial dial(3.0);
  const IsokineticResult high = run_isokinetic(c, &dial);
  ASSERT_FALSE(high.trace.pulse_width_us.empty());
  const double pw_max = *std::max_element(high.trace.pulse_width_us.begin(), high.trace.pulse_width_us.end());
  EXPECT_DOUBLE_EQ(pw_max, c.loop.max_pulse_width_us);
  dial.set(c.pulse_width_us / c.loop.max_pulse_width_us);
  const IsokineticResult same = run_isokinetic(c, &dial);
  EXPECT_NEAR(same.trace.pulse_width_us.back(), c.pulse_width_us, 1e-9);
  EXPECT_DOUBLE_EQ(same.trace.pulse_width_us.front(), 0.0);  // passive phase first
}

}  // namespace
}  // namespace fesctl::sessions
