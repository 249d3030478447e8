#include "fesctl/config/toml_reader.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "test_output_dir.hpp"

namespace fesctl::config {
namespace {

// Expected values below are read off the TOML text by hand; messages are the documented
// shape "<source>:<line>: <full.key> = <value>: <why>" with the line counted in the text.

// The message of the std::invalid_argument thrown by f ("" if none is thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TomlReader, EveryGetterReadsItsValue) {
  const toml::table root = parse_toml_text(R"(
x = 2.5
n = 3
on = true
name = "S1"
mode = "doublet"
den = [1, -0.985]
steps = [[20, 60], [40.5, 40]]
)",
                                           "t.toml");
  TomlReader r(root, "", "t.toml");
  EXPECT_EQ(r.number("x", 0.0), 2.5);
  EXPECT_EQ(r.number("n", 0.0), 3.0);  // an integer is a number too
  EXPECT_EQ(r.required_number("x"), 2.5);
  EXPECT_EQ(r.integer("n", 0), 3);
  EXPECT_EQ(r.integer<std::int64_t>("n", 0), std::int64_t{3});
  EXPECT_EQ(r.required_integer<int>("n"), 3);
  EXPECT_TRUE(r.boolean("on", false));
  EXPECT_EQ(r.string("name", ""), "S1");
  EXPECT_EQ(r.required_string("name"), "S1");
  EXPECT_EQ(r.choice("mode", "single", {"single", "doublet", "triplet"}), "doublet");
  EXPECT_EQ(r.required_choice("mode", {"single", "doublet"}), "doublet");
  ASSERT_TRUE(r.numbers("den").has_value());
  EXPECT_EQ(*r.numbers("den"), (std::vector<double>{1.0, -0.985}));
  EXPECT_EQ(r.required_numbers("den"), (std::vector<double>{1.0, -0.985}));
  const auto steps = r.pairs("steps");
  ASSERT_TRUE(steps.has_value());
  ASSERT_EQ(steps->size(), 2u);
  EXPECT_EQ((*steps)[1], (std::pair<double, double>{40.5, 40.0}));
  EXPECT_TRUE(r.has("x"));
  ASSERT_NE(r.value("x"), nullptr);
  EXPECT_TRUE(r.value("x")->is_floating_point());
  EXPECT_NO_THROW(r.finish());
}

TEST(TomlReader, AbsentKeysTakeTheirFallbacks) {
  const toml::table root = parse_toml_text("", "t.toml");
  TomlReader r(root, "", "t.toml");
  EXPECT_EQ(r.number("x", 7.5), 7.5);
  EXPECT_EQ(r.integer("n", -4), -4);
  EXPECT_FALSE(r.boolean("on", false));
  EXPECT_EQ(r.string("name", "S2"), "S2");
  EXPECT_EQ(r.choice("mode", "single", {"single", "doublet"}), "single");
  EXPECT_FALSE(r.numbers("den").has_value());
  EXPECT_FALSE(r.pairs("steps").has_value());
  EXPECT_EQ(r.value("x"), nullptr);
  EXPECT_FALSE(r.has("x"));
  TomlReader sub = r.table("design");  // absent table: every key falls back
  EXPECT_EQ(sub.number("rho", 0.1), 0.1);
  EXPECT_TRUE(r.tables("channel").empty());
  EXPECT_NO_THROW(sub.finish());
  EXPECT_NO_THROW(r.finish());
}

