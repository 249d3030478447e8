#pragma once
// Equation-error estimators solved by linear least squares.
//
// ARX (thesis Table 2.1, Schauer et al. 2000 (1)-(3)): with the regressor
//   phi(k) = [-y(k-1) .. -y(k-na), u(k-nk) .. u(k-nk-nb)]^T
// y(k) = phi(k)^T theta + e(k), theta = [a_1..a_na, b_0..b_nb]. Rows k = max(na, nk+nb)
// .. N-1 form Phi theta = Y; cov = s^2 (Phi^T Phi)^-1 with s^2 = |Y - Phi theta|^2 / (rows - p).
// Solved from the normal equations (each entry of Phi^T Phi one dot product of slices of y
// and u, no Phi built; Cholesky after scaling to a unit diagonal) when that matrix is well
// conditioned, else by column-pivoting QR of Phi.
//
// IV: the same regression with instruments built from the input only (the ARX model's
// simulated output), consistent under coloured noise; it supplies OE/BJ starting points.
#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/estimate.hpp"
#include "fesctl/ident/polynomial_model.hpp"

namespace fesctl::ident {

/// Least-squares ARX; orders.nc/nd/nf must be 0. Throws std::invalid_argument when the
/// data are too short (fewer than 2 p + 10 usable rows) or the regression is rank
/// deficient (the message names the input as not persistently exciting).
/// automatic: normal equations by Cholesky when the scaled Phi^T Phi has reciprocal
/// condition >= 1e-7 (solution within ~1e-9 relative of QR), else QR; qr: always QR.
enum class ArxSolver { automatic, qr };

Estimate arx(const Dataset& data, const ModelOrders& orders, ArxSolver solver = ArxSolver::automatic);

/// Instrumental-variable estimate of B/A (orders na, nb, nk), instruments from an ARX
/// simulation; the covariance is the IV one. Used as an OE/BJ start.
Estimate iv(const Dataset& data, const ModelOrders& orders);

}  // namespace fesctl::ident
