// SLEEF's AVX2 sincos behind pointers (sleef_wide.h); this file alone is compiled with
// -mavx2 -mfma, and only the AVX2 target of global_simd.cpp calls it.
#include "sleef_wide.h"

#if WARPKIT_HAVE_SIMD && defined(__x86_64__) && defined(__AVX2__)
#include <immintrin.h>
#include <sleef.h>

namespace warpkit::simd {
void sincos_avx2(const double* t, double* s, double* c, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 4) {
    const Sleef___m256d_2 r = Sleef_sincosd4_u10avx2(_mm256_load_pd(t + i));
    _mm256_store_pd(s + i, r.x);
    _mm256_store_pd(c + i, r.y);
  }
}
void sincosf_avx2(const float* t, float* s, float* c, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 8) {
    const Sleef___m256_2 r = Sleef_sincosf8_u10avx2(_mm256_load_ps(t + i));
    _mm256_store_ps(s + i, r.x);
    _mm256_store_ps(c + i, r.y);
  }
}
}  // namespace warpkit::simd
#endif
