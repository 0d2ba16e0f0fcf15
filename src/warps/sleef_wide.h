#pragma once
// SLEEF's 1-ulp sincos (float64 and float32) for the AVX2 and AVX-512 targets of global_simd.cpp, behind plain
// pointers. Each lives in its own translation unit compiled with that instruction set
// (sleef_avx2.cpp: -mavx2 -mfma, sleef_avx512.cpp: -mavx512f), so SLEEF's own header declares
// it and every compiler passes its vector argument in a register: clang 14 decides how a
// by-value __m256d/__m512d is passed from the translation unit's instruction set, not the
// calling function's target attribute, and called SLEEF with the argument on the stack
// (SLEEF then read only the low two lanes). Only the matching Highway target calls them.

#include <cstddef>

namespace warpkit::simd {

/// s[l], c[l] = sin t[l], cos t[l] for l < n, a multiple of 4 (float64) or 8 (float32);
/// 32-byte aligned arrays, s may be t. Needs AVX2 and FMA. One call for a whole run of angles:
/// the loop around SLEEF stays in registers, where a call per vector stored and reloaded each.
void sincos_avx2(const double* t, double* s, double* c, std::size_t n);
void sincosf_avx2(const float* t, float* s, float* c, std::size_t n);
/// As sincos_avx2 for n a multiple of 8 (float64) or 16 (float32); 64-byte aligned arrays.
/// Needs AVX-512F.
void sincos_avx512(const double* t, double* s, double* c, std::size_t n);
void sincosf_avx512(const float* t, float* s, float* c, std::size_t n);

}  // namespace warpkit::simd
