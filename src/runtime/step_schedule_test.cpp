#include "fesctl/runtime/step_schedule.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

namespace fesctl::runtime {
namespace {

TEST(StepSchedule, PiecewiseConstantWithStepsAtTheirTimes) {
  // Test CT shape (seed 000 Bild 10): 50 -> 60 -> 40 rpm
  const StepSchedule s(50.0, {{10.0, 60.0}, {20.0, 40.0}});
  EXPECT_DOUBLE_EQ(s.value_at(0.0), 50.0);
  EXPECT_DOUBLE_EQ(s.value_at(9.999), 50.0);
  EXPECT_DOUBLE_EQ(s.value_at(10.0), 60.0);
  EXPECT_DOUBLE_EQ(s.value_at(19.99), 60.0);
  EXPECT_DOUBLE_EQ(s.value_at(20.0), 40.0);
  EXPECT_DOUBLE_EQ(s.value_at(1e6), 40.0);
  EXPECT_DOUBLE_EQ(s.value_at(-1.0), 50.0);
  EXPECT_DOUBLE_EQ(StepSchedule(3.0).value_at(5.0), 3.0);
}

TEST(StepSchedule, RejectsUnorderedOrNonFiniteSteps) {
  EXPECT_THROW(StepSchedule(0.0, {{5.0, 1.0}, {5.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(StepSchedule(0.0, {{-1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(StepSchedule(0.0, {{1.0, std::nan("")}}), std::invalid_argument);
  try {
    StepSchedule(0.0, {{5.0, 1.0}, {4.0, 2.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step 1 time 4"), std::string::npos) << e.what();
  }
}

TEST(StepSchedule, LookupAllocatesNothing) {
  const StepSchedule s(50.0, {{10.0, 60.0}, {20.0, 40.0}});
  fesctl::testing::AllocationCounter counter;
  double sum = 0.0;
  for (int k = 0; k < 600; ++k) sum += s.value_at(0.05 * k);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_DOUBLE_EQ(sum, 200 * 50.0 + 200 * 60.0 + 200 * 40.0);
}

}  // namespace
}  // namespace fesctl::runtime
