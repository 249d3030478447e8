// The smoothness analysis (thesis §4.6.2) on a journal the isotonic session wrote: the
// simulated S1 shows the cadence ripple at once and twice the cadence frequency (Fig. 4.18),
// and the sampled pattern starts late and stops early in every cycle (Figs. 4.15, 4.19).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "fesctl/ident/dataset_csv.hpp"
#include "fesctl/sessions/common/smoothness_analysis.hpp"
#include "fesctl/sessions/isotonic/isotonic_session.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

namespace fs = std::filesystem;

TEST(IsotonicSmoothness, SimulatedJournalHasPeaksAtOnceAndTwiceTheCadence) {
  // The example session, shortened: Test DR holds 50 rpm for its first 18 s (then steps the
  // resistance), the steady window analysed here.
  IsotonicConfig c = load_isotonic_config("examples/isotonic_cadence.toml");
  c.subject = "S1";
  c.compare_without_sd = false;
  c.prbs.duration_s = 80.0;
  c.prbs.trim_start_s = 10.0;
  c.ct.duration_s = 20.0;
  c.ct.reference_rpm = runtime::StepSchedule(50.0, {{10.0, 60.0}});
  c.dr.duration_s = 30.0;
  c.dr.resistance =
      runtime::StepSchedule(c.dr.resistance.initial(), {{18.0, 0.6 * c.dr.resistance.initial()}});
  IsotonicSessionOptions o;
  o.out_dir = fesctl::test::fresh_output_dir("isotonic_smoothness").string();
  o.plots = false;
  SessionDevices devices = open_isotonic_devices(c, "sim");
  const IsotonicSessionResult r = run_isotonic_session(c, devices, o);
  ASSERT_TRUE(r.design_accepted);

  const std::optional<ChannelInterval> ci = channel_from_summary(r.document, 0);
  ASSERT_TRUE(ci.has_value());
  EXPECT_EQ(ci->muscle,
            "right_quadriceps");  // S1's channel 0: 55-155 deg, T_L 150 ms (no link latency in simulation)
  EXPECT_NEAR(stim::rad_to_deg(ci->start_rad), 55.0, 1e-9);
  EXPECT_NEAR(stim::rad_to_deg(ci->stop_rad), 155.0, 1e-9);
  EXPECT_NEAR(ci->latency_s, 0.15, 1e-9);

  SmoothnessOptions so;
  so.to_s = 18.0;
  so.interval = ci;
  const ident::CsvTable journal = ident::read_csv_table(o.out_dir + "/logs/dr.csv");
  const SmoothnessAnalysis a = analyze_smoothness(journal, "dr.csv", so);
  EXPECT_NEAR(a.mean_cadence_rpm, 50.0, 1.5);
  EXPECT_GT(a.revolutions, 14.0);
  const double bin_rad_s = 2.0 * 3.141592653589793 / (static_cast<double>(a.samples) * a.Ts_s);
  ASSERT_EQ(a.harmonics.size(), 2u);
  for (const CadenceHarmonic& h : a.harmonics) {
    SCOPED_TRACE(h.harmonic);
    // the largest bin within half a cadence frequency lies within a bin of h x cadence, is a
    // local maximum and stands far above the spectrum's floor
    EXPECT_LE(std::abs(h.peak.omega_rad_s - h.expected_omega_rad_s), 1.01 * bin_rad_s);
    EXPECT_TRUE(h.peak.local_maximum);
    EXPECT_GT(h.peak.amplitude, 5.0 * a.median_amplitude_rpm);
  }
  // Fig. 4.15: decisions at the sampled angles only start late and stop early, so each
  // cycle's virtual static interval lies inside the specified one, and is shorter on average.
  ASSERT_GE(a.cycles.size(), 10u);
  for (const stim::VirtualStaticInterval& cyc : a.cycles) {
    EXPECT_GE(cyc.start_rad, ci->start_rad - 1e-9);
    EXPECT_LE(cyc.stop_rad, ci->stop_rad + 1e-9);
  }
  EXPECT_LT(a.mean_length_rad, ci->stop_rad - ci->start_rad);
  // every number of the document is finite (JSON has no NaN; nlohmann writes it as null)
  EXPECT_EQ(to_json(a).dump().find("null"), std::string::npos);
}

TEST(IsotonicSmoothness, JournalWithoutCadenceNamesTheColumn) {
  const ident::CsvTable t = ident::parse_csv("t_s,angle_rad\n0,0\n0.05,0.1\n", "j.csv");
  try {
    (void)analyze_smoothness(t, "j.csv", {});
    FAIL() << "a journal without cadence must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cadence_rpm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("angle_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fesctl::sessions
