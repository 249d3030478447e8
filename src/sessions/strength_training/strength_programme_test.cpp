// The strengthening programme's envelope (thesis §4.5) and Table 4.4; golden values by hand.
#include "fesctl/sessions/strength_training/strength_programme.hpp"

#include <array>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

namespace fesctl::sessions {
namespace {

using stim::MuscleGroup;

StrengthProgramme two_groups() {
  return StrengthProgramme({}, {{"right_quadriceps", MuscleGroup::quadriceps, 0, 90.0, 200.0},
                                {"left_quadriceps", MuscleGroup::quadriceps, 1, 80.0, 200.0},
                                {"right_hamstrings", MuscleGroup::hamstrings, 2, 70.0, 200.0}});
}

TEST(StrengthProgramme, EnvelopeRampsHoldsRampsAndPausesPerGroup) {
  const StrengthProgramme p = two_groups();
  EXPECT_DOUBLE_EQ(p.timing().cycle_s(), 24.0);  // 2 x (2 + 6 + 2 + 2)
  // quadriceps phase 0-12 s: ramp to 2 s, hold to 8 s, ramp down to 10 s, pause to 12 s
  EXPECT_DOUBLE_EQ(p.state_at(0.0).envelope, 0.0);
  EXPECT_DOUBLE_EQ(p.state_at(1.0).envelope, 0.5);
  EXPECT_DOUBLE_EQ(p.state_at(5.0).envelope, 1.0);
  EXPECT_DOUBLE_EQ(p.state_at(9.5).envelope, 0.25);
  EXPECT_DOUBLE_EQ(p.state_at(11.0).envelope, 0.0);
  EXPECT_EQ(p.state_at(11.0).group, MuscleGroup::quadriceps);
  // hamstrings phase 12-24 s
  EXPECT_EQ(p.state_at(13.0).group, MuscleGroup::hamstrings);
  EXPECT_DOUBLE_EQ(p.state_at(13.0).envelope, 0.5);
  // the next cycle
  EXPECT_EQ(p.state_at(25.5).group, MuscleGroup::quadriceps);
  EXPECT_DOUBLE_EQ(p.state_at(25.5).envelope, 0.75);
  EXPECT_EQ(p.state_at(25.5).cycle, 1);
}

TEST(StrengthProgramme, PulsesOnlyTheActiveGroupAndAllocatesNothing) {
  const StrengthProgramme p = two_groups();
  std::array<stim::ChannelPulse, stim::kMaxStimChannels> out{};
  fesctl::testing::AllocationCounter counter;
  const int quads = p.pulses_at(1.0, out);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(quads, 2);
  EXPECT_DOUBLE_EQ(out[0].current_mA, 90.0);
  EXPECT_DOUBLE_EQ(out[0].pulse_width_us, 100.0);  // 200 us x 0.5
  EXPECT_DOUBLE_EQ(out[1].pulse_width_us, 100.0);
  EXPECT_DOUBLE_EQ(out[2].pulse_width_us, 0.0);
  EXPECT_EQ(p.pulses_at(18.0, out), 1);  // hamstrings hold
  EXPECT_DOUBLE_EQ(out[2].pulse_width_us, 200.0);
  EXPECT_DOUBLE_EQ(out[0].pulse_width_us, 0.0);
  EXPECT_EQ(p.pulses_at(23.0, out), 0);  // pause
}

TEST(StrengthProgramme, RejectsWhatTheProgrammeDoesNotTrain) {
  EXPECT_THROW(StrengthProgramme({}, {{"right_gluteus", MuscleGroup::gluteus, 4, 70.0, 200.0}}),
               std::invalid_argument);
  EXPECT_THROW(StrengthProgramme({}, {{"a_quadriceps", MuscleGroup::quadriceps, 0, 70.0, 200.0},
                                      {"b_hamstrings", MuscleGroup::hamstrings, 0, 70.0, 200.0}}),
               std::invalid_argument);
  StrengthPhaseTiming empty{0.0, 0.0, 0.0, 2.0};
  EXPECT_THROW(StrengthProgramme(empty, {}), std::invalid_argument);
}

TEST(StrengthProgramme, WeeklyScheduleOfTable44) {
  EXPECT_DOUBLE_EQ(regime_for_week(1).bout_min, 15.0);
  EXPECT_EQ(regime_for_week(1).bouts_per_day, 2);
  EXPECT_DOUBLE_EQ(regime_for_week(3).bout_min, 30.0);
  EXPECT_EQ(regime_for_week(40).alternative, "1x60 min");
  EXPECT_THROW(regime_for_week(53), std::invalid_argument);
  EXPECT_THROW(regime_for_week(0), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::sessions