TEST(TomlReader, WrongTypesNameFileLineKeyAndValue) {
  const toml::table root = parse_toml_text(R"(seed = "one"
[prbs]
duration_s = "long"
register_bits = 4.5
on = 1
name = 3
mode = "quadruplet"
den = [1, "a"]
empty = []
steps = [[1, 2, 3]]
sub = 5
channel = 1
big = 3000000000
inf_value = inf
)",
                                           "t.toml");
  TomlReader r(root, "", "t.toml");
  TomlReader p = r.table("prbs");
  EXPECT_EQ(error_of([&] { r.number("seed", 0.0); }), "t.toml:1: seed = 'one': must be a number");
  EXPECT_EQ(error_of([&] { p.number("duration_s", 0.0); }), "t.toml:3: prbs.duration_s = 'long': must be a number");
  EXPECT_EQ(error_of([&] { p.integer("register_bits", 0); }), "t.toml:4: prbs.register_bits = 4.5: must be an integer");
  EXPECT_EQ(error_of([&] { p.boolean("on", false); }), "t.toml:5: prbs.on = 1: must be true or false");
  EXPECT_EQ(error_of([&] { p.string("name", ""); }), "t.toml:6: prbs.name = 3: must be a string");
  EXPECT_EQ(error_of([&] { p.choice("mode", "single", {"single", "doublet"}); }),
            "t.toml:7: prbs.mode = 'quadruplet': must be one of \"single\", \"doublet\"");
  EXPECT_EQ(error_of([&] { p.numbers("den"); }), "t.toml:8: prbs.den[1] = 'a': must be a finite number");
  EXPECT_EQ(error_of([&] { p.numbers("empty"); }), "t.toml:9: prbs.empty = (array): must be a non-empty array of numbers");
  EXPECT_EQ(error_of([&] { p.pairs("steps"); }),
            "t.toml:10: prbs.steps = (array): element 0 must be a [time_s, value] pair");
  EXPECT_EQ(error_of([&] { p.table("sub"); }), "t.toml:11: prbs.sub = 5: must be a table");
  EXPECT_EQ(error_of([&] { p.tables("channel"); }), "t.toml:12: prbs.channel = 1: must be an array of tables [[prbs.channel]]");
  // 3e9 does not fit an int (max 2147483647) but does fit an int64.
  EXPECT_EQ(error_of([&] { p.integer("big", 0); }),
            "t.toml:13: prbs.big = 3000000000: must be an integer in [-2147483648, 2147483647]");
  EXPECT_EQ(p.integer<std::int64_t>("big", 0), std::int64_t{3000000000});
  EXPECT_EQ(error_of([&] { p.integer<std::uint8_t>("big", 0); }),
            "t.toml:13: prbs.big = 3000000000: must be an integer in [0, 255]");
  EXPECT_NE(error_of([&] { p.number("inf_value", 0.0); }).find("t.toml:14: prbs.inf_value = inf: must be finite"),
            std::string::npos);
}

TEST(TomlReader, MissingRequiredKeysAreNamed) {
  const toml::table root = parse_toml_text("[plant]\nnum = [1]\n", "spec.toml");
  TomlReader r(root, "", "spec.toml");
  TomlReader plant = r.required_table("plant");
  EXPECT_EQ(error_of([&] { plant.required_number("Ts_s"); }), "spec.toml: plant.Ts_s is missing (a number is required)");
  EXPECT_EQ(error_of([&] { plant.required_integer("nk"); }), "spec.toml: plant.nk is missing (an integer is required)");
  EXPECT_EQ(error_of([&] { plant.required_string("name"); }), "spec.toml: plant.name is missing (a string is required)");
  EXPECT_EQ(error_of([&] { plant.required_numbers("den"); }),
            "spec.toml: plant.den is missing (an array of numbers is required)");
  EXPECT_EQ(error_of([&] { plant.required_choice("method", {"lqg", "pole_placement"}); }),
            "spec.toml: plant.method is missing (one of \"lqg\", \"pole_placement\" is required)");
  EXPECT_EQ(error_of([&] { r.required_table("controller"); }),
            "spec.toml: controller is missing (a table [controller] is required)");
  EXPECT_EQ(error_of([&] { plant.fail("Ts_s", "needed for the design"); }), "spec.toml: plant.Ts_s: needed for the design");
}

TEST(TomlReader, UnknownKeysAreNamedWithTheKnownOnes) {
  const toml::table root = parse_toml_text("subject = \"S1\"\n[design]\nrho = 0.1\n\nrhoo = 0.2\n", "s.toml");
  TomlReader r(root, "", "s.toml");
  EXPECT_EQ(r.string("subject", ""), "S1");
  TomlReader d = r.table("design");
  EXPECT_EQ(d.number("rho", 1.0), 0.1);
  EXPECT_TRUE(d.has("t_obs_s") == false);  // asked for: known, though absent
  EXPECT_EQ(error_of([&] { d.finish(); }), "s.toml:5: unknown key design.rhoo (known keys: rho, t_obs_s)");
  EXPECT_NO_THROW(r.finish());  // "design" was read as a table

  TomlReader unread(root, "", "s.toml");
  EXPECT_EQ(error_of([&] { unread.finish(); }), "s.toml:2: unknown key design (this table takes no keys)");
}

