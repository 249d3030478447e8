#include "fesctl/ident/estimate.hpp"

#include <algorithm>
#include <cmath>

namespace fesctl::ident {

std::string to_string(Termination t) {
  switch (t) {
    case Termination::closed_form: return "closed_form";
    case Termination::converged: return "converged";
    case Termination::stalled: return "stalled";
    case Termination::at_bound: return "at_bound";
    case Termination::iteration_limit: return "iteration_limit";
    case Termination::unidentifiable: return "unidentifiable";
  }
  return "unknown";
}

double Estimate::aic() const {
  return static_cast<double>(samples_used) * std::log(std::max(loss, 1e-300)) +
         2.0 * static_cast<double>(theta.size());
}

}  // namespace fesctl::ident
