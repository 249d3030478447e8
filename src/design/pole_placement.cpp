#include "fesctl/design/pole_placement.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "fesctl/poly/algebra.hpp"

namespace fesctl::design {

int pole_placement_max_degree(const poly::Polynomial& A_bar, const poly::Polynomial& B_bar) {
  return A_bar.degree() + B_bar.degree() - 1;  // (2.39)
}

PolePlacementSolution place_poles(const poly::Polynomial& A_bar, const poly::Polynomial& B_bar,
                                  const poly::Polynomial& A_cl_bar) {
  PolePlacementSolution out;
  out.max_degree_A_cl_bar = pole_placement_max_degree(A_bar, B_bar);
  if (A_cl_bar.degree() > out.max_degree_A_cl_bar) {
    throw std::invalid_argument("pole placement: deg Ā_cl = " + std::to_string(A_cl_bar.degree()) +
                                " exceeds the admissible degree (2.39) deg Ā + deg B̄ - 1 = " +
                                std::to_string(A_bar.degree()) + " + " + std::to_string(B_bar.degree()) +
                                " - 1 = " + std::to_string(out.max_degree_A_cl_bar) +
                                "; use lower-order rise-time polynomials");
  }
  poly::DiophantineSolution d = poly::solve_diophantine(A_bar, B_bar, A_cl_bar);  // (2.30)-(2.32)
  out.R_bar = std::move(d.R);
  out.S_bar = std::move(d.S);
  out.residual = d.residual;
  return out;
}

}  // namespace fesctl::design
