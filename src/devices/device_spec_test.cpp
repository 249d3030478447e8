#include "devices/device_spec.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace fesctl::devices {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_device_spec(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DeviceSpec, ParsesTheThreeKindsAndOptions) {
  EXPECT_EQ(parse_device_spec("sim").kind, DeviceKind::sim);
  const DeviceSpec a = parse_device_spec("rehastim2:/dev/ttyUSB0");
  EXPECT_EQ(a.kind, DeviceKind::rehastim2);
  EXPECT_EQ(a.port, "/dev/ttyUSB0");
  EXPECT_EQ(to_string(a), "rehastim2:/dev/ttyUSB0");
  const DeviceSpec b = parse_device_spec("rehastim1:/tmp/pty,ack_timeout_ms=150");
  EXPECT_EQ(b.kind, DeviceKind::rehastim1);
  EXPECT_EQ(b.port, "/tmp/pty");
  EXPECT_DOUBLE_EQ(b.rehastim1.ack_timeout_ms, 150.0);
  const DeviceSpec c = parse_device_spec("rehastim2:/dev/ttyUSB1,watchdog_ms=150,trainer=arms");
  EXPECT_DOUBLE_EQ(c.rehastim2.watchdog_period_ms, 150.0);
  EXPECT_EQ(c.rehastim2.motomed_trainer, 1);
}

TEST(DeviceSpec, ErrorsNameTheOffendingPart) {
  EXPECT_NE(error_of("rehastim3:/dev/x").find("'rehastim3'"), std::string::npos);
  EXPECT_NE(error_of("/dev/ttyUSB0").find("expected sim"), std::string::npos);
  EXPECT_NE(error_of("rehastim2:").find("missing serial port"), std::string::npos);
  EXPECT_NE(error_of("rehastim2:/dev/x,watchdog_ms=abc").find("watchdog_ms=abc"),
            std::string::npos);
  EXPECT_NE(error_of("rehastim2:/dev/x,watchdog_ms=5000").find("watchdog_period_ms = 5000"),
            std::string::npos);
  EXPECT_NE(error_of("rehastim1:/dev/x,trainer=legs").find("unknown option 'trainer'"),
            std::string::npos);
}

TEST(DeviceSpec, OpeningAMissingPortNamesIt) {
  try {
    open_devices(parse_device_spec("rehastim2:/nonexistent/ttyUSB9"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos);
  }
  EXPECT_THROW(open_devices(parse_device_spec("sim")), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::devices
