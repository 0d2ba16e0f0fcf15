#pragma once
// SLEEF's 1-ulp sincos for the AVX2 and AVX-512 targets of global_simd.cpp, behind plain
// pointers. Each lives in its own translation unit compiled with that instruction set
// (sleef_avx2.cpp: -mavx2 -mfma, sleef_avx512.cpp: -mavx512f), so SLEEF's own header declares
// it and every compiler passes its vector argument in a register: clang 14 decides how a
// by-value __m256d/__m512d is passed from the translation unit's instruction set, not the
// calling function's target attribute, and called SLEEF with the argument on the stack
// (SLEEF then read only the low two lanes). Only the matching Highway target calls them.

namespace warpkit::simd {

/// s[l], c[l] = sin t[l], cos t[l] for l < 4; 32-byte aligned arrays. Needs AVX2 and FMA.
void sincos_avx2(const double* t, double* s, double* c);
/// As sincos_avx2 for 8 lanes; 64-byte aligned arrays. Needs AVX-512F.
void sincos_avx512(const double* t, double* s, double* c);

}  // namespace warpkit::simd
