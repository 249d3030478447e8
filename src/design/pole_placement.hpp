#pragma once
// Pole-placement feedback design (Schauer thesis §2.3.5): solve
//   Ā_cl = R̄ Ā + S̄ B̄,   Ā = R̄_d A-,   B̄ = S̄_d q^-nk B-                    (2.29)-(2.30)
// for the minimal-degree R̄ (deg B̄ - 1) and S̄ (deg Ā - 1) (2.40)-(2.41), after checking the
// admissible degree deg Ā_cl <= deg Ā + deg B̄ - 1 (2.39).
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::design {

struct PolePlacementSolution {
  poly::Polynomial R_bar;
  poly::Polynomial S_bar;
  int max_degree_A_cl_bar = 0;  ///< (2.39)
  double residual = 0.0;        ///< max |Ā R̄ + B̄ S̄ - Ā_cl|
};

/// deg Ā + deg B̄ - 1 (2.39).
int pole_placement_max_degree(const poly::Polynomial& A_bar, const poly::Polynomial& B_bar);

/// Throws std::invalid_argument naming the degrees when (2.39) fails, and
/// poly::NotCoprimeError when Ā and B̄ share a root.
PolePlacementSolution place_poles(const poly::Polynomial& A_bar, const poly::Polynomial& B_bar,
                                  const poly::Polynomial& A_cl_bar);

}  // namespace fesctl::design
