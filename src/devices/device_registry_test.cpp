#include "fesctl/devices/device_registry.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "fesctl/devices/device_check.hpp"

namespace fesctl::devices {
namespace {

// Every folder under src/devices that holds a <name>_kind.cpp is a kind registered under
// that name: a folder whose registration was forgotten fails here. (The test runs in the
// project's source directory, see cmake/FesctlModule.cmake.)
TEST(DeviceRegistry, EveryKindFolderIsRegistered) {
  std::set<std::string> folders;
  for (const auto& entry : std::filesystem::directory_iterator("src/devices")) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    if (std::filesystem::exists(entry.path() / (name + "_kind.cpp"))) folders.insert(name);
  }
  // the scan finds the kinds of today (listed by hand)
  for (const char* k : {"motomed", "rehastim1", "rehastim2", "sim", "razor_imu", "arduino_dial"})
    EXPECT_EQ(folders.count(k), 1u) << k;
  for (const std::string& f : folders) EXPECT_NE(device_registry().find(f), nullptr) << f;
  EXPECT_EQ(builtin_device_kinds().size(), folders.size());
}

// Property: every registered kind's example parses, names the kind first, and its
// canonical text parses back to the same text and parts.
TEST(DeviceRegistry, ListsAndParsesEveryKind) {
  const DeviceRegistry& r = device_registry();
  ASSERT_GE(r.kinds().size(), 4u);
  for (const auto& k : r.kinds()) {
    const DeviceSpec s = r.parse(k->example);
    ASSERT_FALSE(s.parts.empty()) << k->name;
    EXPECT_EQ(s.parts[0].kind, k) << k->example;
    EXPECT_EQ(s.kind, k->name);
    const DeviceSpec back = r.parse(to_string(s));
    EXPECT_EQ(to_string(back), to_string(s)) << k->example;
    ASSERT_EQ(back.parts.size(), s.parts.size());
    for (std::size_t i = 0; i < s.parts.size(); ++i) EXPECT_EQ(back.parts[i].options, s.parts[i].options);
    EXPECT_TRUE(k->describe) << k->name;
    EXPECT_FALSE(k->describe(s.parts[0]).empty()) << k->name;
    EXPECT_NE(r.synopsis().find(k->name), std::string::npos);
  }
  EXPECT_EQ(r.synopsis(),
            "sim, rehastim2:PORT, rehastim1:PORT, motomed:PORT, razor_imu:PORT, arduino_dial:PORT");
}

TEST(DeviceRegistry, RefusesBrokenRegistrations) {
  DeviceRegistry r;
  DeviceKindInfo k;
  k.name = "probe";
  k.brings_crank = true;
  r.add(k);
  EXPECT_THROW(r.add(k), std::logic_error);  // twice
  DeviceKindInfo nothing;
  nothing.name = "nothing";
  EXPECT_THROW(r.add(nothing), std::logic_error);  // neither stimulator, crank, pitch sensor nor dial
  DeviceKindInfo dial_only;
  dial_only.name = "dial-only";
  dial_only.brings_dial = true;
  EXPECT_NO_THROW(r.add(dial_only));
  DeviceKindInfo upper = k;
  upper.name = "Probe2";
  EXPECT_THROW(r.add(upper), std::logic_error);
  DeviceKindInfo no_default = k;
  no_default.name = "probe3";
  no_default.options = {{"gain", "", {}, ""}};
  EXPECT_THROW(r.add(no_default), std::logic_error);
}

// A kind registered only in a local registry: the grammar is the registry's, not a fixed
// list (canonical numbers, choices, defaults left out, portless kinds joined with '+').
TEST(DeviceRegistry, ANewKindIsParsedByTheGenericGrammar) {
  DeviceRegistry r;
  DeviceKindInfo stim;
  stim.name = "teststim";
  stim.brings_stimulator = true;
  stim.options = {{"gain", "", {}, "1"}, {"side", "", {"left", "right"}, "left"}};
  r.add(stim);
  DeviceKindInfo crank;
  crank.name = "virtual-crank";
  crank.takes_port = false;
  crank.brings_crank = true;
  r.add(crank);
  const DeviceSpec s = r.parse("teststim:/dev/a+b,gain=1.0,side=right+virtual-crank");
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[0].port, "/dev/a+b");
  // a gain equal to the default is left out; side in the kind's order
  EXPECT_EQ(to_string(s), "teststim:/dev/a+b,side=right+virtual-crank");
  EXPECT_EQ(s.parts[0].option("gain"), "1");
  EXPECT_DOUBLE_EQ(r.parse("teststim:/x,gain=2.50").parts[0].number("gain"), 2.5);
  EXPECT_EQ(to_string(r.parse("teststim:/x,gain=2.50")), "teststim:/x,gain=2.5");
  EXPECT_TRUE(s.has_stimulator() && s.has_crank());
  EXPECT_THROW(r.parse("sim"), std::invalid_argument);  // not in this registry
  // an option given twice is refused, not "the last one wins"
  EXPECT_THROW(r.parse("teststim:/x,gain=2.50,gain=1.0"), std::invalid_argument);
  EXPECT_THROW(s.parts[0].option("nope"), std::logic_error);
}

