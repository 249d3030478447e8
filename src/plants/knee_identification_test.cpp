// §2.1 on the virtual knee: a 40 s PRBS at the operating point from the ramp, ARX with
// na = 2, nb = 0, nk = 2 (the structure the paper selected), compared with model (14).
#ifdef FESCTL_HAVE_IDENT
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/plants/knee_experiments.hpp"

namespace fesctl::plants {
namespace {

TEST(KneeIdentification, ArxFromA40sPrbsIsCloseToModel14) {
  VirtualKnee knee(knee_preset("IFAC2000"), 3);
  const KneeRecord ramp = run_knee_ramp(knee, 60.0);
  const KneeOperatingPoint op = knee_operating_point_from_ramp(ramp, 0.7);
  ident::PrbsOptions o;
  o.samples = 400;  // 40 s at Ts = 100 ms
  o.hold_samples = 2;
  o.mean = op.pulse_width_us;
  o.amplitude = 15.0;
  const std::vector<double> u = ident::prbs(o);
  VirtualKnee fresh(knee_preset("IFAC2000"), 3);
  const KneeRecord rec = run_knee_prbs(fresh, op.pulse_width_us, u);
  std::vector<double> du(rec.pulse_width_us), dy(rec.angle);
  double mu = 0.0, my = 0.0;
  for (std::size_t k = 0; k < du.size(); ++k) mu += du[k], my += dy[k];
  mu /= static_cast<double>(du.size());
  my /= static_cast<double>(dy.size());
  for (std::size_t k = 0; k < du.size(); ++k) du[k] -= mu, dy[k] -= my;
  ident::ModelOrders orders;
  orders.na = 2;
  orders.nb = 0;
  orders.nk = 2;
  const ident::Estimate est = ident::arx(ident::Dataset(du, dy, rec.Ts_s), orders);
  const model::TransferFunction g = est.model.plant();
  const auto poles = g.poles();
  std::cout << "operating point " << op.pulse_width_us << " us; ARX A = [" << g.A()[0] << ", "
            << g.A()[1] << ", " << g.A()[2] << "], b0 = " << g.B()[0] << ", gain " << g.dc_gain()
            << ", poles " << poles[0] << " " << poles[1] << "\n";
  EXPECT_NEAR(g.dc_gain() / (0.0005534 / 0.2), 1.0, 0.2);
  const std::complex<double> p14{0.605, std::sqrt(0.41 - 0.605 * 0.605)};
  const std::complex<double> p = poles[0].imag() >= 0.0 ? poles[0] : poles[1];
  EXPECT_LT(std::abs(p - p14), 0.1);
}

}  // namespace
}  // namespace fesctl::plants
#endif
