#pragma once
// Internal: the distribution functions the residual tests need.
namespace fesctl::ident::detail {

/// P(X > x) for X ~ chi^2 with dof degrees of freedom (regularised upper incomplete gamma
/// Q(dof/2, x/2), series / continued fraction as in Numerical Recipes §6.2).
double chi_square_survival(double x, int dof);
/// z with P(|N(0,1)| <= z) = confidence, e.g. 0.99 -> 2.5758.
double two_sided_normal_quantile(double confidence);

}  // namespace fesctl::ident::detail
