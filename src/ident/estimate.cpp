#include "fesctl/ident/estimate.hpp"

#include <algorithm>
#include <cmath>

namespace fesctl::ident {

double Estimate::aic() const {
  return static_cast<double>(samples_used) * std::log(std::max(loss, 1e-300)) +
         2.0 * static_cast<double>(theta.size());
}

}  // namespace fesctl::ident
