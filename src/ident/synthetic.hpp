#pragma once
// Simulated experiments from a known model, for tests, benchmarks and dry runs:
//   y(k) = q^-nk B/(A F) u(k) + C/(A D) e(k),  e ~ N(0, noise_std^2)
// from zero initial conditions, with a fixed-seed local generator (no hidden randomness).
#include <cstdint>
#include <vector>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/polynomial_model.hpp"

namespace fesctl::ident {

/// n samples of Gaussian white noise from std::mt19937(seed).
std::vector<double> white_noise(std::size_t n, double noise_std, std::uint32_t seed);

/// y from truth, u and white noise e(noise_std, seed); the dataset carries truth.Ts_s.
Dataset simulate_model(const PolynomialModel& truth, const std::vector<double>& u,
                       double noise_std, std::uint32_t seed);

}  // namespace fesctl::ident
