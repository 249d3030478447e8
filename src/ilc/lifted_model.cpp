#include "fesctl/ilc/lifted_model.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "fesctl/ilc/lifted_system.hpp"

namespace fesctl::ilc {

int relative_degree(const model::TransferFunction& G) {
  const int count = G.nk() + G.B().size() + 1;
  const std::vector<double> h = G.impulse_response(count);
  return relative_degree(h);
}

Eigen::MatrixXd lifted_matrix(const model::TransferFunction& G, int pass_length,
                              std::optional<int> phase_lead) {
  const int phi = phase_lead.value_or(relative_degree(G));
  if (pass_length < 1)
    throw std::invalid_argument("lifted_matrix: pass_length must be >= 1, got " +
                                std::to_string(pass_length));
  if (phi < 0)
    throw std::invalid_argument("lifted_matrix: phase_lead must be >= 0, got " +
                                std::to_string(phi));
  const std::vector<double> h = G.impulse_response(pass_length + phi);
  return lifted_matrix(h, phi, pass_length);
}

}  // namespace fesctl::ilc
