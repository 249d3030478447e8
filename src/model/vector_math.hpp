#pragma once
// log10 and atan2 over arrays, for the frequency response's dB and phase: two elements per
// call of glibc's vector math library (libmvec, glibc >= 2.35 on x86-64, which picks its
// SSE4.1 or SSE2 build at load time) where it is there, std:: one by one elsewhere.
// libmvec's functions are within 4 ulp of the exact value (glibc manual, "Errors in Math
// Functions"); std::'s within 2. Special values (0, negative, inf, NaN) give what std:: gives.
#include <span>

namespace fesctl::model {

/// out[i] = log10(x[i]); out.size() == x.size().
void log10_each(std::span<const double> x, std::span<double> out) noexcept;
/// out[i] = atan2(y[i], x[i]); all three of one size.
void atan2_each(std::span<const double> y, std::span<const double> x, std::span<double> out) noexcept;
/// True when the calls above go to libmvec.
bool vector_math_library() noexcept;

}  // namespace fesctl::model
