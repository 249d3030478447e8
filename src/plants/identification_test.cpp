// The presets against seed 000 Tabelle 2 (= thesis Table 6.2): a PRBS test around 50 rpm
// (pulse width 300 +- 50 us, each level held a multiple of 40 samples of 50 ms, 400 s,
// nominal resistance) is identified as a first-order model with nk = 3, here by an
// exhaustive output-error fit and by least-squares ARX (test_support.hpp), after cutting
// 20 s and removing the linear fatigue drift (seed 000 §4.1, thesis §6.3.4).
//   M1 = 0.0035 q^-3 / (1 - 0.985 q^-1): DC gain 0.2333 rpm/us, tau = -Ts/ln 0.985 = 3.31 s
//   M2 = 0.0039 q^-3 / (1 - 0.968 q^-1): DC gain 0.1219 rpm/us, tau = -Ts/ln 0.968 = 1.54 s
#include <gtest/gtest.h>

#include "fesctl/plants/test_support.hpp"

namespace fesctl::plants {
namespace {

struct Target {
  const char* subject;
  double b0, f1;
};

class Identification : public ::testing::TestWithParam<Target> {};

TEST_P(Identification, PrbsTestIdentifiesTheSeedModelWithin25Percent) {
  const Target target = GetParam();
  const VirtualSubject s = subject_preset(target.subject);
  const std::vector<double> u = test::prbs(8000, 300.0, 50.0, 40);
  const test::Trace tr = test::run_open_loop(s, 8000, [&u](int k) { return u[k]; }, 3);
  std::vector<double> uu(tr.pulse_width_us.begin() + 400, tr.pulse_width_us.end());
  std::vector<double> yy(tr.cadence_rpm.begin() + 400, tr.cadence_rpm.end());
  EXPECT_NEAR(test::mean(yy, 0, yy.size()), 50.0, 7.0);
  test::detrend(uu, yy);
  const test::FirstOrderModel seed{target.b0, target.f1};
  const double Ts = 0.05;
  for (const test::FirstOrderModel& m : {test::fit_output_error(uu, yy, 3), test::fit_arx(uu, yy, 3)}) {
    EXPECT_NEAR(m.dc_gain(), seed.dc_gain(), 0.25 * seed.dc_gain()) << target.subject;
    EXPECT_NEAR(m.time_constant_s(Ts), seed.time_constant_s(Ts), 0.25 * seed.time_constant_s(Ts))
        << target.subject;
  }
}

INSTANTIATE_TEST_SUITE_P(SeedModels, Identification,
                         ::testing::Values(Target{"S1", 0.0035, 0.985}, Target{"S2", 0.0039, 0.968}),
                         [](const ::testing::TestParamInfo<Target>& p) { return std::string(p.param.subject); });

}  // namespace
}  // namespace fesctl::plants
