#pragma once
// Internal numerics of the estimators: rational filtering of whole records, shifts and
// root-based stability projection. Coefficient vectors are lowest power of q^-1 first.
#include <cstddef>
#include <vector>

namespace fesctl::ident::detail {

/// y = (num(q^-1) / den(q^-1)) x from zero initial conditions; den[0] != 0.
std::vector<double> filter(const std::vector<double>& num, const std::vector<double>& den,
                           const std::vector<double>& x);
/// (fir / den) x where the FIR part is only trusted once it has real samples: the
/// FIR output is set to 0 for t < valid_from, then filtered by 1/den from rest. Used for
/// prediction errors D/C (A y - w), whose FIR part must not see zero-padded outputs
/// (a detrended output is not 0 before the record starts).
std::vector<double> filter_valid(const std::vector<double>& fir, const std::vector<double>& den,
                                 const std::vector<double>& x, std::size_t valid_from);
/// x delayed by k samples, zeros shifted in: out(t) = x(t - k).
std::vector<double> delayed(const std::vector<double>& x, int k);
/// Coefficients of the product of two polynomials (convolution).
std::vector<double> multiply(const std::vector<double>& a, const std::vector<double>& b);
/// First n impulse-response coefficients of num/den.
std::vector<double> impulse_response(const std::vector<double>& num,
                                     const std::vector<double>& den, std::size_t n);
/// Largest |z| over the z-plane roots of the monic polynomial p (0 for a constant).
double max_root_radius(const std::vector<double>& monic);
/// Monic polynomial with every root z of |z| > radius replaced by radius^2 / conj(z)
/// (reflection into the disc |z| <= radius, keeping the spectrum's shape for noise
/// polynomials C, D). Returns p unchanged when all roots are inside.
std::vector<double> reflect_into_disc(const std::vector<double>& monic, double radius);

}  // namespace fesctl::ident::detail
