#include "fesctl/devices/device_spec.hpp"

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

TEST(DeviceSpec, JoinsARehaStimAndAMotomedWithPlus) {
  const DeviceSpec s = parse_device_spec("rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1");
  EXPECT_EQ(s.kind, DeviceKind::rehastim1);
  EXPECT_EQ(s.port, "/dev/ttyUSB0");
  ASSERT_TRUE(s.motomed.has_value());
  EXPECT_EQ(s.motomed->port, "/dev/ttyUSB1");
  EXPECT_TRUE(s.has_stimulator());
  EXPECT_TRUE(s.has_crank());
  EXPECT_EQ(to_string(s), "rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1");

  // per-device options stay with their device
  const DeviceSpec o = parse_device_spec(
      "rehastim1:/dev/ttyUSB0,ack_timeout_ms=150+motomed:/dev/ttyUSB1,trainer=arms,watchdog_ms=120,ack_timeout_ms=80");
  EXPECT_DOUBLE_EQ(o.rehastim1.ack_timeout_ms, 150.0);
  ASSERT_TRUE(o.motomed.has_value());
  EXPECT_EQ(o.motomed->rehastim2.motomed_trainer, 1);
  EXPECT_DOUBLE_EQ(o.motomed->rehastim2.watchdog_period_ms, 120.0);
  EXPECT_DOUBLE_EQ(o.motomed->rehastim2.ack_timeout_ms, 80.0);
  EXPECT_DOUBLE_EQ(o.rehastim2.ack_timeout_ms, Rehastim2Options{}.ack_timeout_ms);  // not leaked across '+'

  // the plain kinds: which has what
  EXPECT_FALSE(parse_device_spec("rehastim1:/dev/x").has_crank());
  EXPECT_TRUE(parse_device_spec("rehastim2:/dev/x").has_crank());
  const DeviceSpec m = parse_device_spec("motomed:/dev/ttyUSB1,trainer=arms");
  EXPECT_EQ(m.kind, DeviceKind::motomed);
  EXPECT_FALSE(m.has_stimulator());
  EXPECT_TRUE(m.has_crank());
  EXPECT_EQ(m.rehastim2.motomed_trainer, 1);
}

TEST(DeviceSpec, APlusInsideAPortPathStaysInThePath) {
  const DeviceSpec s = parse_device_spec("rehastim1:/dev/serial/by-id/usb-a+b_1+motomed:/dev/c+d");
  EXPECT_EQ(s.port, "/dev/serial/by-id/usb-a+b_1");
  ASSERT_TRUE(s.motomed.has_value());
  EXPECT_EQ(s.motomed->port, "/dev/c+d");
}

TEST(DeviceSpec, ToStringRoundTrips) {
  // property: parse(to_string(parse(t))) has the same text and fields as parse(t)
  for (const char* t : {"sim", "rehastim2:/dev/a", "rehastim2:/dev/a,watchdog_ms=150,ack_timeout_ms=90,trainer=arms",
                        "rehastim1:/dev/a,ack_timeout_ms=150", "motomed:/dev/b,trainer=arms",
                        "rehastim1:/dev/a,ack_timeout_ms=150+motomed:/dev/b,watchdog_ms=100.5,trainer=arms",
                        "rehastim1:/dev/a+motomed:/dev/b"}) {
    const DeviceSpec a = parse_device_spec(t);
    const DeviceSpec b = parse_device_spec(to_string(a));
    EXPECT_EQ(to_string(b), to_string(a)) << t;
    EXPECT_EQ(b.kind, a.kind) << t;
    EXPECT_EQ(b.port, a.port) << t;
    EXPECT_EQ(b.rehastim1.ack_timeout_ms, a.rehastim1.ack_timeout_ms) << t;
    EXPECT_EQ(b.rehastim2.watchdog_period_ms, a.rehastim2.watchdog_period_ms) << t;
    EXPECT_EQ(b.rehastim2.ack_timeout_ms, a.rehastim2.ack_timeout_ms) << t;
    EXPECT_EQ(b.rehastim2.motomed_trainer, a.rehastim2.motomed_trainer) << t;
    ASSERT_EQ(b.motomed.has_value(), a.motomed.has_value()) << t;
    if (a.motomed) {
      EXPECT_EQ(b.motomed->port, a.motomed->port) << t;
      EXPECT_EQ(b.motomed->rehastim2.watchdog_period_ms, a.motomed->rehastim2.watchdog_period_ms) << t;
      EXPECT_EQ(b.motomed->rehastim2.motomed_trainer, a.motomed->rehastim2.motomed_trainer) << t;
    }
  }
  // the written-out form of a non-default option (hand: 150 ms, arms)
  EXPECT_EQ(to_string(parse_device_spec("rehastim1:/a,ack_timeout_ms=150+motomed:/b,trainer=arms")),
            "rehastim1:/a,ack_timeout_ms=150+motomed:/b,trainer=arms");
}

TEST(DeviceSpec, CompositeErrorsNameTheOffendingPart) {
  const std::string own = error_of("rehastim2:/dev/a+motomed:/dev/b");
  EXPECT_NE(own.find("'rehastim2:/dev/a' brings its own MOTOmed"), std::string::npos) << own;
  const std::string second = error_of("rehastim1:/dev/a+rehastim1:/dev/b");
  EXPECT_NE(second.find("must be the crank device motomed:PORT, not 'rehastim1:/dev/b'"), std::string::npos)
      << second;
  const std::string order = error_of("motomed:/dev/b+rehastim1:/dev/a");
  EXPECT_NE(order.find("must be the crank device"), std::string::npos) << order;
  const std::string twice = error_of("motomed:/dev/b+motomed:/dev/c");
  EXPECT_NE(twice.find("'motomed:/dev/b' is not a stimulator"), std::string::npos) << twice;
  const std::string sim = error_of("sim+motomed:/dev/b");
  EXPECT_NE(sim.find("'sim' simulates its own crank"), std::string::npos) << sim;
  const std::string three = error_of("rehastim1:/a+motomed:/b+motomed:/c");
  EXPECT_NE(three.find("3 parts"), std::string::npos) << three;
  const std::string same = error_of("rehastim1:/dev/a+motomed:/dev/a");
  EXPECT_NE(same.find("both parts name the port '/dev/a'"), std::string::npos) << same;
  const std::string missing = error_of("rehastim1:/dev/a+motomed:");
  EXPECT_NE(missing.find("missing serial port path in 'motomed:'"), std::string::npos) << missing;
  const std::string typo = error_of("rehastim1:/dev/a+motomd:/dev/b");
  EXPECT_NE(typo.find("unknown device 'motomd'"), std::string::npos) << typo;
  const std::string option = error_of("rehastim1:/dev/a,trainer=arms+motomed:/dev/b");
  EXPECT_NE(option.find("unknown option 'trainer' for rehastim1"), std::string::npos) << option;
  const std::string range = error_of("rehastim1:/dev/a+motomed:/dev/b,watchdog_ms=5000");
  EXPECT_NE(range.find("motomed:/dev/b,watchdog_ms=5000: Rehastim2Options: watchdog_period_ms = 5000"),
            std::string::npos)
      << range;
}

TEST(DeviceSpec, OpeningTheCompositeNamesTheMissingPort) {
  // the stimulator's port first, then the MOTOmed link's: each error names its port
  try {
    open_devices(parse_device_spec("rehastim1:/nonexistent/ttyUSB8+motomed:/nonexistent/ttyUSB9"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB8"), std::string::npos) << e.what();
  }
  try {
    open_devices(parse_device_spec("motomed:/nonexistent/ttyUSB9"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos) << e.what();
  }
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
