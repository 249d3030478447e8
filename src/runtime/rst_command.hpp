#pragma once
// The cadence controller in the loop: control::Rst (RST law with anti-windup, thesis
// (2.69), (2.76)-(2.77)) as the loop's intensity command, w(k) = Rst::step(r(k), v(k)).
// The supervisor's limits sit outside the controller's own saturation [u_min, u_max]; when
// the supervisor stops stimulation the controller's state is left alone (a stopped test is
// not resumed). Allocation-free.
#include "fesctl/control/rst.hpp"
#include "fesctl/runtime/loop_interfaces.hpp"

namespace fesctl::runtime {

class RstCommand final : public IntensityCommand {
 public:
  explicit RstCommand(control::Rst& rst) : rst_(rst) {}
  double pulse_width_us(const CommandInputs& in) noexcept override {
    return rst_.step(in.reference_rpm, in.cadence_rpm);
  }

 private:
  control::Rst& rst_;
};

}  // namespace fesctl::runtime
