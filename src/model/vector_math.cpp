#include "fesctl/model/vector_math.hpp"

#include <cmath>
#include <cstddef>

#if defined(__x86_64__) && defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35))
#include <emmintrin.h>
#define FESCTL_LIBMVEC 1
// The two-lane (xmm) variants of the x86-64 vector function ABI, exported by libmvec.so.1,
// which libm.so's linker script links as needed. Declared under names of our own.
extern "C" __m128d fesctl_libmvec_log10(__m128d) __asm__("_ZGVbN2v_log10");
extern "C" __m128d fesctl_libmvec_atan2(__m128d, __m128d) __asm__("_ZGVbN2vv_atan2");
#endif

namespace fesctl::model {

void log10_each(std::span<const double> x, std::span<double> out) noexcept {
  std::size_t i = 0;
#ifdef FESCTL_LIBMVEC
  for (; i + 2 <= x.size(); i += 2) _mm_storeu_pd(&out[i], fesctl_libmvec_log10(_mm_loadu_pd(&x[i])));
#endif
  for (; i < x.size(); ++i) out[i] = std::log10(x[i]);
}

void atan2_each(std::span<const double> y, std::span<const double> x, std::span<double> out) noexcept {
  std::size_t i = 0;
#ifdef FESCTL_LIBMVEC
  for (; i + 2 <= x.size(); i += 2)
    _mm_storeu_pd(&out[i], fesctl_libmvec_atan2(_mm_loadu_pd(&y[i]), _mm_loadu_pd(&x[i])));
#endif
  for (; i < x.size(); ++i) out[i] = std::atan2(y[i], x[i]);
}

bool vector_math_library() noexcept {
#ifdef FESCTL_LIBMVEC
  return true;
#else
  return false;
#endif
}

}  // namespace fesctl::model
