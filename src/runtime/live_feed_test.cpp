#include "fesctl/runtime/live_feed.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fesctl/runtime/cadence_loop.hpp"
#include "fesctl/runtime/signal_recorder.hpp"
#include "fesctl/runtime/stop_reason.hpp"
#include "test_output_dir.hpp"

namespace fesctl::runtime {
namespace {

// A row of the cadence loop's recorder with recognisable values: column i holds 100 + i,
// except the ones set below (by hand: the channel order of CadenceLoop::channel_names).
std::vector<double> loop_row(const std::vector<std::string>& names, double t_s, StopReason stopped) {
  std::vector<double> row(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) row[i] = 100.0 + static_cast<double>(i);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "t_s") row[i] = t_s;
    if (names[i] == "stopped") row[i] = static_cast<double>(stopped);
  }
  return row;
}

double column_value(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return 100.0 + static_cast<double>(i);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(LiveFeed, ARowOfTheCadenceLoopMapsToItsNamedFields) {
  const auto names = CadenceLoop::channel_names(3);
  const LiveRowMap map(names);
  const LiveSample s = map.sample(loop_row(names, 1.25, StopReason::none), 7);
  EXPECT_EQ(s.trial, 7u);
  EXPECT_EQ(s.t_s, 1.25);
  EXPECT_EQ(s.cadence_rpm, column_value(names, "cadence_rpm"));
  EXPECT_EQ(s.reference_rpm, column_value(names, "reference_rpm"));
  EXPECT_EQ(s.angle_rad, column_value(names, "angle_rad"));
  EXPECT_EQ(s.torque_Nm, column_value(names, "torque_Nm"));
  EXPECT_EQ(s.resistance, column_value(names, "resistance"));
  ASSERT_EQ(s.channel_count, 3u);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_EQ(s.pulse_width_us[static_cast<std::size_t>(ch)],
              column_value(names, "pw_ch" + std::to_string(ch) + "_us"));
  }
  EXPECT_EQ(s.stop_code, 0);
  EXPECT_TRUE(s.stimulation_on());
}

TEST(LiveFeed, JsonHasTheStateFieldsNullForAbsentColumnsAndTheStopReasonByName) {
  const LiveRowMap map(std::vector<std::string>{"t_s", "cadence_rpm", "stopped", "pw_ch0_us"});
  const std::vector<double> running{0.5, 42.0, 0.0, 0.0};
  nlohmann::json j = to_json(map.sample(running, 0), "prbs", "Test PRBS");
  EXPECT_EQ(j["t_s"], 0.5);
  EXPECT_EQ(j["trial"], "prbs");
  EXPECT_EQ(j["stage"], "Test PRBS");
  EXPECT_EQ(j["cadence_rpm"], 42.0);
  EXPECT_TRUE(j["reference_rpm"].is_null());  // no such column
  EXPECT_EQ(j["pulse_width_us"], nlohmann::json::array({0.0}));
  EXPECT_EQ(j["stimulation_on"], false);  // the only channel is at 0 us
  EXPECT_TRUE(j["stop_reason"].is_null());
  const std::vector<double> stopped{0.55, 42.0, static_cast<double>(StopReason::operator_stop), 300.0};
  j = to_json(map.sample(stopped, 0), "prbs", "");
  EXPECT_EQ(j["stop_reason"], std::string(to_string(StopReason::operator_stop)));
  EXPECT_EQ(j["stimulation_on"], false);  // stopped: the supervisor forces every pulse to 0
}

TEST(LiveFeed, AStalledConsumerLosesStreamSamplesButNotTheLatestAndPublishNeverAllocates) {
  LiveFeed feed(4);
  const LiveRowMap map(CadenceLoop::channel_names(6));
  auto row = loop_row(CadenceLoop::channel_names(6), 0.0, StopReason::none);
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    row[0] = 0.05 * k;
    feed.publish(map.sample(row, 0));
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(feed.published(), 10u);
  EXPECT_EQ(feed.dropped(), 6u);  // a ring of 4: samples 5..10 found it full
  LiveSample s;
  for (std::uint64_t seq = 1; seq <= 4; ++seq) {
    ASSERT_TRUE(feed.try_pop(s));
    EXPECT_EQ(s.seq, seq);
  }
  EXPECT_FALSE(feed.try_pop(s));
  EXPECT_EQ(feed.latest().seq, 10u);
  EXPECT_DOUBLE_EQ(feed.latest().t_s, 0.45);
}

TEST(LiveFeed, ARecorderBuiltWhileAFeedIsInstalledPublishesEveryRowUnderItsJournalsName) {
  const auto dir = fesctl::test::fresh_output_dir("live_feed_recorder");
  LiveFeed feed;
  install_live_feed(&feed);
  const auto names = CadenceLoop::channel_names(2);
  {
    RecorderOptions ro;
    ro.csv_path = (dir / "ct_closed.csv").string();
    SignalRecorder rec(names, ro);
    auto row = loop_row(names, 0.0, StopReason::none);
    for (int k = 0; k < 5; ++k) {
      row[0] = 0.05 * k;
      rec.append(row);
    }
    rec.close();
  }
  install_live_feed(nullptr);
  RecorderOptions ro;
  ro.csv_path = (dir / "after.csv").string();
  SignalRecorder after(names, ro);  // no feed installed: publishes nothing
  after.append(loop_row(names, 9.0, StopReason::none));
  after.close();
  LiveSample s;
  int n = 0;
  while (feed.try_pop(s)) {
    EXPECT_EQ(feed.trial_name(s.trial), "ct_closed");
    EXPECT_DOUBLE_EQ(s.t_s, 0.05 * n);
    ++n;
  }
  EXPECT_EQ(n, 5);
}

}  // namespace
}  // namespace fesctl::runtime
