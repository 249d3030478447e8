#pragma once
// Input-output models with a noise path, thesis Table 2.1 and at 2002 eq. (1):
//
//   A(q^-1) y(k) = q^-nk B(q^-1)/F(q^-1) u(k) + C(q^-1)/D(q^-1) e(k)
//
//   ARX      F = C = D = 1        y = q^-nk B/A u + 1/A e
//   ARARX    F = C = 1            y = q^-nk B/A u + 1/(D A) e
//   ARMAX    F = D = 1            y = q^-nk B/A u + C/A e
//   ARARMAX  F = 1                y = q^-nk B/A u + C/(D A) e
//   BJ       A = 1                y = q^-nk B/F u + C/D e          (at 2002 eq. (1))
//
// A, D and F are monic (first coefficient 1); e is white noise. In the cycling paper the
// deterministic part of D is the disturbance polynomial (Table 2.2), e.g.
// D = (1 - q^-1)(1 - 2 cos(f_d Ts) q^-1 + q^-2) (at 2002 eq. (2)).
#include <string>
#include <vector>

#include "fesctl/model/transfer_function.hpp"

namespace fesctl::model {

enum class ModelStructure { ARX, ARARX, ARMAX, ARARMAX, BoxJenkins };
std::string to_string(ModelStructure s);

class PolynomialModel {
 public:
  /// General form; throws std::invalid_argument naming the polynomial when A, D or F is
  /// not monic, Ts_s <= 0 or nk < 0. The structure is the most specific of Table 2.1 that
  /// fits (BoxJenkins when A = 1 and F != 1; F != 1 with A != 1 is reported as BoxJenkins
  /// too, the general form).
  PolynomialModel(Polynomial A, Polynomial B, Polynomial C, Polynomial D, Polynomial F, int nk, double Ts_s);

  static PolynomialModel arx(Polynomial A, Polynomial B, int nk, double Ts_s);
  static PolynomialModel ararx(Polynomial A, Polynomial B, Polynomial D, int nk, double Ts_s);
  static PolynomialModel armax(Polynomial A, Polynomial B, Polynomial C, int nk, double Ts_s);
  static PolynomialModel ararmax(Polynomial A, Polynomial B, Polynomial C, Polynomial D, int nk, double Ts_s);
  static PolynomialModel box_jenkins(Polynomial B, Polynomial C, Polynomial D, Polynomial F, int nk, double Ts_s);

  const Polynomial& A() const { return A_; }
  const Polynomial& B() const { return B_; }
  const Polynomial& C() const { return C_; }
  const Polynomial& D() const { return D_; }
  const Polynomial& F() const { return F_; }
  int nk() const { return nk_; }
  double Ts_s() const { return Ts_s_; }
  ModelStructure structure() const { return structure_; }

  /// H_p = q^-nk B / (A F).
  TransferFunction plant() const;
  /// H_d = C / (A D) (nk = 0).
  TransferFunction noise() const;

  /// y(k) = H_p u(k) + H_d e(k), zero initial conditions; u and e of equal length.
  std::vector<double> simulate(const std::vector<double>& u, const std::vector<double>& e) const;

 private:
  Polynomial A_, B_, C_, D_, F_;
  int nk_;
  double Ts_s_;
  ModelStructure structure_;
};

}  // namespace fesctl::model
