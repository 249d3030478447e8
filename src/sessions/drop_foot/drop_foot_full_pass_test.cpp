// The full-pass condition of Seel/Schauer/Raisch 2013 §2.2 / footnote 3 against what the
// session observes: where delta_y < Delta and gamma < 1 hold, the passes reach and keep the
// full length; where they do not, they do not.
#include <gtest/gtest.h>

#include <algorithm>

#include "fesctl/ilc/convergence_analysis.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/poly/polynomial.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_config.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"

namespace fesctl::sessions {
namespace {

DropFootConfig example() { return load_drop_foot_config("examples/drop_foot.toml"); }

TEST(DropFootFullPass, ConditionHoldsAndTheSessionReachesAndKeepsTheFullLength) {
  DropFootConfig c = example();  // lambda 0.6, first profile too low (Bild 7 left)
  const DropFootResult r = run_drop_foot_session(c);
  ASSERT_TRUE(r.full_pass_condition.has_value());
  const ilc::FullPassCondition& f = *r.full_pass_condition;
  EXPECT_LT(f.gamma, 1.0);
  EXPECT_GT(f.margin.delta, 0.0);
  EXPECT_TRUE(f.holds_by_bound()) << "Delta " << f.margin.delta << ", bound " << f.bound.fall;
  EXPECT_EQ(f.holds_by_record(), std::optional<bool>(true)) << "record fall " << f.record->fall;
  // Q's bandwidth is what makes the bound useful: the plant alone allows a fall of ~1.
  EXPECT_LT(f.bound.fall, 0.5 * f.bound_plant_only.fall);
  EXPECT_LT(r.strides.front().pass_length, r.full_pass_length);  // it starts cut ...
  EXPECT_GT(r.full_from_stride(), 0);                            // ... and ends full
  EXPECT_LE(r.full_from_stride(), 5);
}

TEST(DropFootFullPass, ConditionFailsAndTheSessionDoesNotReachTheFullLength) {
  // The reference lowered onto the toe-contact curve late in the swing: Delta < delta_y
  // (here Delta < 0: following r means touching). The learner drives y towards r, so the
  // swings keep ending early.
  DropFootConfig c = example();
  c.reference.end = 0.15;
  const DropFootResult r = run_drop_foot_session(c);
  ASSERT_TRUE(r.full_pass_condition.has_value());
  const ilc::FullPassCondition& f = *r.full_pass_condition;
  EXPECT_LT(f.gamma, 1.0);  // it is the margin that fails, not (5)
  EXPECT_FALSE(f.holds_by_bound()) << "Delta " << f.margin.delta << ", bound " << f.bound.fall;
  EXPECT_EQ(f.holds_by_record(), std::optional<bool>(false));
  EXPECT_EQ(r.full_from_stride(), 0);
  int full = 0;
  for (const DropFootStride& s : r.strides) full += s.pass_length == r.full_pass_length ? 1 : 0;
  EXPECT_LE(full, 2) << "full strides";
}

TEST(DropFootFullPass, SessionAndIlcAnalyzeAgreeOnTheSameModel) {
  // Second path: `ilc analyze` (analyze_convergence) on the identified model, the session's
  // reference and toe-contact curve and its passes gives the same numbers.
  DropFootConfig c = example();
  c.strides = 4;
  const DropFootResult r = run_drop_foot_session(c);
  ASSERT_TRUE(r.full_pass_condition.has_value());
  const model::TransferFunction G(poly::Polynomial(r.model.num), poly::Polynomial(r.model.den), r.model.nk,
                                  0.02);
  ilc::ConvergenceAnalysisOptions o;
  o.pass_length = r.full_pass_length;
  o.phase_lead = r.design.phase_lead;
  o.reference = r.reference;
  o.toe_contact = r.toe_contact_curve;
  for (const DropFootStride& s : r.strides) o.passes.push_back(s.angle_measured);
  o.condition_lambda = r.design.lambda;
  ilc::QFilterOptions q;
  q.edge = ilc::QEdge::row_normalised;  // the session's default
  o.q_filter = q;
  const ilc::ConvergenceAnalysis a = ilc::analyze_convergence(G, o);
  ASSERT_TRUE(a.full_pass.has_value());
  const ilc::FullPassCondition& s = *r.full_pass_condition;
  EXPECT_DOUBLE_EQ(a.full_pass->margin.delta, s.margin.delta);
  EXPECT_NEAR(a.full_pass->gamma, s.gamma, 1e-12);
  EXPECT_NEAR(a.full_pass->bound.fall, s.bound.fall, 1e-12);
  EXPECT_DOUBLE_EQ(a.full_pass->record->fall, s.record->fall);
  EXPECT_EQ(a.full_pass->holds_by_bound(), s.holds_by_bound());
}

}  // namespace
}  // namespace fesctl::sessions
