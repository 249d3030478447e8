// The device-limit check every session with a stimulator goes through (issue 21): limits
// are named by key and refused before any port is opened. The ranges are the devices'
// own (devices/stimulator_range.hpp: RehaStim2 0-130 mA, RehaStim 0-126 mA); the ports
// named here do not exist, so an error about a port means one was tried.
#include "fesctl/sessions/common/stimulation_request.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fesctl/sessions/common/session_devices.hpp"

namespace fesctl::sessions {
namespace {

using Q = devices::StimulationLimit::Quantity;

StimulationRequest within_limits() {
  StimulationRequest r;
  r.limits = {{"safety.max_current_mA", 120.0, Q::current_mA},
              {"safety.max_pulse_width_us", 500.0, Q::pulse_width_us},
              {"stimulation.frequency_Hz", 20.0, Q::frequency_Hz},
              {"stimulation.channel (entries)", 2.0, Q::channel_count}};
  return r;
}

std::string invalid_argument_of(const devices::DeviceSpec& spec, const StimulationRequest& r) {
  try {
    (void)open_hardware_devices(spec, "spec", r);
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("other error: ") + e.what();
  }
  return "no error";
}

TEST(StimulationRequest, OverTheDeviceIsRefusedNamingTheKeyBeforeAnyPort) {
  const devices::DeviceSpec rs2 = devices::parse_device_spec("rehastim2:/nonexistent/no-port");
  StimulationRequest r = within_limits();
  r.limits[0].value = 140.0;
  EXPECT_NE(invalid_argument_of(rs2, r).find(
                "safety.max_current_mA = 140 mA is outside the RehaStim2's range 0-130 mA"),
            std::string::npos)
      << invalid_argument_of(rs2, r);
  const devices::DeviceSpec rs1 =
      devices::parse_device_spec("rehastim1:/nonexistent/a+motomed:/nonexistent/b");
  r.limits[0].value = 128.0;  // within the RehaStim2's range, beyond the RehaStim's 126 mA
  EXPECT_NE(invalid_argument_of(rs1, r).find(
                "safety.max_current_mA = 128 mA is outside the RehaStim's range 0-126 mA"),
            std::string::npos)
      << invalid_argument_of(rs1, r);
  r.limits[0].value = 120.0;
  r.limits[3].value = 9.0;  // channels
  EXPECT_NE(invalid_argument_of(rs2, r).find("stimulation.channel (entries) = 9 channels is outside"),
            std::string::npos)
      << invalid_argument_of(rs2, r);
}

TEST(StimulationRequest, WithinTheDeviceTheCheckPassesAndThePortIsTried) {
  const devices::DeviceSpec rs2 = devices::parse_device_spec("rehastim2:/nonexistent/no-port");
  EXPECT_NO_THROW(within_limits().check_against(rs2));
  // past the check, the port is opened (and is not there): a runtime_error naming it
  try {
    (void)open_hardware_devices(rs2, "rehastim2:/nonexistent/no-port", within_limits());
    FAIL() << "a port that does not exist was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no-port"), std::string::npos) << e.what();
  }
}

TEST(StimulationRequest, PatternLimitsAreNamedByTheirKeys) {
  stim::PatternSettings p;
  stim::ChannelSettings c;
  c.name = "right_quadriceps";
  c.current_mA = 90.0;
  c.limits.max_current_mA = 135.0;
  p.channels = {c};
  StimulationRequest r = within_limits();
  r.add_pattern(p, "pattern.");
  const devices::DeviceSpec rs2 = devices::parse_device_spec("rehastim2:/nonexistent/no-port");
  EXPECT_NE(invalid_argument_of(rs2, r).find(
                "pattern.channel[0].max_current_mA = 135 mA is outside the RehaStim2's range"),
            std::string::npos)
      << invalid_argument_of(rs2, r);
}

TEST(StimulationRequest, ASessionThatStatesNoLimitIsAnInternalError) {
  const devices::DeviceSpec rs2 = devices::parse_device_spec("rehastim2:/nonexistent/no-port");
  for (std::size_t drop = 0; drop < 4; ++drop) {
    StimulationRequest r = within_limits();
    r.limits.erase(r.limits.begin() + static_cast<std::ptrdiff_t>(drop));
    EXPECT_THROW(r.check_against(rs2), std::logic_error) << drop;
    EXPECT_THROW((void)open_hardware_devices(rs2, "spec", r), std::logic_error) << drop;
  }
}

}  // namespace
}  // namespace fesctl::sessions
