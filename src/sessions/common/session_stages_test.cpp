// SessionStages: what ran and what did not. Expected values by hand.
#include "fesctl/sessions/common/session_stages.hpp"

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

TEST(SessionStages, AllTestsCompletedOnlyWhenEveryPlannedTestCompleted) {
  SessionStages s;
  EXPECT_FALSE(s.all_tests_completed());  // nothing planned is not "all completed"
  s.not_run("prbs", true, "not reached");
  s.not_run("design", false, "not reached");
  s.not_run("ct", true, "not reached");
  EXPECT_FALSE(s.all_tests_completed());
  s.completed("prbs", true);
  s.record("design", false, StageStatus::refused, "gain margin 1.5 < 2");
  EXPECT_FALSE(s.all_tests_completed());  // ct did not run
  ASSERT_NE(s.first_refused(), nullptr);
  EXPECT_EQ(s.first_refused()->stage, "design");
  s.completed("ct", true);
  EXPECT_TRUE(s.all_tests_completed());  // a refused non-test stage does not count as a test
  s.record("ct", true, StageStatus::stopped, "STOPPED at 3.00 s: cadence_out_of_range");
  EXPECT_FALSE(s.all_tests_completed());
}

TEST(SessionStages, ARecordReplacesTheStageInPlaceAndKeepsTheOrder) {
  SessionStages s;
  s.not_run("a", true, "x");
  s.not_run("b", false, "y");
  s.completed("a", true);
  ASSERT_EQ(s.stages().size(), 2u);
  EXPECT_EQ(s.stages()[0].stage, "a");
  EXPECT_EQ(s.stages()[0].status, StageStatus::completed);
  const nlohmann::json j = s.to_json();
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].at("status"), "completed");
  EXPECT_FALSE(j[0].contains("detail"));
  EXPECT_EQ(j[1].at("stage"), "b");
  EXPECT_EQ(j[1].at("status"), "not_run");
  EXPECT_EQ(j[1].at("detail"), "y");
  EXPECT_EQ(j[1].at("test"), false);
}

}  // namespace
}  // namespace fesctl::sessions