// `devices check` takes the same specs as a session: the registry parses both, and every
// part of every kind's example gets a report (the ports do not exist here: each hardware
// part fails at "open port" naming its port; sim has nothing to test and passes).
TEST(DeviceRegistry, DevicesCheckAcceptsEverySessionSpec) {
  for (const auto& k : device_registry().kinds()) {
    DeviceSpec s = parse_device_spec(k->example);
    for (DevicePart& p : s.parts) {
      if (!p.port.empty()) p.port = "/nonexistent/" + k->name + p.port.substr(p.port.rfind('/') + 1);
    }
    const std::vector<DeviceCheckReport> reports = run_device_check(s, DeviceCheckSettings{});
    ASSERT_EQ(reports.size(), s.parts.size()) << k->example;
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const DeviceCheckReport& rep = reports[i];
      EXPECT_EQ(rep.part, s.parts[i].text());
      ASSERT_FALSE(rep.steps.empty()) << rep.part;
      if (s.parts[i].kind->self_test) {
        EXPECT_FALSE(rep.passed) << rep.part;
        EXPECT_NE(rep.steps[0].detail.find(s.parts[i].port), std::string::npos) << rep.steps[0].detail;
      } else {
        EXPECT_TRUE(rep.passed) << rep.part;
        EXPECT_EQ(rep.protocol, "none");
      }
    }
  }
  // the older --port/--protocol form is the spec rehastim2:PORT / rehastim1:PORT
  DeviceCheckOptions o;
  o.port = "/dev/x";
  EXPECT_EQ(o.spec_text(), "rehastim2:/dev/x");
  o.protocol = 1;
  EXPECT_EQ(o.spec_text(), "rehastim1:/dev/x");
  o.protocol = 3;
  EXPECT_THROW((void)o.spec_text(), std::invalid_argument);
  EXPECT_THROW(run_device_check(parse_device_spec("sim"), DeviceCheckSettings{0.0, 0.0, 9}), std::invalid_argument);
}

TEST(DeviceRegistry, ChannelListChecksBeforeOpening) {
  ChannelListConfig c;
  for (int i = 0; i < 4; ++i) c.active[static_cast<std::size_t>(i)] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 5.0;  // (5.30): 4 channels on module A need t2 >= 1.5 * 4 = 6 ms
  EXPECT_THROW(parse_device_spec("rehastim1:/dev/a+motomed:/dev/b").check_channel_list(c), std::invalid_argument);
  EXPECT_NO_THROW(parse_device_spec("sim").check_channel_list(c));
  c.group_period_ms = 6.0;
  EXPECT_NO_THROW(parse_device_spec("rehastim1:/dev/a+motomed:/dev/b").check_channel_list(c));
}

}  // namespace
}  // namespace fesctl::devices
