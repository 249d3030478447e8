#include "fesctl/ident/polynomial_model.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/ident/filtering.hpp"

namespace fesctl::ident {

std::string to_string(ModelStructure s) {
  switch (s) {
    case ModelStructure::arx: return "arx";
    case ModelStructure::armax: return "armax";
    case ModelStructure::oe: return "oe";
    case ModelStructure::bj: return "bj";
  }
  return "?";
}

ModelStructure parse_structure(const std::string& text) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (t == "arx") return ModelStructure::arx;
  if (t == "armax") return ModelStructure::armax;
  if (t == "oe") return ModelStructure::oe;
  if (t == "bj") return ModelStructure::bj;
  throw std::invalid_argument(
      fmt::format("unknown model structure '{}' (expected arx, armax, oe or bj)", text));
}

void ModelOrders::validate(ModelStructure s) const {
  const struct {
    const char* name;
    int value;
  } fields[] = {{"na", na}, {"nb", nb}, {"nc", nc}, {"nd", nd}, {"nf", nf}, {"nk", nk}};
  for (const auto& f : fields) {
    if (f.value < 0 || f.value > 50) {
      throw std::invalid_argument(fmt::format("orders: {} = {} is outside 0..50", f.name, f.value));
    }
  }
  auto forbid = [&](const char* name, int value) {
    if (value != 0) {
      throw std::invalid_argument(fmt::format("orders: {} = {} but a {} model has no such polynomial",
                                              name, value, ident::to_string(s)));
    }
  };
  switch (s) {
    case ModelStructure::arx: forbid("nc", nc); forbid("nd", nd); forbid("nf", nf); break;
    case ModelStructure::armax: forbid("nd", nd); forbid("nf", nf); break;
    case ModelStructure::oe: forbid("na", na); forbid("nc", nc); forbid("nd", nd); break;
    case ModelStructure::bj: forbid("na", na); break;
  }
}

std::string ModelOrders::to_string() const {
  return fmt::format("na={} nb={} nc={} nd={} nf={} nk={}", na, nb, nc, nd, nf, nk);
}

model::TransferFunction PolynomialModel::plant() const {
  return model::TransferFunction(B, A * F, nk, Ts_s);
}

std::vector<double> PolynomialModel::simulate(const std::vector<double>& u) const {
  return detail::filter(B.coefficient_vector(),
                        detail::multiply(A.coefficient_vector(), F.coefficient_vector()),
                        detail::delayed(u, nk));
}

std::vector<double> PolynomialModel::residuals(const Dataset& data) const {
  const std::vector<double> w =
      detail::filter(B.coefficient_vector(), F.coefficient_vector(), detail::delayed(data.u(), nk));
  std::vector<double> v = detail::filter(A.coefficient_vector(), {1.0}, data.y());
  for (std::size_t t = 0; t < v.size(); ++t) v[t] -= w[t];
  return detail::filter_valid(D.coefficient_vector(), C.coefficient_vector(), v,
                              static_cast<std::size_t>(A.size() + D.size() - 2));
}

std::vector<double> PolynomialModel::predict(const Dataset& data, int horizon) const {
  if (horizon <= 0) return simulate(data.u());
  const std::vector<double> eps = residuals(data);
  const std::vector<double> h = detail::impulse_response(
      C.coefficient_vector(), detail::multiply(A.coefficient_vector(), D.coefficient_vector()),
      static_cast<std::size_t>(horizon));
  const std::vector<double> correction = detail::filter(h, {1.0}, eps);
  std::vector<double> yhat = data.y();
  for (std::size_t t = 0; t < yhat.size(); ++t) yhat[t] -= correction[t];
  return yhat;
}

ModelOrders PolynomialModel::orders() const {
  ModelOrders o;
  o.na = A.size() - 1;
  o.nb = B.size() - 1;
  o.nc = C.size() - 1;
  o.nd = D.size() - 1;
  o.nf = F.size() - 1;
  o.nk = nk;
  return o;
}

}  // namespace fesctl::ident