TEST(TomlReader, ArraysOfTablesCarryTheirIndexInTheKey) {
  const toml::table root = parse_toml_text(R"([stimulation]
frequency_Hz = 20
[[stimulation.channel]]
start_deg = 55
[[stimulation.channel]]
start_deg = 235
[[stimulation.channel]]
start_deg = "north"
width = 1
)",
                                           "iso.toml");
  TomlReader r(root, "", "iso.toml");
  TomlReader st = r.table("stimulation");
  std::vector<TomlReader> ch = st.tables("channel");
  ASSERT_EQ(ch.size(), 3u);
  EXPECT_EQ(ch[0].number("start_deg", 0.0), 55.0);
  EXPECT_EQ(ch[1].number("start_deg", 0.0), 235.0);
  EXPECT_EQ(ch[2].path(), "stimulation.channel[2]");
  EXPECT_EQ(ch[2].full_key("start_deg"), "stimulation.channel[2].start_deg");
  EXPECT_EQ(error_of([&] { ch[2].number("start_deg", 0.0); }),
            "iso.toml:8: stimulation.channel[2].start_deg = 'north': must be a number");
  EXPECT_EQ(error_of([&] { ch[2].finish(); }),
            "iso.toml:9: unknown key stimulation.channel[2].width (known keys: start_deg)");
  EXPECT_EQ(error_of([&] { ch[1].required_number("stop_deg"); }),
            "iso.toml: stimulation.channel[1].stop_deg is missing (a number is required)");
}

TEST(TomlReader, NestedTablesGiveFullDottedKeys) {
  const toml::table root = parse_toml_text("[a.b]\nc = { d = 'x' }\n", "n.toml");
  TomlReader r(root, "", "n.toml");
  TomlReader c = r.table("a").table("b").table("c");
  EXPECT_EQ(c.full_key("d"), "a.b.c.d");
  EXPECT_EQ(error_of([&] { c.number("d", 0.0); }), "n.toml:2: a.b.c.d = 'x': must be a number");
}

TEST(TomlReader, FailValueReportsAnElementOfAMixedArray) {
  const toml::table root = parse_toml_text("Rd = [\"integrator\",\n  \"integrater\"]\n", "f.toml");
  TomlReader r(root, "controller", "f.toml");
  const toml::array& a = *r.value("Rd")->as_array();
  EXPECT_EQ(error_of([&] { fail_value(r.source(), *a.get(1), r.full_key("Rd") + "[1]", "unknown factor"); }),
            "f.toml:2: controller.Rd[1] = 'integrater': unknown factor");
}

TEST(TomlReader, SyntaxErrorsNameFileLineAndColumn) {
  // Line 3, column 8: the value of y is missing after "y = ".
  const std::string message = error_of([] { parse_toml_text("x = 1\n\ny = \n", "bad.toml"); });
  EXPECT_EQ(message.rfind("bad.toml:3:", 0), 0u) << message;
  EXPECT_NE(message.find("TOML syntax error"), std::string::npos) << message;
  EXPECT_EQ(error_of([] { parse_toml_text("[design\n", "d.toml"); }).rfind("d.toml:1:", 0), 0u);
}

TEST(TomlReader, FilesAreReadAndMissingFilesNamed) {
  const std::string path = (fesctl::test::fresh_output_dir("config_toml_reader") / "ok.toml").string();
  {
    std::ofstream out(path);
    out << "[a]\nb = 2\n";
  }
  const toml::table root = parse_toml_file(path);
  TomlReader r(root, "", path);
  EXPECT_EQ(r.table("a").integer("b", 0), 2);
  EXPECT_EQ(error_of([] { parse_toml_file("no/such/file.toml"); }), "cannot read TOML file 'no/such/file.toml'");
}

}  // namespace
}  // namespace fesctl::config
