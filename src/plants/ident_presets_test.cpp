// The presets S1/S2 through the identification module, as the isotonic session does it:
// Test PRBS (seed 000 §4.1, thesis §6.3.3: pulse width 300 +- 50 us, each level held 40
// samples of 50 ms, 400 s at the nominal resistance), first 20 s cut, mean and linear
// fatigue drift removed, delay by correlation analysis, then first-order models with
// nk = 3 (deg F = 1, deg B = 0) by the prediction-error method. Targets, seed 000
// Tabelle 2 / thesis Table 6.2 (tau = -Ts / ln f1):
//   M1 = 0.0035 q^-3 / (1 - 0.985 q^-1): DC gain 0.2333 rpm/us, tau 3.31 s
//   M2 = 0.0039 q^-3 / (1 - 0.968 q^-1): DC gain 0.1219 rpm/us, tau 1.54 s
#ifdef FESCTL_HAVE_IDENT
#include <gtest/gtest.h>

#include <cmath>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/delay.hpp"
#include "fesctl/ident/pem.hpp"
#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/plants/cycling_run.hpp"

namespace fesctl::plants {
namespace {

struct Target {
  const char* subject;
  double b0, f1;
};

class IdentPresets : public ::testing::TestWithParam<Target> {};

TEST_P(IdentPresets, PrbsTestIdentifiesTheSeedModelWithin25Percent) {
  const Target target = GetParam();
  ident::PrbsOptions prbs;
  prbs.samples = 8000;
  prbs.hold_samples = 40;
  prbs.mean = 300.0;
  prbs.amplitude = 50.0;
  const std::vector<double> u = ident::prbs(prbs);
  CyclingRunOptions run;
  run.duration_s = 400.0;
  run.seed = 3;
  const CyclingRecord r = simulate_cycling(subject_preset(target.subject), run, [&u](std::size_t k) { return u[k]; });
  const ident::Dataset raw(std::vector<double>(r.pulse_width_us.begin() + 400, r.pulse_width_us.end()),
                           std::vector<double>(r.cadence_rpm.begin() + 400, r.cadence_rpm.end()), 0.05);
  const ident::Dataset data = ident::detrend(raw, ident::Detrend::linear).data;

  // The delay by correlation needs a faster input than the 2 s hold (with it even data
  // simulated from M1 itself give nk = 10): a second test with levels held 5 samples.
  prbs.hold_samples = 5;
  const std::vector<double> fast = ident::prbs(prbs);
  const CyclingRecord rf = simulate_cycling(subject_preset(target.subject), run, [&fast](std::size_t k) { return fast[k]; });
  const ident::Dataset fast_data = ident::detrend(
      ident::Dataset(std::vector<double>(rf.pulse_width_us.begin() + 400, rf.pulse_width_us.end()),
                     std::vector<double>(rf.cadence_rpm.begin() + 400, rf.cadence_rpm.end()), 0.05),
      ident::Detrend::linear).data;
  const ident::DelayEstimate delay = ident::estimate_delay(fast_data);
  EXPECT_GE(delay.nk, 2) << target.subject;
  EXPECT_LE(delay.nk, 4) << target.subject;

  const double seed_dc = target.b0 / (1.0 - target.f1);
  const double seed_tau = -0.05 / std::log(target.f1);
  ident::ModelOrders orders;
  orders.nb = 0;
  orders.nf = 1;
  orders.nk = 3;
  for (const ident::Estimate& e : {ident::oe(data, orders), ident::bj(data, [] {
                                     ident::ModelOrders o;
                                     o.nb = 0, o.nf = 1, o.nc = 2, o.nd = 2, o.nk = 3;
                                     return o;
                                   }())}) {
    const double f1 = -e.model.F.coeffs().at(1);
    const double dc = e.model.plant().dc_gain();
    const double tau = -0.05 / std::log(f1);
    EXPECT_NEAR(dc, seed_dc, 0.25 * seed_dc) << target.subject << " " << ident::to_string(e.model.structure);
    EXPECT_NEAR(tau, seed_tau, 0.25 * seed_tau) << target.subject << " " << ident::to_string(e.model.structure);
    RecordProperty(std::string(target.subject) + "_" + ident::to_string(e.model.structure),
                   "b0=" + std::to_string(e.model.B.coeffs().at(0)) + " f1=" + std::to_string(f1) +
                       " dc=" + std::to_string(dc) + " tau=" + std::to_string(tau));
  }
}

INSTANTIATE_TEST_SUITE_P(SeedModels, IdentPresets,
                         ::testing::Values(Target{"S1", 0.0035, 0.985}, Target{"S2", 0.0039, 0.968}),
                         [](const ::testing::TestParamInfo<Target>& p) { return std::string(p.param.subject); });

}  // namespace
}  // namespace fesctl::plants
#endif
