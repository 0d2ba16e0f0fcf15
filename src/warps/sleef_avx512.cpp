// SLEEF's AVX-512 sincos behind pointers (sleef_wide.h); this file alone is compiled with
// -mavx512f, and only the AVX-512 target of global_simd.cpp calls it.
#include "sleef_wide.h"

#if WARPKIT_HAVE_SIMD && defined(__x86_64__) && defined(__AVX512F__)
#include <immintrin.h>
#include <sleef.h>

namespace warpkit::simd {
void sincos_avx512(const double* t, double* s, double* c, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 8) {
    const Sleef___m512d_2 r = Sleef_sincosd8_u10avx512f(_mm512_load_pd(t + i));
    _mm512_store_pd(s + i, r.x);
    _mm512_store_pd(c + i, r.y);
  }
}
void sincosf_avx512(const float* t, float* s, float* c, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 16) {
    const Sleef___m512_2 r = Sleef_sincosf16_u10avx512f(_mm512_load_ps(t + i));
    _mm512_store_ps(s + i, r.x);
    _mm512_store_ps(c + i, r.y);
  }
}
}  // namespace warpkit::simd
#endif
