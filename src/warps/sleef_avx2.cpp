// SLEEF's AVX2 sincos behind pointers (sleef_wide.h); this file alone is compiled with
// -mavx2 -mfma, and only the AVX2 target of global_simd.cpp calls it.
#include "sleef_wide.h"

#if WARPKIT_HAVE_SIMD && defined(__x86_64__) && defined(__AVX2__)
#include <immintrin.h>
#include <sleef.h>

namespace warpkit::simd {
void sincos_avx2(const double* t, double* s, double* c) {
  const Sleef___m256d_2 r = Sleef_sincosd4_u10avx2(_mm256_load_pd(t));
  _mm256_store_pd(s, r.x);
  _mm256_store_pd(c, r.y);
}
}  // namespace warpkit::simd
#endif
