#include "fesctl/ident/synthetic.hpp"

#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/ident/filtering.hpp"

namespace fesctl::ident {

std::vector<double> white_noise(std::size_t n, double noise_std, std::uint32_t seed) {
  if (!(noise_std >= 0.0)) throw std::invalid_argument(fmt::format("white_noise: std must be >= 0, got {}", noise_std));
  std::mt19937 gen(seed);
  std::normal_distribution<double> dist(0.0, 1.0);
  std::vector<double> e(n);
  for (double& v : e) v = noise_std * dist(gen);
  return e;
}

Dataset simulate_model(const PolynomialModel& truth, const std::vector<double>& u, double noise_std,
                       std::uint32_t seed) {
  const std::vector<double> e = white_noise(u.size(), noise_std, seed);
  std::vector<double> y = truth.simulate(u);
  const std::vector<double> v =
      detail::filter(truth.C.coefficient_vector(),
                     detail::multiply(truth.A.coefficient_vector(), truth.D.coefficient_vector()), e);
  for (std::size_t t = 0; t < y.size(); ++t) y[t] += v[t];
  return Dataset(u, std::move(y), truth.Ts_s);
}

}  // namespace fesctl::ident
