#include "fesctl/model/noise_model.hpp"

#include <cmath>
#include <stdexcept>

#include "fesctl/model/filter.hpp"

namespace fesctl::model {

namespace {

void require_monic(const Polynomial& p, const char* name) {
  if (p[0] != 1.0) {
    throw std::invalid_argument(std::string("PolynomialModel: ") + name + " = " + p.to_string() +
                                " must be monic (first coefficient 1)");
  }
}

bool is_one(const Polynomial& p) { return p.degree() == 0 && p[0] == 1.0; }

}  // namespace

std::string to_string(ModelStructure s) {
  switch (s) {
    case ModelStructure::ARX: return "ARX";
    case ModelStructure::ARARX: return "ARARX";
    case ModelStructure::ARMAX: return "ARMAX";
    case ModelStructure::ARARMAX: return "ARARMAX";
    case ModelStructure::BoxJenkins: return "BJ";
  }
  return "?";
}

PolynomialModel::PolynomialModel(Polynomial A, Polynomial B, Polynomial C, Polynomial D, Polynomial F, int nk,
                                 double Ts_s)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)), F_(std::move(F)), nk_(nk), Ts_s_(Ts_s) {
  if (!std::isfinite(Ts_s) || !(Ts_s > 0.0)) {
    throw std::invalid_argument("PolynomialModel: sample time Ts_s = " + std::to_string(Ts_s) + " must be positive");
  }
  if (nk < 0) throw std::invalid_argument("PolynomialModel: delay nk = " + std::to_string(nk) + " must be >= 0");
  require_monic(A_, "A");
  require_monic(D_, "D");
  require_monic(F_, "F");
  const bool noise_shaped = !is_one(C_) || !is_one(D_);
  if (!is_one(F_) || (is_one(A_) && noise_shaped)) {
    structure_ = ModelStructure::BoxJenkins;
  } else if (!is_one(C_)) {
    structure_ = is_one(D_) ? ModelStructure::ARMAX : ModelStructure::ARARMAX;
  } else {
    structure_ = is_one(D_) ? ModelStructure::ARX : ModelStructure::ARARX;
  }
}

PolynomialModel PolynomialModel::arx(Polynomial A, Polynomial B, int nk, double Ts_s) {
  return PolynomialModel(std::move(A), std::move(B), Polynomial{1.0}, Polynomial{1.0}, Polynomial{1.0}, nk, Ts_s);
}
PolynomialModel PolynomialModel::ararx(Polynomial A, Polynomial B, Polynomial D, int nk, double Ts_s) {
  return PolynomialModel(std::move(A), std::move(B), Polynomial{1.0}, std::move(D), Polynomial{1.0}, nk, Ts_s);
}
PolynomialModel PolynomialModel::armax(Polynomial A, Polynomial B, Polynomial C, int nk, double Ts_s) {
  return PolynomialModel(std::move(A), std::move(B), std::move(C), Polynomial{1.0}, Polynomial{1.0}, nk, Ts_s);
}
PolynomialModel PolynomialModel::ararmax(Polynomial A, Polynomial B, Polynomial C, Polynomial D, int nk,
                                         double Ts_s) {
  return PolynomialModel(std::move(A), std::move(B), std::move(C), std::move(D), Polynomial{1.0}, nk, Ts_s);
}
PolynomialModel PolynomialModel::box_jenkins(Polynomial B, Polynomial C, Polynomial D, Polynomial F, int nk,
                                             double Ts_s) {
  PolynomialModel m(Polynomial{1.0}, std::move(B), std::move(C), std::move(D), std::move(F), nk, Ts_s);
  m.structure_ = ModelStructure::BoxJenkins;
  return m;
}

TransferFunction PolynomialModel::plant() const { return TransferFunction(B_, A_ * F_, nk_, Ts_s_); }
TransferFunction PolynomialModel::noise() const { return TransferFunction(C_, A_ * D_, 0, Ts_s_); }

std::vector<double> PolynomialModel::simulate(const std::vector<double>& u, const std::vector<double>& e) const {
  if (u.size() != e.size()) {
    throw std::invalid_argument("PolynomialModel::simulate: u has " + std::to_string(u.size()) + " samples, e has " +
                                std::to_string(e.size()));
  }
  const std::vector<double> x = filter(B_.shifted(nk_), A_ * F_, u);
  const std::vector<double> d = filter(C_, A_ * D_, e);
  std::vector<double> y(u.size());
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = x[k] + d[k];
  return y;
}

}  // namespace fesctl::model
