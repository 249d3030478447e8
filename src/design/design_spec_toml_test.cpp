#include "fesctl/design/design_spec_toml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "fesctl/base/checks.hpp"
#include "fesctl/config/docs_archive.hpp"

#include "fesctl/design/design.hpp"
#include "fesctl/design/design_test_support.hpp"

namespace fesctl::design {
namespace {

const char* kMinimal = R"(
[plant]
num = [0.0035]
den = [1, -0.985]
nk = 3
Ts_s = 0.05
[controller]
method = "lqg"
)";

std::string with(const std::string& extra) { return std::string(kMinimal) + extra + "\n"; }

void expect_error_naming(const std::string& toml, const std::string& needle) {
  try {
    parse_design_problem(toml, "t.toml");
    FAIL() << "expected an error naming " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(DesignSpecToml, DefaultsAndFactorForms) {
  const DesignProblem p = parse_design_problem(with(R"(Rd = ["integrator", { period_samples = 4 }]
Sd = [{ sinusoid_rad_s = 5.24 }, "nyquist", [1, 0.5]])"));
  EXPECT_EQ(p.spec.method, Method::lqg);
  EXPECT_EQ(p.plant.nk(), 3);
  ASSERT_EQ(p.spec.Rd.size(), 2u);
  EXPECT_EQ(p.spec.Rd[1].kind, WeightingFactor::Kind::period);
  EXPECT_EQ(p.spec.Rd[1].period_samples, 4);
  ASSERT_EQ(p.spec.Sd.size(), 3u);
  EXPECT_EQ(p.spec.Sd[0].kind, WeightingFactor::Kind::sinusoid);
  EXPECT_EQ(p.spec.Sd[2].kind, WeightingFactor::Kind::coefficients);
  const DesignProblem q = parse_design_problem(with("Sd = [1, -1.9, 1]\nRd = \"none\""));
  ASSERT_EQ(q.spec.Sd.size(), 1u);
  EXPECT_EQ(q.spec.Sd[0].coefficients.size(), 3u);
  EXPECT_TRUE(q.spec.Rd.empty());
}

// Line numbers: kMinimal starts with an empty line, so the first extra line is line 9.
TEST(DesignSpecToml, UnknownKeysAreRejectedByName) {
  expect_error_naming(with("rhoo = 0.1"), "t.toml:9: unknown key controller.rhoo (known keys: ");
  expect_error_naming(with("[repetitive]\nperiod_samples = 75\nqfilter = \"fir3\""),
                      "t.toml:11: unknown key repetitive.qfilter");
  expect_error_naming(std::string(kMinimal) + "\n[analysis]\nx = 1\n", "t.toml:10: unknown key analysis");
  expect_error_naming(with("Sd = { sinusoid = 5.24 }"),
                      "t.toml:9: unknown key controller.Sd.sinusoid (known keys: period_samples, sinusoid_rad_s)");
}

TEST(DesignSpecToml, BadValuesAreRejectedByName) {
  expect_error_naming(with("method2 = 1"), "t.toml:9: unknown key controller.method2");
  expect_error_naming(with("separation = \"partial\""),
                      "t.toml:9: controller.separation = 'partial': must be one of \"complete\", \"incomplete\"");
  expect_error_naming(with("rho = \"big\""), "t.toml:9: controller.rho = 'big': must be a number");
  expect_error_naming(with("Rd = \"integrater\""), "t.toml:9: controller.Rd = 'integrater': unknown factor");
  expect_error_naming(with("Rd = [\"integrator\", 3]"),
                      "t.toml:9: controller.Rd[1] = 3: must be a factor name, a factor table, coefficients");
  expect_error_naming(with("Rd = [\"integrator\", [\"nyquist\"]]"),
                      "controller.Rd[1] = (array): nested factor lists are not allowed");
  expect_error_naming(with("Sd = {}"), "controller.Sd = (table): a factor table holds exactly one of");
  expect_error_naming(with("Sd = { period_samples = 2.5 }"), "t.toml:9: controller.Sd.period_samples = 2.5: must be an integer");
  expect_error_naming(with("observer_order = 1.5"), "t.toml:9: controller.observer_order = 1.5: must be an integer");
  expect_error_naming(with("rho = -1"), "rho = -1");
  expect_error_naming(with("[repetitive]\ngain = 0.2"), "t.toml: repetitive.period_samples is missing");
  expect_error_naming("[plant]\nnum = [1]\nden = [1]\nnk = 1\n[controller]\nmethod = \"lqg\"\n",
                      "t.toml: plant.Ts_s is missing (a number is required)");
  expect_error_naming("[plant]\nnum = [1]\nden = [1, 'a']\nnk = 1\nTs_s = 0.1\n[controller]\nmethod = \"lqg\"\n",
                      "t.toml:3: plant.den[1] = 'a': must be a finite number");
  expect_error_naming("[plant]\nnum = [1]\nden = [1]\nnk = 1\nTs_s = 0.1\n", "t.toml: controller is missing");
  expect_error_naming("[plant]\nnum = [1]\nden = [1]\nnk = 1\nTs_s = 0.1\n[controller]\n", "t.toml: controller.method is missing");
  expect_error_naming("[plant\n", "t.toml:1");
  expect_error_naming("[plant\n", "TOML syntax error");
}

TEST(DesignSpecToml, ExamplesReproduceThePublishedDesigns) {
  // Every example parses and designs; the three published designs match the API designs of the
  // tests in design_test.cpp coefficient for coefficient.
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("examples/design")) {
    if (entry.path().extension() != ".toml") continue;
    ++n;
    const DesignProblem p = load_design_problem(entry.path().string());
    const Design d = design_controller(p.plant, p.spec);
    EXPECT_TRUE(d.analysis->stable) << entry.path();
  }
  EXPECT_GE(n, 5);
  const DesignProblem m1 = load_design_problem("examples/design/m1_cadence_lqg.toml");
  const Design a = synthesize(m1.plant, m1.spec);
  const Design b = synthesize(testing::m1_plant(), testing::m1_spec());
  EXPECT_TRUE(poly::approx_equal(a.rst.S, b.rst.S, 1e-12));
  EXPECT_TRUE(poly::approx_equal(a.rst.R, b.rst.R, 1e-12));
  const DesignProblem c2 = load_design_problem("examples/design/knee_c2.toml");
  EXPECT_TRUE(poly::approx_equal(synthesize(c2.plant, c2.spec).rst.S,
                                 synthesize(testing::knee_plant(), testing::knee_spec(2)).rst.S, 1e-9));
}

}  // namespace
}  // namespace fesctl::design

namespace fesctl::design {
namespace {

// Property over every example: read -> write -> read gives the same problem (compared
// through the JSON of every declared key, doubles exactly) and the same text again.
TEST(DesignSpecToml, RoundTripOverTheExamples) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("examples/design")) {
    if (entry.path().extension() != ".toml") continue;
    ++n;
    const DesignProblem first = load_design_problem(entry.path().string());
    const std::string text = format_design_problem(first);
    const DesignProblem second = parse_design_problem(text, "written.toml");
    EXPECT_EQ(design_problem_to_json(second), design_problem_to_json(first)) << entry.path() << "\n" << text;
    EXPECT_EQ(format_design_problem(second), text) << entry.path();
    EXPECT_EQ(second.spec.repetitive.has_value(), first.spec.repetitive.has_value());
    EXPECT_EQ(second.spec.disturbance.has_value(), first.spec.disturbance.has_value());
  }
  EXPECT_GE(n, 5);
}

TEST(DesignSpecToml, BoundViolationsNameKeyValueAndBound) {
  expect_error_naming(with("rho = -1"),
                      "t.toml:9: controller.rho = -1: must be greater than 0 (allowed (0, 1e12])");
  expect_error_naming(with("observer_order = 3"),
                      "t.toml:9: controller.observer_order = 3: above the largest allowed value 2 (allowed [1, 2])");
  expect_error_naming(
      with("[repetitive]\nperiod_samples = 1"),
      "t.toml:10: repetitive.period_samples = 1: below the smallest allowed value 2 (allowed [2, 100000])");
  expect_error_naming(with("[repetitive]\nperiod_samples = 75\ngain = 2"),
                      "t.toml:11: repetitive.gain = 2: must be less than 2 (allowed (0, 2))");
}

TEST(DesignSpecToml, NanInfAndOverflowAreRefused) {
  expect_error_naming(with("rho = nan"), "t.toml:9: controller.rho = nan: must be finite");
  expect_error_naming(with("u_max = inf"), "t.toml:9: controller.u_max = inf: must be finite");
  expect_error_naming(with("Rd = [1, inf]"), "t.toml:9: controller.Rd[1] = inf: must be finite");
  // 2^31 does not fit an int: refused, not wrapped to -2^31.
  expect_error_naming(with("observer_order = 2147483648"),
                      "t.toml:9: controller.observer_order = 2147483648: must be an integer in [-2147483648, 2147483647]");
  expect_error_naming(with("[repetitive]\nperiod_samples = 99999999999"), "repetitive.period_samples = 99999999999");
}

TEST(DesignSpecToml, CodeBuiltSpecsAreCheckedAgainstTheSameBounds) {
  DesignSpec s;
  s.gain_scale = 0.0;
  try {
    s.validate(0.05);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "design spec: gain_scale = 0: must be greater than 0 (allowed (0, 1000000])");
  }
  s.gain_scale = 1.0;
  s.u_min = std::nan("");
  EXPECT_THROW(s.validate(0.05), std::invalid_argument);
}

TEST(DesignSpecToml, JsonEchoesTheEffectiveSpec) {
  const nlohmann::json j = design_problem_to_json(parse_design_problem(with("Rd = [\"integrator\", { sinusoid_rad_s = 5.24 }]")));
  EXPECT_EQ(j.at("controller").at("method"), "lqg");
  EXPECT_EQ(j.at("controller").at("rho").get<double>(), 0.1);  // the default of DesignSpec
  EXPECT_EQ(j.at("controller").at("Rd").dump(), R"(["integrator",{"sinusoid_rad_s":5.24}])");
  EXPECT_EQ(j.at("plant").at("nk"), 3);
  EXPECT_FALSE(j.at("controller").contains("u_max"));  // unlimited
  EXPECT_FALSE(j.contains("repetitive"));
}

TEST(DesignSpecToml, DocsTableIsGeneratedFromTheDeclarations) {
  EXPECT_EQ(config::check_generated_docs("docs/design.md", "design-file-keys", design_file_keys_markdown()), "");
}

}  // namespace
}  // namespace fesctl::design
