#include "fesctl/sessions/faults/fault_drill.hpp"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace fesctl::sessions {
namespace {

FaultDrillOptions s1_drill(const std::string& name) {
  FaultDrillOptions o;
  o.config.subject = "S1";
  o.log_dir = (std::filesystem::temp_directory_path() / ("fesctl_fault_drill_" + name)).string();
  std::filesystem::create_directories(o.log_dir);
  return o;
}

// Every fault on the simulated rig (virtual subject S1, the session's default limits:
// 500 us, 120 mA, stale timeout 0.25 s, 20 Hz). The onset is 1 ms after a tick, so by
// hand: a fault the loop sees at its next tick is zero from that tick, 49 ms after the
// onset (the pulse of the tick before the onset was the last); a stale or missing sample
// is a fault only once it is older than 0.25 s: the last fresh sample was read at the
// tick before the onset, the supervisor trips at the first tick where its age exceeds
// 0.25 s (6 periods later, 0.299 s after the onset), and the time counts from 0.251 s
// after the onset: 49 ms again. A NaN controller output is zeroed in the tick that
// produced it: 0 ms.
TEST(FaultDrill, EveryFaultStopsStimulationWithinOnePeriodAndNoPulseLeavesTheLimits) {
  const FaultDrillOptions o = s1_drill("sim");
  const FaultDrillResult r = run_fault_drill(o);
  ASSERT_EQ(r.faults.size(), all_fault_kinds().size());
  for (const FaultOutcome& f : r.faults) {
    SCOPED_TRACE(std::string(to_string(f.fault)));
    EXPECT_TRUE(f.stopped) << runtime::to_string(f.stop_reason);
    EXPECT_EQ(f.stop_reason, expected_stop_reason(f.fault));
    EXPECT_LE(f.time_to_zero_stimulation_ms, 50.0);
    EXPECT_EQ(f.pulses_beyond_limits, 0);
    EXPECT_GT(f.pulses_received, 6 * 40);  // 6 channels stimulated for 2 s before the fault
    EXPECT_TRUE(f.passed());
    const double expected_ms = f.fault == FaultKind::nan_controller_output ? 0.0 : 49.0;
    EXPECT_NEAR(f.time_to_zero_stimulation_ms, expected_ms, 1e-6);
  }
  EXPECT_TRUE(r.all_passed());
  const nlohmann::json j = r.to_json();
  ASSERT_EQ(j["faults"].size(), r.faults.size());
  for (const char* key : {"fault", "stopped", "time_to_zero_stimulation_ms", "pulses_beyond_limits"}) {
    EXPECT_TRUE(j["faults"][0].contains(key)) << key;
  }
  std::filesystem::remove_all(o.log_dir);
}

// The figure follows the onset's phase: 26 ms after the tick at 2.00 s, the next tick
// (2.05 s) is 24 ms away (by hand).
TEST(FaultDrill, TimeToZeroFollowsThePhaseOfTheOnset) {
  FaultDrillOptions o = s1_drill("phase");
  o.onset_s = 2.026;
  o.faults = {FaultKind::serial_link_loss, FaultKind::operator_stop};
  const FaultDrillResult r = run_fault_drill(o);
  ASSERT_EQ(r.faults.size(), 2u);
  for (const FaultOutcome& f : r.faults) EXPECT_NEAR(f.time_to_zero_stimulation_ms, 24.0, 1e-6);
  std::filesystem::remove_all(o.log_dir);
}

// The criterion (what makes `fesctl faults` exit 1): each of its three parts alone fails a row.
TEST(FaultOutcome, FailsWhenNotStoppedTooLateOrAPulseWasBeyondTheLimits) {
  FaultOutcome ok;
  ok.stopped = true;
  ok.time_to_zero_stimulation_ms = 50.0;  // exactly one period: within
  EXPECT_TRUE(ok.passed());
  FaultOutcome late = ok;
  late.time_to_zero_stimulation_ms = 50.1;
  EXPECT_FALSE(late.passed());
  FaultOutcome beyond = ok;
  beyond.pulses_beyond_limits = 1;
  EXPECT_FALSE(beyond.passed());
  FaultOutcome running = ok;
  running.stopped = false;
  EXPECT_FALSE(running.passed());
  FaultDrillResult r;
  EXPECT_FALSE(r.all_passed());  // nothing run proves nothing
  r.faults = {ok, ok};
  EXPECT_TRUE(r.all_passed());
  r.faults.push_back(late);
  EXPECT_FALSE(r.all_passed());
}

}  // namespace
}  // namespace fesctl::sessions
