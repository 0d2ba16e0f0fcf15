// SLEEF's AVX-512 sincos behind pointers (sleef_wide.h); this file alone is compiled with
// -mavx512f, and only the AVX-512 target of global_simd.cpp calls it.
#include "sleef_wide.h"

#if WARPKIT_HAVE_SIMD && defined(__x86_64__) && defined(__AVX512F__)
#include <immintrin.h>
#include <sleef.h>

namespace warpkit::simd {
void sincos_avx512(const double* t, double* s, double* c) {
  const Sleef___m512d_2 r = Sleef_sincosd8_u10avx512f(_mm512_load_pd(t));
  _mm512_store_pd(s, r.x);
  _mm512_store_pd(c, r.y);
}
}  // namespace warpkit::simd
#endif
