#pragma once
// The general linear polynomial model of identification (Ljung's family, which holds the
// thesis' Table 2.1 and the Box-Jenkins model of Schauer et al. 2002 eq. (1)):
//
//   A(q^-1) y(k) = q^-nk B(q^-1)/F(q^-1) u(k) + C(q^-1)/D(q^-1) e(k),   e white, var lambda
//
//   ARX     C = D = F = 1          thesis Table 2.1, Schauer et al. 2000 (1)
//   ARMAX   D = F = 1              thesis Table 2.1, §5.7.1, §6.3.1
//   OE      A = C = D = 1
//   BJ      A = 1                  Schauer et al. 2002 (1) (F there is the plant denominator)
//
// A, C, D, F are monic (first coefficient 1). All coefficients are stored lowest power of
// q^-1 first. ORDERS ARE POLYNOMIAL DEGREES (thesis (2.2)-(2.3)): na = deg A (na free
// coefficients a_1..a_na), nb = deg B (nb + 1 free coefficients b_0..b_nb, so nb = 0 is
// the single gain b_0), likewise nc, nd, nf. MATLAB's arx/armax/bj count coefficients
// instead: MATLAB nb = our nb + 1, and MATLAB's nk equals ours.
#include <string>
#include <vector>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/poly/polynomial.hpp"

namespace fesctl::ident {

using poly::Polynomial;

enum class ModelStructure { arx, armax, oe, bj };
std::string to_string(ModelStructure s);
/// "arx", "armax", "oe", "bj" (case-insensitive); throws naming the text otherwise.
ModelStructure parse_structure(const std::string& text);

/// Polynomial degrees and the input delay (see the header comment).
struct ModelOrders {
  int na = 0;
  int nb = 0;
  int nc = 0;
  int nd = 0;
  int nf = 0;
  int nk = 1;
  /// Throws std::invalid_argument naming the field when an order is negative or used by a
  /// structure that does not have that polynomial (e.g. nf for ARX, na for BJ).
  void validate(ModelStructure s) const;
  std::string to_string() const;
};

/// An identified (or simulated) model with its noise variance lambda.
struct PolynomialModel {
  ModelStructure structure = ModelStructure::arx;
  Polynomial A{1.0};
  Polynomial B{0.0};
  Polynomial C{1.0};
  Polynomial D{1.0};
  Polynomial F{1.0};
  int nk = 1;
  double Ts_s = 1.0;
  double noise_variance = 0.0;

  /// Input transfer function H_p = q^-nk B / (A F) (thesis (2.1)).
  model::TransferFunction plant() const;
  /// Deterministic response x = q^-nk B/(A F) u from rest (a "simulation").
  std::vector<double> simulate(const std::vector<double>& u) const;
  /// One-step prediction errors eps = D/C (A y - q^-nk B/F u): B/F u from rest (the
  /// plant at its operating point, so detrend first), A y and the FIR part D used only
  /// where they have real samples, eps = 0 for k < deg A + deg D.
  std::vector<double> residuals(const Dataset& data) const;
  /// horizon-step-ahead prediction y^(k|k-horizon) = y - Hbar_h eps, where Hbar_h holds the
  /// first horizon impulse-response coefficients of the noise model H = C/(A D).
  /// horizon 1 is the one-step predictor; horizon <= 0 means infinity (= simulate()).
  std::vector<double> predict(const Dataset& data, int horizon) const;
  /// Orders read off the stored coefficient counts (degree = size - 1).
  ModelOrders orders() const;
};

}  // namespace fesctl::ident
