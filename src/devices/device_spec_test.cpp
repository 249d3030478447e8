#include "fesctl/devices/device_spec.hpp"

#include "fesctl/devices/rehastim2/sm2_link_options.hpp"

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
  EXPECT_DOUBLE_EQ(b.parts.at(0).number("ack_timeout_ms"), 150.0);
  const DeviceSpec c = parse_device_spec("rehastim2:/dev/ttyUSB1,watchdog_ms=150,trainer=arms");
  const Rehastim2Options link = sm2_link_settings(c.parts.at(0));
  EXPECT_DOUBLE_EQ(link.watchdog_period_ms, 150.0);
  EXPECT_EQ(link.motomed_trainer, 1);
  // unset options read as the drivers' defaults
  EXPECT_DOUBLE_EQ(link.ack_timeout_ms, Rehastim2Options{}.ack_timeout_ms);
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

TEST(DeviceSpec, RefusesAnOptionGivenTwiceAndNonDecimalValues) {
  EXPECT_NE(error_of("rehastim2:/dev/x,watchdog_ms=150,watchdog_ms=200")
                .find("'watchdog_ms' of rehastim2 is given twice"),
            std::string::npos);
  for (const char* v : {"nan", "inf", "0x96", ""}) {
    EXPECT_NE(error_of(std::string("rehastim2:/dev/x,watchdog_ms=") + v).find("is not a number"),
              std::string::npos)
        << v;
  }
}

TEST(DeviceSpec, ChecksLimitsAgainstTheStimulatorsRange) {
  // RehaStim2: 0-130 mA, 0-500 us, 125 Hz, 8 channels (sm2_messages.hpp); the simulated
  // stimulator declares no range, so nothing is refused for it.
  using Q = StimulationLimit::Quantity;
  const DeviceSpec rs2 = parse_device_spec("rehastim2:/dev/ttyUSB0");
  EXPECT_NO_THROW(rs2.check_stimulation_limits({{"safety.max_current_mA", 130, Q::current_mA},
                                                {"safety.max_pulse_width_us", 500, Q::pulse_width_us},
                                                {"stimulation.frequency_Hz", 125, Q::frequency_Hz},
                                                {"stimulation.channel (entries)", 8, Q::channel_count}}));
  try {
    rs2.check_stimulation_limits({{"safety.max_current_mA", 140, Q::current_mA}});
    FAIL() << "140 mA accepted for a RehaStim2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "safety.max_current_mA = 140 mA is outside the RehaStim2's range 0-130 mA"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(rs2.check_stimulation_limits({{"x", 501, Q::pulse_width_us}}), std::invalid_argument);
  EXPECT_THROW(rs2.check_stimulation_limits({{"x", 9, Q::channel_count}}), std::invalid_argument);
  const DeviceSpec rs1 = parse_device_spec("rehastim1:/dev/ttyUSB0");
  EXPECT_THROW(rs1.check_stimulation_limits({{"x", 128, Q::current_mA}}), std::invalid_argument);  // 0-126 mA
  EXPECT_NO_THROW(parse_device_spec("sim").check_stimulation_limits({{"x", 140, Q::current_mA}}));
}

TEST(DeviceSpec, JoinsARehaStimAndAMotomedWithPlus) {
  const DeviceSpec s = parse_device_spec("rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1");
  EXPECT_EQ(s.kind, DeviceKind::rehastim1);
  EXPECT_EQ(s.port, "/dev/ttyUSB0");
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[1].kind->name, DeviceKind::motomed);
  EXPECT_EQ(s.parts[1].port, "/dev/ttyUSB1");
  EXPECT_TRUE(s.has_stimulator());
  EXPECT_TRUE(s.has_crank());
  EXPECT_EQ(to_string(s), "rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1");

  // per-device options stay with their device
  const DeviceSpec o = parse_device_spec(
      "rehastim1:/dev/ttyUSB0,ack_timeout_ms=150+motomed:/dev/ttyUSB1,trainer=arms,watchdog_ms=120,ack_timeout_ms=80");
  EXPECT_DOUBLE_EQ(o.parts.at(0).number("ack_timeout_ms"), 150.0);
  ASSERT_EQ(o.parts.size(), 2u);
  const Rehastim2Options link = sm2_link_settings(o.parts[1]);
  EXPECT_EQ(link.motomed_trainer, 1);
  EXPECT_DOUBLE_EQ(link.watchdog_period_ms, 120.0);
  EXPECT_DOUBLE_EQ(link.ack_timeout_ms, 80.0);
  EXPECT_EQ(o.parts[0].options.size(), 1u);  // not leaked across '+'

  // the plain kinds: which has what
  EXPECT_FALSE(parse_device_spec("rehastim1:/dev/x").has_crank());
  EXPECT_TRUE(parse_device_spec("rehastim2:/dev/x").has_crank());
  const DeviceSpec m = parse_device_spec("motomed:/dev/ttyUSB1,trainer=arms");
  EXPECT_EQ(m.kind, DeviceKind::motomed);
  EXPECT_FALSE(m.has_stimulator());
  EXPECT_TRUE(m.has_crank());
  EXPECT_EQ(sm2_link_settings(m.parts.at(0)).motomed_trainer, 1);
}

TEST(DeviceSpec, APlusInsideAPortPathStaysInThePath) {
  const DeviceSpec s = parse_device_spec("rehastim1:/dev/serial/by-id/usb-a+b_1+motomed:/dev/c+d");
  EXPECT_EQ(s.port, "/dev/serial/by-id/usb-a+b_1");
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[1].port, "/dev/c+d");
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
    ASSERT_EQ(b.parts.size(), a.parts.size()) << t;
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      EXPECT_EQ(b.parts[i].kind, a.parts[i].kind) << t;
      EXPECT_EQ(b.parts[i].port, a.parts[i].port) << t;
      EXPECT_EQ(b.parts[i].options, a.parts[i].options) << t;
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
  EXPECT_NE(second.find("'rehastim1:/dev/a' and 'rehastim1:/dev/b' are both stimulators"), std::string::npos)
      << second;
  const std::string order = error_of("motomed:/dev/b+rehastim1:/dev/a");
  EXPECT_NE(order.find("'motomed:/dev/b' is not a stimulator; write the stimulator first"), std::string::npos)
      << order;
  const std::string twice = error_of("motomed:/dev/b+motomed:/dev/c");
  EXPECT_NE(twice.find("'motomed:/dev/b' is a crank device already"), std::string::npos) << twice;
  const std::string sim = error_of("sim+motomed:/dev/b");
  EXPECT_NE(sim.find("'sim' simulates its own crank"), std::string::npos) << sim;
  const std::string three = error_of("rehastim1:/a+motomed:/b+motomed:/c");
  EXPECT_NE(three.find("drop '+motomed:/c'"), std::string::npos) << three;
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
  const std::string choice = error_of("motomed:/dev/b,trainer=feet");
  EXPECT_NE(choice.find("trainer=feet (legs or arms)"), std::string::npos) << choice;
  const std::string port = error_of("sim:/dev/x");
  EXPECT_NE(port.find("'sim' takes no port"), std::string::npos) << port;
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
