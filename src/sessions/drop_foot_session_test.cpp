#include "fesctl/sessions/drop_foot_session.hpp"

#include <gtest/gtest.h>

#include "test_output_dir.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/sessions/drop_foot_config.hpp"

namespace fesctl::sessions {
namespace {

DropFootConfig example() { return load_drop_foot_config("examples/drop_foot.toml"); }

DropFootResult run_with(double lambda, double first_level, int strides,
                        double high_angle_weight = 1.0) {
  DropFootConfig c = example();
  c.learning.lambda = lambda;
  c.first_profile.level = first_level;
  c.strides = strides;
  c.learning.high_angle_weight = high_angle_weight;
  return run_drop_foot_session(c);
}

std::vector<int> pass_lengths(const DropFootResult& r) {
  std::vector<int> n;
  for (const DropFootStride& s : r.strides) n.push_back(s.pass_length);
  return n;
}

TEST(DropFootSession, IdentifiesAModelCloseToTheSeedModel) {
  // Seed model (7): q^-10 (1.0494 - 1.0174 q^-1)/(1 - 0.9816 q^-1). The virtual foot was
  // built to be near it; the output-error fit of the same structure must find the delay,
  // the slow pole and the fast gain.
  const DropFootResult r = run_with(0.6, 0.2, 1);
  EXPECT_EQ(r.model.nk, 10);
  ASSERT_EQ(r.model.den.size(), 2u);
  EXPECT_NEAR(-r.model.den[1], 0.9816, 0.01);
  EXPECT_NEAR(r.model.num[0], 1.0494, 0.1);
  EXPECT_EQ(r.design.phase_lead, 10);
  // Bild 6 on the identified model: monotone convergence beyond lambda = 1.
  EXPECT_GT(r.design.monotone_lambda_max, 1.2);
  EXPECT_LT(r.design.gamma, 1.0);
}

TEST(DropFootSession, ModerateGainReachesTheFullPassLengthWithinAFewStrides) {
  // §5: lambda in [0.3, 0.7] from a too low first profile: the first swings end early and
  // the full pass length is reached within a few strides (Bild 7 left: three aborted
  // swings at lambda = 0.6).
  for (double lambda : {0.3, 0.5, 0.6, 0.7}) {
    const DropFootResult r = run_with(lambda, 0.2, 8);
    EXPECT_LT(r.strides.front().pass_length, r.full_pass_length - 5) << lambda;
    EXPECT_GE(r.first_full_stride(), 3) << lambda;
    EXPECT_LE(r.first_full_stride(), 5) << lambda;
    EXPECT_LT(r.strides.back().error_l1_mpl, 0.2 * r.strides.front().error_l1_mpl) << lambda;
  }
  // Bild 7 middle: a better first profile reaches the full length earlier.
  EXPECT_LT(run_with(0.6, 0.25, 5).first_full_stride(), run_with(0.6, 0.2, 5).first_full_stride());
}

TEST(DropFootSession, SmallGainIsSlow) {
  // §5: lambda in [0.1, 0.2]: n_j < n_bar for all j < 10.
  const DropFootResult slow = run_with(0.1, 0.2, 9);
  EXPECT_EQ(slow.first_full_stride(), 0);
  const DropFootResult fast = run_with(0.6, 0.2, 9);
  EXPECT_GT(slow.strides[4].error_l1_mpl, 3.0 * fast.strides[4].error_l1_mpl);
}

TEST(DropFootSession, TooLargeGainOscillatesAndShortensPassesAgain) {
  // §5: a too large lambda alternates good reduction with a growing error that shortens
  // the passes again after the full length was reached. On the virtual foot the model is
  // accurate, so this happens beyond the theoretical monotone range (about 1.5 here).
  const DropFootResult r = run_with(1.7, 0.2, 12);
  const int first_full = r.first_full_stride();
  ASSERT_GT(first_full, 0);
  const std::vector<int> n = pass_lengths(r);
  EXPECT_LT(*std::min_element(n.begin() + first_full, n.end()), r.full_pass_length - 3);
  bool grew = false;
  for (std::size_t j = 1; j < r.strides.size(); ++j)
    grew = grew || r.strides[j].error_l1_mpl > r.strides[j - 1].error_l1_mpl * 1.05;
  EXPECT_TRUE(grew);
}

TEST(DropFootSession, TooHighFirstProfileCanAbortAfterALearningStepUnlessTheLawIsAsymmetric) {
  // Bild 7 right: u_1 too high gives y_1 > r over the whole swing; the learning step can
  // then overshoot below the toe-contact curve. On the virtual foot this relapse needs a
  // larger gain than in the paper (lambda = 1.4, still inside the monotone range of the
  // identified model: Theorem 1 bounds ||e||_1, not the distance to c). §6: an asymmetric
  // law that reacts less to too-high angles avoids it.
  const DropFootResult linear = run_with(1.4, 1.0, 3);
  EXPECT_LT(1.4, linear.design.monotone_lambda_max);
  EXPECT_EQ(linear.strides[0].pass_length, linear.full_pass_length);
  EXPECT_LT(linear.strides[1].pass_length, linear.full_pass_length - 4);
  const DropFootResult asymmetric = run_with(1.4, 1.0, 3, 0.3);
  for (const DropFootStride& s : asymmetric.strides)
    EXPECT_EQ(s.pass_length, asymmetric.full_pass_length);
  // At lambda = 0.6 the virtual foot stays above c after the too-high first profile.
  const DropFootResult gentle = run_with(0.6, 1.0, 3);
  for (const DropFootStride& s : gentle.strides) EXPECT_EQ(s.pass_length, gentle.full_pass_length);
}

TEST(DropFootSession, MeasuredErrorIsTheMaxPassLengthErrorOnTheMeasuredPart) {
  const DropFootResult r = run_with(0.6, 0.2, 5);
  for (const DropFootStride& s : r.strides) {
    ASSERT_EQ(static_cast<int>(s.angle_measured.size()), s.pass_length);
    ASSERT_EQ(static_cast<int>(s.angle_mpl.size()), r.full_pass_length);
    // The uncut copy of the foot saw the same noise up to the touch.
    for (int k = 0; k < s.pass_length; ++k)
      EXPECT_EQ(s.angle_measured[static_cast<std::size_t>(k)], s.angle_mpl[static_cast<std::size_t>(k)]);
    if (s.pass_length == r.full_pass_length) {
      EXPECT_NEAR(s.error_l1_measured, s.error_l1_mpl, 1e-12);
    } else {
      EXPECT_LT(s.error_l1_measured, s.error_l1_mpl);
      // An aborted pass ends at the first sample below c.
      EXPECT_LT(s.angle_measured.back(),
                r.toe_contact_curve[static_cast<std::size_t>(s.pass_length - 1)]);
    }
    for (double u : s.profile) {
      EXPECT_GE(u, 0.0);
      EXPECT_LE(u, 1.0);
    }
  }
}

TEST(DropFootSession, WritesSummaryAndFigures) {
  DropFootConfig c = example();
  c.strides = 3;
  const DropFootResult r = run_drop_foot_session(c);
  const std::filesystem::path dir = fesctl::test::fresh_output_dir("drop_foot_session");
  const std::vector<std::string> figures = write_drop_foot_outputs(r, c, dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["full_pass_length"], 40);
  ASSERT_EQ(j["strides"].size(), 3u);
  for (const char* key : {"pass_length", "error_l1_measured", "error_l1_mpl"})
    EXPECT_TRUE(j["strides"][0].contains(key)) << key;
  EXPECT_EQ(j["strides"][0]["pass_length"], r.strides[0].pass_length);
  EXPECT_TRUE(std::filesystem::exists(dir / "strides.csv"));
  if (report::gnuplot_available()) {
    EXPECT_EQ(figures.size(), 6u);
    for (const std::string& f : figures) EXPECT_GT(std::filesystem::file_size(f), 1000u) << f;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fesctl::sessions
