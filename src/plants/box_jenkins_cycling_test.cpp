// Box-Jenkins identification with the known disturbance polynomial of seed 000 (1)-(2) on
// the virtual cyclist, against output error on the same record (the `fesctl simulate
// cycling --subject S1 --duration-s 400 --seed 3 --prbs-mean-us 300 --prbs-amplitude-us 50
// --prbs-hold 40` record, identified after cutting 20 s and removing the linear drift).
// Reference: OE on the same record, which the plants tests already hold to seed 000
// Tabelle 2 (M1 within 25 %). Before the unfiltered output-error start existed, every BJ
// start came from D-filtered data and the fit collapsed to B = -1.4e-4, fit -0.0 %.
#ifdef FESCTL_HAVE_IDENT
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fesctl/ident/identify.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/plants/cycling_run.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"

namespace fesctl::plants {
namespace {

ident::Dataset prbs_record() {
  const VirtualSubject s = subject_preset("S1");
  CyclingRunOptions run;
  run.duration_s = 400.0;
  run.seed = 3;
  ident::PrbsOptions p;
  p.samples = 8000;
  p.hold_samples = 40;
  p.mean = 300.0;
  p.amplitude = 50.0;
  const std::vector<double> u = ident::prbs(p);
  const CyclingRecord r = simulate_cycling(s, run, [&u](std::size_t k) { return u[k]; });
  return ident::Dataset(r.pulse_width_us, r.cadence_rpm, run.sample_period_s, {"pulse_width", "us"},
                        {"cadence", "rpm"});
}

ident::IdentifyOptions options(ident::ModelStructure s, const ident::ModelOrders& o) {
  ident::IdentifyOptions opt;
  opt.structure = s;
  opt.orders = o;
  opt.detrend = ident::Detrend::linear;
  opt.transient_s = 20.0;
  return opt;
}

TEST(BoxJenkinsOnTheVirtualCyclist, FixedDisturbancePolynomialAgreesWithOutputError) {
  const ident::Dataset d = prbs_record();
  const ident::Identification oe = ident::identify(d, options(ident::ModelStructure::oe, {0, 0, 0, 0, 1, 3}));
  ident::IdentifyOptions bj_opt = options(ident::ModelStructure::bj, {0, 0, 1, 0, 1, 3});
  bj_opt.pem.fixed_D = poly::Polynomial{1.0, -2.9319, 2.9319, -1.0};
  const ident::Identification bj = ident::identify(d, bj_opt);
  const double g_oe = oe.estimate.model.plant().dc_gain();
  const double g_bj = bj.estimate.model.plant().dc_gain();
  std::printf("[ gains    ] OE %.4f rpm/us (fit %.1f %%, %s); BJ %.4f rpm/us (fit %.1f %%, %s: %s) B=%s F=%s C=%s\n",
              g_oe, oe.validation.fit_percent, ident::to_string(oe.estimate.termination).c_str(), g_bj,
              bj.validation.fit_percent, ident::to_string(bj.estimate.termination).c_str(),
              bj.estimate.termination_detail.c_str(), bj.estimate.model.B.to_string().c_str(),
              bj.estimate.model.F.to_string().c_str(), bj.estimate.model.C.to_string().c_str());
  // The bound: within 25 % of the OE gain (measured: 0.2567 vs 0.2488 rpm/us).
  EXPECT_NEAR(g_bj, g_oe, 0.25 * g_oe);
  EXPECT_TRUE(bj.estimate.converged) << bj.estimate.termination_detail;
  EXPECT_GT(bj.validation.fit_percent, 0.8 * oe.validation.fit_percent);
}

}  // namespace
}  // namespace fesctl::plants
#endif
