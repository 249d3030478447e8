// The option archives on a toy struct: every value below is written out by hand from the
// declaration (bounds, scale 1e3 between the file's ms and the struct's s).
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fesctl/config/check_options.hpp"
#include "fesctl/base/checks.hpp"
#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/option.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::config {
namespace {

enum class Mode { single, doublet };

struct Pulse {
  double start_deg = 0.0;
  std::string name;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(name).required().doc("muscle name"));
    a->Visit(FESCTL_NVP(start_deg).at_least(0).below(360).in_unit("deg"));
  }
  bool operator==(const Pulse&) const = default;
};

struct Limits {
  double max_mA = 100.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(max_mA).above(0).at_most(127));
  }
  bool operator==(const Limits&) const = default;
};

struct Toy {
  double period_s = 0.05;
  int ramp_pulses = 0;
  std::uint8_t bits = 10;
  bool inhibit = true;
  Mode mode = Mode::single;
  double u_max = std::numeric_limits<double>::infinity();
  std::vector<double> coefficients{1.0, -0.5};
  double hip_mass_kg = 6.5;
  std::optional<Limits> limits;
  std::vector<Pulse> pulses;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(option("period_ms", &period_s)
                 .scaled(1e3)
                 .above(0)
                 .at_most(1000)
                 .in_unit("ms")
                 .doc("decision period"));
    a->Visit(FESCTL_NVP(ramp_pulses).at_least(0).at_most(20));
    a->Visit(FESCTL_NVP(bits).at_least(4).at_most(24));
    a->Visit(FESCTL_NVP(inhibit));
    a->Visit(FESCTL_NVP(mode).one_of({{"single", Mode::single}, {"doublet", Mode::doublet}}));
    a->Visit(FESCTL_NVP(u_max).at_least(-1e6).at_most(1e6).unlimited_when_absent());
    a->Visit(FESCTL_NVP(coefficients).at_least(-1e6).at_most(1e6));
    a->Table("legs", "leg segments",
             [&](auto& t) { t.Visit(FESCTL_NVP(hip_mass_kg).above(0).at_most(100)); });
    a->Visit(FESCTL_NVP(limits));
    a->Visit(FESCTL_NVP(pulses));
  }
  bool operator==(const Toy&) const = default;
};

Toy read(const std::string& text) {
  const toml::table root = parse_toml_text(text, "t.toml");
  TomlReader r(root, "", "t.toml");
  Toy t;
  read_options(r, t);
  return t;
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Options, ReadsConvertsUnitsAndKeepsDefaults) {
  const Toy t = read("period_ms = 5\nmode = \"doublet\"\n[legs]\nhip_mass_kg = 7\n[[pulses]]\nname = \"a\"\nstart_deg = 55\n");
  EXPECT_DOUBLE_EQ(t.period_s, 0.005);
  EXPECT_EQ(t.mode, Mode::doublet);
  EXPECT_EQ(t.hip_mass_kg, 7.0);
  EXPECT_EQ(t.ramp_pulses, 0);
  EXPECT_TRUE(std::isinf(t.u_max));
  ASSERT_EQ(t.pulses.size(), 1u);
  EXPECT_EQ(t.pulses[0], (Pulse{55.0, "a"}));
  EXPECT_FALSE(t.limits.has_value());
}

TEST(Options, RoundTripReadWriteRead) {
  const Toy t = read(
      "period_ms = 2.5\nramp_pulses = 3\nbits = 12\ninhibit = false\nu_max = 500\ncoefficients = [1, -1.9, 0.1]\n"
      "[legs]\nhip_mass_kg = 0.1\n[limits]\nmax_mA = 90\n[[pulses]]\nname = \"x \\\"q\\\"\"\nstart_deg = 359.5\n");
  const std::string text = write_toml(t);
  EXPECT_EQ(read(text), t) << text;
  EXPECT_EQ(write_toml(read(text)), text);
}

TEST(Options, UnknownKeyIsRejectedWithTheKnownOnes) {
  EXPECT_EQ(error_of("[legs]\nhip_mas_kg = 1\n"), "t.toml:2: unknown key legs.hip_mas_kg (known keys: hip_mass_kg)");
}

TEST(Options, BoundViolationNamesKeyValueAndBound) {
  EXPECT_EQ(error_of("ramp_pulses = 21\n"),
            "t.toml:1: ramp_pulses = 21: above the largest allowed value 20 (allowed [0, 20])");
  EXPECT_EQ(error_of("[[pulses]]\nname = \"a\"\nstart_deg = -1\n"),
            "t.toml:3: pulses[0].start_deg = -1: below the smallest allowed value 0 (allowed [0, 360))");
  EXPECT_EQ(error_of("[[pulses]]\nname = \"a\"\nstart_deg = 360\n"),
            "t.toml:3: pulses[0].start_deg = 360: must be less than 360 (allowed [0, 360))");
  EXPECT_EQ(error_of("period_ms = 0\n"),
            "t.toml:1: period_ms = 0: must be greater than 0 (allowed (0, 1000])");
  EXPECT_EQ(error_of("mode = \"triplet\"\n"), "t.toml:1: mode = 'triplet': must be one of \"single\", \"doublet\"");
  EXPECT_EQ(error_of("[[pulses]]\nstart_deg = 1\n"), "t.toml: pulses[0].name is missing (a string is required)");
}

// Issue 21: every number a file holds has both a smallest and a largest allowed value;
// a declaration without them is caught on the first read, present key or not.
struct HalfBounded {
  double current_mA = 1.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(current_mA).above(0));
  }
};

