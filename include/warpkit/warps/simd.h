#pragma once
/// \file simd.h
/// Run-time dispatch of the vectorised global warps (twist, taper, bend, shear; apply and
/// Jacobian, float64 and float32). One portable binary holds a copy of their loops per x86
/// instruction set (AVX-512, AVX2, SSE4, SSSE3, SSE2) and runs the best the CPU has; sin and cos
/// come from SLEEF within 1 ulp. A build without Highway and SLEEF (WebAssembly) has only
/// "scalar": the warps' own per-point formulas, which are also the tests' oracle.
/// See docs/performance.md (Vectorised global warps).

#include <string>
#include <vector>

namespace warpkit {

/// The instruction sets this binary can run the global warps on, on this CPU, best first;
/// always ends with "scalar". Names: "AVX3" (AVX-512), "AVX2", "SSE4", "SSSE3", "SSE2".
std::vector<std::string> simd_targets();

/// The instruction set the global warps run on now.
std::string simd_target();

/// Selects one of simd_targets() ("" for the best), for tests and benchmarks. Process-wide and
/// not synchronised with warps running on other threads: call it between batches.
/// \throw std::invalid_argument if `name` is not one of simd_targets() (nor "").
void set_simd_target(const std::string& name);

}  // namespace warpkit