TEST(Options, ANumberDeclaredWithoutBothBoundsIsAnInternalError) {
  for (const char* text : {"", "current_mA = 1e9\n"}) {
    const toml::table root = parse_toml_text(text, "t.toml");
    TomlReader r(root, "", "t.toml");
    HalfBounded h;
    try {
      read_options(r, h);
      FAIL() << "read a half-bounded option from '" << text << "'";
    } catch (const std::invalid_argument& e) {
      FAIL() << "bad input, not an internal error: " << e.what();
    } catch (const std::logic_error& e) {
      EXPECT_NE(
          std::string(e.what()).find("option 'current_mA' is declared without a smallest and a largest"),
          std::string::npos)
          << e.what();
    }
  }
}

TEST(Options, NanAndInfAreRefused) {
  EXPECT_EQ(error_of("period_ms = nan\n"), "t.toml:1: period_ms = nan: must be finite");
  EXPECT_EQ(error_of("u_max = inf\n"), "t.toml:1: u_max = inf: must be finite");
  EXPECT_EQ(error_of("coefficients = [1, -inf]\n"), "t.toml:1: coefficients[1] = -inf: must be a finite number");
}

TEST(Options, IntegersAreNeitherWrappedNorClamped) {
  // 256 does not fit std::uint8_t; 2^63 does not fit TOML's 64-bit integers at all.
  EXPECT_EQ(error_of("bits = 256\n"), "t.toml:1: bits = 256: must be an integer in [0, 255]");
  EXPECT_EQ(error_of("bits = -1\n"), "t.toml:1: bits = -1: must be an integer in [0, 255]");
  EXPECT_NE(error_of("ramp_pulses = 9223372036854775808\n").find("t.toml:1:"), std::string::npos);
  EXPECT_EQ(error_of("ramp_pulses = 1.5\n"), "t.toml:1: ramp_pulses = 1.5: must be an integer");
}

TEST(Options, CheckOptionsNamesFieldValueAndBound) {
  Toy t;
  EXPECT_NO_THROW(check_options(t, "toy: "));
  t.pulses.push_back(Pulse{400.0, "a"});
  try {
    check_options(t, "toy: ");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "toy: pulses[0].start_deg = 400: must be less than 360 (allowed [0, 360))");
  }
  t.pulses.clear();
  t.period_s = std::nan("");
  EXPECT_THROW(check_options(t), InputError);
  t.period_s = 0.05;
  t.hip_mass_kg = -std::numeric_limits<double>::infinity();
  try {
    check_options(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "legs.hip_mass_kg = -inf: must be finite");
  }
}

TEST(Options, JsonCarriesTheFileKeysAndUnits) {
  Toy t;
  t.pulses.push_back(Pulse{55.0, "a"});
  const nlohmann::json j = options_to_json(t);
  EXPECT_EQ(j.at("period_ms").get<double>(), 50.0);
  EXPECT_EQ(j.at("mode"), "single");
  EXPECT_FALSE(j.contains("u_max"));
  EXPECT_FALSE(j.contains("limits"));
  EXPECT_EQ(j.at("legs").at("hip_mass_kg").get<double>(), 6.5);
  EXPECT_EQ(j.at("pulses").at(0).at("start_deg").get<double>(), 55.0);
}

TEST(Options, DocsTableListsEveryKey) {
  const std::string md = markdown_table(option_rows<Toy>());
  EXPECT_NE(md.find("| `period_ms` | number | ms | 50.0 | (0, 1000] | decision period |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| `pulses[].name` | string |  | required |  | muscle name |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `mode` | string |  | \"single\" | \"single\", \"doublet\" |  |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `limits.max_mA` | number |  | 100.0 | (0, 127] |  |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `u_max` | number |  | unlimited |"), std::string::npos) << md;
}

TEST(Checks, TiersThrowWhatTheyPromise) {
  try {
    FESCTL_CHECK(1 + 1 == 3);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("options_test.cpp:"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("internal check failed: 1 + 1 == 3"), std::string::npos);
  }
  EXPECT_THROW(input_error("rho", -1.0, "must be > 0"), std::invalid_argument);
  try {
    input_error("mode", std::string("x"), "unknown");
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "mode = \"x\": unknown");
  }
  int evaluated = 0;
  FESCTL_ASSERT(++evaluated == 1);
#ifdef NDEBUG
  EXPECT_EQ(evaluated, 0);  // compiled out in Release
#else
  EXPECT_EQ(evaluated, 1);
#endif
}

}  // namespace
}  // namespace fesctl::config

namespace fesctl::config {
namespace {

TEST(Options, DirectoriesAndDevicesAreNoTomlFiles) {
  for (const std::string& path : {std::string("src"), std::string("/dev/null")}) {
    try {
      parse_toml_file(path);
      FAIL() << path;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot read TOML file '" + path + "': not a regular file");
    }
  }
}

TEST(Options, GeneratedDocsBlocksAreFoundAndReplaced) {
  const std::string doc = "intro\n<!-- generated: t -->\nold\n<!-- end generated: t -->\noutro\n";
  EXPECT_EQ(generated_block(doc, "t"), "old\n");
  EXPECT_EQ(generated_block(doc, "u"), std::nullopt);
  EXPECT_EQ(with_generated_block(doc, "t", "new\n"), "intro\n<!-- generated: t -->\nnew\n<!-- end generated: t -->\noutro\n");
}

}  // namespace
}  // namespace fesctl::config
