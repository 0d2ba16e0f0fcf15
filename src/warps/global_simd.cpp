// The vectorised batch loops of the global warps, compiled once per x86 instruction set by
// Highway's foreach_target (AVX-512, AVX2, SSE4, SSSE3 and EMU128, which GCC compiles to the
// SSE2 every x86-64 has) and dispatched at run time (HWY_DYNAMIC_DISPATCH), with SLEEF's
// 1-ulp sincos of the same width. Every formula is the scalar one of barr.h / shear.h; where a
// line differs it says why. Without Highway and SLEEF (WARPKIT_HAVE_SIMD undefined, e.g. the
// WebAssembly build) only the target bookkeeping is compiled and the scalar loops run.

#include "global_simd.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "warpkit/warps/simd.h"

#if WARPKIT_HAVE_SIMD

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "warps/global_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#if HWY_ARCH_X86
#include <immintrin.h>
#endif

#ifndef WARPKIT_SLEEF_DECLARED
#define WARPKIT_SLEEF_DECLARED
#include <sleef.h>  // the SSE2/SSE4 and scalar entry points; AVX2/AVX-512 through sleef_wide.h

#include "sleef_wide.h"
#endif

HWY_BEFORE_NAMESPACE();
namespace warpkit::simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Every function below takes its vector tag D: the full width of the target, or 256 bits in the
// AVX-512 target's Jacobian loops (`JacobianTag`).
template <class D>
using VecOf = hn::Vec<D>;

// SLEEF's u10 functions are 1-ulp accurate for |t| ≤ 1e299; beyond (and for inf, NaN) each
// lane takes libm's sin and cos, as the scalar path does.
constexpr double kSleefRange = 1e299;

#if HWY_ARCH_X86 && (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2)
/// SLEEF's sincos loop of sleef_wide.h (why pointers: there) over n angles of type T, a
/// multiple of kBytes / sizeof(T): AVX-512's for 64-byte vectors, AVX2's for 32 (every AVX-512
/// CPU has AVX2 and FMA). s may be t.
template <size_t kBytes, class T>
HWY_INLINE void wide_sincos(const T* t, T* s, T* c, size_t n) {
  static_assert(kBytes == 64 || kBytes == 32, "AVX-512 or AVX2 vectors");
  constexpr bool kDouble = std::is_same_v<T, double>;
  if constexpr (kBytes == 64 && kDouble)
    sincos_avx512(t, s, c, n);
  else if constexpr (kBytes == 64)
    sincosf_avx512(t, s, c, n);
  else if constexpr (kDouble)
    sincos_avx2(t, s, c, n);
  else
    sincosf_avx2(t, s, c, n);
}
#endif

/// (sin t, cos t) of every lane (float64 or float32) by SLEEF's u10 function of the target's
/// width, within 1 ulp where SLEEF's range holds (the callers see to it).
template <class D, class V = VecOf<D>>
HWY_INLINE void sleef_sincos(D d, V t, V& sn, V& cs) {
  using T = hn::TFromD<D>;
  constexpr bool kDouble = std::is_same_v<T, double>;
#if HWY_ARCH_X86 && (HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3)
  (void)d;
  if constexpr (kDouble) {
    const auto r = HWY_TARGET == HWY_SSE4 ? Sleef_sincosd2_u10sse4(t.raw) : Sleef_sincosd2_u10sse2(t.raw);
    sn = V{r.x};
    cs = V{r.y};
  } else {
    const auto r = HWY_TARGET == HWY_SSE4 ? Sleef_sincosf4_u10sse4(t.raw) : Sleef_sincosf4_u10sse2(t.raw);
    sn = V{r.x};
    cs = V{r.y};
  }
#else
  HWY_ALIGN T t_lanes[hn::MaxLanes(d)], s_lanes[hn::MaxLanes(d)], c_lanes[hn::MaxLanes(d)];
  hn::Store(t, d, t_lanes);
#if HWY_ARCH_X86 && (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2)
  wide_sincos<hn::MaxLanes(D()) * sizeof(T)>(t_lanes, s_lanes, c_lanes, hn::MaxLanes(d));
#elif HWY_ARCH_X86 && HWY_TARGET == HWY_EMU128
  // Highway's portable 128-bit target (its vectors are arrays), compiled to the SSE2 of every
  // x86-64: SLEEF's SSE2 functions through memory.
  if constexpr (kDouble) {
    const Sleef___m128d_2 r = Sleef_sincosd2_u10sse2(_mm_load_pd(t_lanes));
    _mm_store_pd(s_lanes, r.x);
    _mm_store_pd(c_lanes, r.y);
  } else {
    const Sleef___m128_2 r = Sleef_sincosf4_u10sse2(_mm_load_ps(t_lanes));
    _mm_store_ps(s_lanes, r.x);
    _mm_store_ps(c_lanes, r.y);
  }
#else
  // Any other target: SLEEF's scalar function lane by lane.
  for (size_t i = 0; i < hn::Lanes(d); ++i) {
    if constexpr (kDouble) {
      const Sleef_double2 r = Sleef_sincos_u10(t_lanes[i]);
      s_lanes[i] = r.x;
      c_lanes[i] = r.y;
    } else {
      const Sleef_float2 r = Sleef_sincosf_u10(t_lanes[i]);
      s_lanes[i] = r.x;
      c_lanes[i] = r.y;
    }
  }
#endif
  sn = hn::Load(d, s_lanes);
  cs = hn::Load(d, c_lanes);
#endif
}

/// (sin t, cos t) of every float64 lane, within 1 ulp: SLEEF's for |t| ≤ kSleefRange, libm's
/// sin and cos beyond (and for inf, NaN), as the scalar path.
template <class D, class V = VecOf<D>>
HWY_INLINE void sincos(D d, V t, V& sn, V& cs) {
  const auto valid = hn::Abs(t) <= hn::Set(d, kSleefRange);
  const bool all_valid = hn::AllTrue(d, valid);
  // Invalid lanes go to SLEEF as 0 (no floating-point exception from inf or NaN) and are
  // replaced below.
  sleef_sincos(d, all_valid ? t : hn::IfThenElseZero(valid, t), sn, cs);
  if (!all_valid) {
    HWY_ALIGN double lanes[hn::MaxLanes(d)], s_lanes[hn::MaxLanes(d)], c_lanes[hn::MaxLanes(d)];
    hn::Store(t, d, lanes);
    hn::Store(sn, d, s_lanes);
    hn::Store(cs, d, c_lanes);
    for (size_t i = 0; i < hn::Lanes(d); ++i) {
      if (std::fabs(lanes[i]) <= kSleefRange) continue;
      s_lanes[i] = std::sin(lanes[i]);
      c_lanes[i] = std::cos(lanes[i]);
    }
    sn = hn::Load(d, s_lanes);
    cs = hn::Load(d, c_lanes);
  }
}

/// s[j], c[j] = sin t, cos t of the angles t = s[j] (overwritten) for j < m, a multiple of the
/// full width's lanes: float64 through `sincos`, float32 (reduced to |t| ≤ π/2 by the float32
/// loops, `reduced_half_angle`) through `sleef_sincos`; on AVX2 and AVX-512 one call of SLEEF's
/// loop for the whole run when every angle is within its range (a call per vector stored and
/// reloaded every live register around it: `perf annotate`, 2026-12-24).
template <class T>
HWY_INLINE void sincos_of_run(T* s, T* c, size_t m) {
  const hn::ScalableTag<T> full;
  constexpr bool kDouble = std::is_same_v<T, double>;
#if HWY_ARCH_X86 && (HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2)
  bool all_valid = true;
  if constexpr (kDouble) {
    auto valid = hn::FirstN(full, hn::Lanes(full));
    for (size_t j = 0; j < m; j += hn::Lanes(full))
      valid = hn::And(valid, hn::Abs(hn::Load(full, s + j)) <= hn::Set(full, kSleefRange));
    all_valid = hn::AllTrue(full, valid);
  }
  if (all_valid) return wide_sincos<hn::MaxLanes(decltype(full)()) * sizeof(T)>(s, s, c, m);
#endif
  for (size_t j = 0; j < m; j += hn::Lanes(full)) {
    VecOf<decltype(full)> sn, cs;
    if constexpr (kDouble)
      sincos(full, hn::Load(full, s + j), sn, cs);
    else
      sleef_sincos(full, hn::Load(full, s + j), sn, cs);
    hn::Store(sn, full, s + j);
    hn::Store(cs, full, c + j);
  }
}

/// clamp(a, lo, hi) as AxisRange::clamp computes it: std::min(std::max(a, lo), hi), whose
/// NaN handling differs from the instructions' min/max.
template <class V>
HWY_INLINE V clamp(V a, V lo, V hi) {
  const V m = hn::IfThenElse(a < lo, lo, a);
  return hn::IfThenElse(hi < m, hi, m);
}
/// AxisRange::contains: lo ≤ a ≤ hi.
template <class V>
HWY_INLINE auto contains(V a, V lo, V hi) {
  return hn::And(a >= lo, a <= hi);
}

/// sin t / t, with the two-term series below |t| = 1e-4 (Bend::sinc).
template <class D, class V = VecOf<D>>
HWY_INLINE V sinc(D d, V t, V sin_t) {
  const auto small = hn::Abs(t) < hn::Set(d, 1e-4);
  const V series = hn::NegMulAdd(hn::Mul(t, t), hn::Set(d, 1.0 / 6.0), hn::Set(d, 1.0));
  // The quotient's lanes under the series are divided by 1, not 0 (no 0/0 exception).
  const V quotient = hn::Div(sin_t, hn::IfThenElse(small, hn::Set(d, 1.0), t));
  return hn::IfThenElse(small, series, quotient);
}

/// A warp's constants, broadcast once per block. It is a local of each loop, so the opaque
/// sincos call cannot have changed it and nothing is reloaded per vector.
template <class D>
struct Params {
  using V = VecOf<D>;
  V lo, hi, k, oa, ob, oc;
  Params(D d, const GlobalParams& g)
      : lo(hn::Set(d, g.lo)),
        hi(hn::Set(d, g.hi)),
        k(hn::Set(d, g.rate)),
        oa(hn::Set(d, g.origin[g.a])),
        ob(hn::Set(d, g.origin[g.b])),
        oc(hn::Set(d, g.origin[g.c])) {}
};

/// Coordinate I (0, 1, 2) of the point vector (x, y, z). The axes are template arguments, so the
/// points stay in registers: an array of the three indexed by g.a at run time lived in memory
/// and was stored and reloaded around every sincos call (`perf annotate`, 2026-12-24), and
/// picking them with run-time blends made the shear slower still.
template <int I, class V>
HWY_INLINE V& coordinate(V& x, V& y, V& z) {
  static_assert(I >= 0 && I < 3, "an axis is 0, 1 or 2");
  if constexpr (I == 0)
    return x;
  else if constexpr (I == 1)
    return y;
  else
    return z;
}

/// The angle whose sine and cosine the twist or the bend needs at a point with coordinate pa
/// along its axis: θ = k·clamp(pa − origin) for a Jacobian, θ/2 for apply (the half-angle forms).
template <bool kJacobian, class D, class V = VecOf<D>>
HWY_INLINE V sincos_argument(D d, const Params<D>& g, V pa) {
  const V theta = hn::Mul(g.k, clamp(hn::Sub(pa, g.oa), g.lo, g.hi));
  if constexpr (kJacobian)
    return theta;
  else
    return hn::Mul(hn::Set(d, 0.5), theta);
}

/// sincos(t) computed here (the partial last vector).
template <class D>
struct DirectSinCos {
  D d;
  HWY_INLINE void operator()(VecOf<D> t, VecOf<D>& sn, VecOf<D>& cs) const { sincos(d, t, sn, cs); }
};
/// The sincos of this vector's angle, computed beforehand by `with_sincos_run`.
template <class D>
struct StoredSinCos {
  D d;
  const hn::TFromD<D>* s;
  const hn::TFromD<D>* c;
  HWY_INLINE void operator()(VecOf<D>, VecOf<D>& sn, VecOf<D>& cs) const {
    sn = hn::Load(d, s);
    cs = hn::Load(d, c);
  }
};

/// Points per run of `with_sincos_run`: a multiple of every lane count. 64 rather than 512: a
/// Jacobian run then writes 4.6 KB instead of 37 KB, and its input, sines and cosines stay in
/// L1 between the sincos and the body (1M points, two threads: twist Jacobian 2.03 → 1.41 ms,
/// shear Jacobian 1.0 ms; apply 1.12 → 1.08 ms; runs of 32 pay SLEEF's call more often: 1.50).
constexpr size_t kRun = 64;
/// The float32 loop's runs (apply_float_arithmetic): it writes no Jacobians, and there runs of
/// 512 were faster than runs of 64 (float32 twist 0.67–0.68 against 0.69–0.71 ms; 1024: the same
/// as 512).
constexpr size_t kFloatRun = 512;

/// For the vectors j = 0, lanes, … < m of a run (m ≤ kRun, a multiple of D's lanes): the angles
/// angle_at(j) first, then their sincos in one loop at the target's full width, then
/// body(j, StoredSinCos) for each. The SLEEF call is opaque, so in the loop of the whole warp
/// every live vector was stored and reloaded around it; alone in its loop it has nothing to save
/// (twist, 1M points, two threads: 1.58 → 1.23 ms). Each lane's sincos is that of its own angle
/// whatever vector it is grouped in, so the bits do not change.
template <class D, class AngleAt, class Body>
HWY_INLINE void with_sincos_run(D d, size_t m, const AngleAt& angle_at, const Body& body) {
  const size_t lanes = hn::Lanes(d);
  HWY_ALIGN double s[kRun], c[kRun];
  for (size_t j = 0; j < m; j += lanes) hn::Store(angle_at(j), d, s + j);
  const hn::ScalableTag<double> full;  // the sincos at the target's full width, whatever D is
  const size_t padded = (m + hn::Lanes(full) - 1) / hn::Lanes(full) * hn::Lanes(full);
  std::fill(s + m, s + padded, 0.0);  // lanes past the run (D narrower than full): unused
  sincos_of_run(s, c, padded);
  for (size_t j = 0; j < m; j += lanes) body(j, StoredSinCos<D>{d, s + j, c + j});
}

/// One vector of points (x, y, z) through the warp K with axes (A, B, C), in place.
template <Kind K, int A, int B, int C, class D, class SinCos, class V = VecOf<D>>
HWY_INLINE void apply_vector(D d, const Params<D>& g, const SinCos& sc, V& x, V& y, V& z) {
  V& pa = coordinate<A>(x, y, z);
  V& pb = coordinate<B>(x, y, z);
  V& pc = coordinate<C>(x, y, z);
  if constexpr (K == Kind::twist) {
    const V qb = hn::Sub(pb, g.ob), qc = hn::Sub(pc, g.oc);
    V s2, c2;
    sc(sincos_argument<false>(d, g, pa), s2, c2);
    // cos θ − 1 = −2 sin²(θ/2) as the scalar path; sin θ = 2 sin(θ/2) cos(θ/2) from the same
    // sincos (within 2 ulp of libm's sin θ).
    const V cm1 = hn::Mul(hn::Set(d, -2.0), hn::Mul(s2, s2));
    const V sn = hn::Mul(hn::Set(d, 2.0), hn::Mul(s2, c2));
    const V db = hn::Sub(hn::Mul(qb, cm1), hn::Mul(qc, sn));
    const V dc = hn::Add(hn::Mul(qb, sn), hn::Mul(qc, cm1));
    pb = hn::Add(pb, db);
    pc = hn::Add(pc, dc);
  } else if constexpr (K == Kind::taper) {
    const V qa = hn::Sub(pa, g.oa);
    const V ds = hn::Mul(g.k, clamp(qa, g.lo, g.hi));
    pb = hn::Add(pb, hn::Mul(ds, hn::Sub(pb, g.ob)));
    pc = hn::Add(pc, hn::Mul(ds, hn::Sub(pc, g.oc)));
  } else if constexpr (K == Kind::bend) {
    // Barr's bend without 1/k (Bend::apply): y along the axis, z toward the centre.
    const V yv = hn::Sub(pa, g.oa), zv = hn::Sub(pb, g.ob);
    const V yh = clamp(yv, g.lo, g.hi);
    const V theta = hn::Mul(g.k, yh);
    const V half = hn::Mul(hn::Set(d, 0.5), theta);
    V s2, c2;
    sc(sincos_argument<false>(d, g, pa), s2, c2);
    const V sn = hn::Mul(hn::Set(d, 2.0), hn::Mul(s2, c2));
    const V cs = hn::NegMulAdd(hn::Set(d, 2.0), hn::Mul(s2, s2), hn::Set(d, 1.0));
    const V dy = hn::Sub(yv, yh);
    const V ry = hn::Add(hn::Add(hn::Mul(hn::Neg(sn), zv), hn::Mul(yh, sinc(d, theta, sn))),
                         hn::Mul(cs, dy));
    const V rz = hn::Add(hn::Add(hn::Mul(cs, zv), hn::Mul(yh, hn::Mul(s2, sinc(d, half, s2)))),
                         hn::Mul(sn, dy));
    pa = hn::Add(ry, g.oa);
    pb = hn::Add(rz, g.ob);
    pc = hn::Add(hn::Sub(pc, g.oc), g.oc);  // (p − o) + o, as the scalar r = q … + origin
  } else {
    const V qa = hn::Sub(pa, g.oa);
    pb = hn::Add(pb, hn::Mul(g.k, clamp(qa, g.lo, g.hi)));  // as the scalar p + k·clamp(a)
  }
}

/// The Jacobians of one vector of points (x, y, z) under the warp K with axes (A, B, C), as 9
/// vectors j[col·3 + row].
template <Kind K, int A, int B, int C, class D, class SinCos, class V = VecOf<D>>
HWY_INLINE void jacobian_vector(D d, const Params<D>& g, const SinCos& sc, V x, V y, V z, V* j) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  for (int e = 0; e < 9; ++e) j[e] = zero;
  auto at = [&](int row, int col) -> V& { return j[col * 3 + row]; };
  const V pa = coordinate<A>(x, y, z), pb = coordinate<B>(x, y, z), pc = coordinate<C>(x, y, z);
  if constexpr (K == Kind::twist) {
    const V qa = hn::Sub(pa, g.oa), qb = hn::Sub(pb, g.ob), qc = hn::Sub(pc, g.oc);
    V sn, cs;
    sc(sincos_argument<true>(d, g, pa), sn, cs);
    const V dtheta = hn::IfThenElseZero(contains(qa, g.lo, g.hi), g.k);
    at(A, A) = one;
    at(B, B) = cs;
    at(B, C) = hn::Neg(sn);
    at(C, B) = sn;
    at(C, C) = cs;
    at(B, A) = hn::Neg(hn::Mul(dtheta, hn::Add(hn::Mul(qb, sn), hn::Mul(qc, cs))));
    at(C, A) = hn::Mul(dtheta, hn::Sub(hn::Mul(qb, cs), hn::Mul(qc, sn)));
  } else if constexpr (K == Kind::taper) {
    const V qa = hn::Sub(pa, g.oa);
    const V s = hn::Add(one, hn::Mul(g.k, clamp(qa, g.lo, g.hi)));
    const V ds = hn::IfThenElseZero(contains(qa, g.lo, g.hi), g.k);
    at(A, A) = one;
    at(B, B) = s;
    at(C, C) = s;
    at(B, A) = hn::Mul(ds, hn::Sub(pb, g.ob));
    at(C, A) = hn::Mul(ds, hn::Sub(pc, g.oc));
  } else if constexpr (K == Kind::bend) {
    const V yv = hn::Sub(pa, g.oa), zv = hn::Sub(pb, g.ob);
    V sn, cs;
    sc(sincos_argument<true>(d, g, pa), sn, cs);
    const V stretch = hn::IfThenElse(contains(yv, g.lo, g.hi), hn::NegMulAdd(g.k, zv, one), one);
    at(C, C) = one;
    at(A, A) = hn::Mul(cs, stretch);
    at(B, A) = hn::Mul(sn, stretch);
    at(A, B) = hn::Neg(sn);
    at(B, B) = cs;
  } else {
    const V qa = hn::Sub(pa, g.oa);
    at(0, 0) = one;
    at(1, 1) = one;
    at(2, 2) = one;
    at(B, A) = hn::IfThenElseZero(contains(qa, g.lo, g.hi), g.k);
  }
}

// Each loop runs whole vectors, then the last n mod Lanes points through the same vector code
// on a zero-padded copy: every point is computed by the same instructions in the same lane
// grouping whatever the block split, so the bits do not depend on the thread count. Each is
// compiled once per kind and axis order (the choice is outside the loop: `with_kind_and_axes`);
// the twist's and bend's whole vectors go in runs of kRun points (`with_sincos_run`).

/// The vector tag of the Jacobian loops: full width, except 256 bits in the AVX-512 target,
/// where the 512-bit loop's per-lane writes of 72 bytes a point ran slower (1M points, two
/// threads: shear Jacobian 1.26–1.32 against 1.01 ms, 2026-12-24).
using JacobianTag = std::conditional_t<
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    true,
#else
    false,
#endif
    hn::CappedTag<double, 4>, hn::ScalableTag<double>>;

/// LoadInterleaved3 of float64 points; a 512-bit vector as two 256-bit halves (points 0–3 in
/// the lower half). On the AVX-512 CPU measured, 512-bit interleaved loads and stores of
/// doubles ran at half the speed of 256-bit ones (1M points, one thread: shear 1.82 ms with
/// 512-bit vectors, 0.77 with AVX2's 256-bit ones; 2026-12-24, docs/performance.md), while
/// the arithmetic, the bend's divisions and SLEEF's sincos gain from the full width.
template <class D, class V>
HWY_INLINE void load3(D d, const double* p, V& x, V& y, V& z) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  if constexpr (hn::MaxLanes(D()) == 8) {
    const hn::Half<D> dh;
    VecOf<decltype(dh)> x0, y0, z0, x1, y1, z1;
    hn::LoadInterleaved3(dh, p, x0, y0, z0);
    hn::LoadInterleaved3(dh, p + 12, x1, y1, z1);
    x = hn::Combine(d, x1, x0);
    y = hn::Combine(d, y1, y0);
    z = hn::Combine(d, z1, z0);
    return;
  }
#endif
  hn::LoadInterleaved3(d, p, x, y, z);
}
/// StoreInterleaved3 of float64 points, as load3.
template <class D, class V>
HWY_INLINE void store3(D d, V x, V y, V z, double* p) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  if constexpr (hn::MaxLanes(D()) == 8) {
    const hn::Half<D> dh;
    hn::StoreInterleaved3(hn::LowerHalf(dh, x), hn::LowerHalf(dh, y), hn::LowerHalf(dh, z), dh, p);
    hn::StoreInterleaved3(hn::UpperHalf(dh, x), hn::UpperHalf(dh, y), hn::UpperHalf(dh, z), dh,
                          p + 12);
    return;
  }
#endif
  hn::StoreInterleaved3(x, y, z, d, p);
}

template <Kind K>
constexpr bool kHasSinCos = K == Kind::twist || K == Kind::bend;

/// body(i, sc) for the whole vectors i = 0, lanes, … of n points, sc giving each its sincos;
/// returns how many points they hold (the rest is the caller's partial last vector).
template <Kind K, bool kJacobian, int A, class D, class LoadAt, class Body>
HWY_INLINE size_t whole_vectors(D d, const Params<D>& g, size_t n, const LoadAt& load_at,
                                const Body& body) {
  const size_t lanes = hn::Lanes(d);
  const size_t whole = n / lanes * lanes;
  if constexpr (kHasSinCos<K>) {
    for (size_t i = 0; i < whole; i += kRun) {
      const size_t m = std::min(kRun, whole - i);
      with_sincos_run(
          d, m,
          [&](size_t j) {
            VecOf<D> x, y, z;
            load_at(i + j, x, y, z);
            return sincos_argument<kJacobian>(d, g, coordinate<A>(x, y, z));
          },
          [&](size_t j, const auto& sc) { body(i + j, sc); });
    }
  } else {
    for (size_t i = 0; i < whole; i += lanes) body(i, DirectSinCos<D>{d});
  }
  return whole;
}

/// Float64 points at p into float64 lanes (load3), or float32 ones widened: the arithmetic of
/// apply_points is float64 either way, and a float32 result is rounded once, in store_points
/// (float32 points take it where apply_float_arithmetic does not hold).
template <class D, class V>
HWY_INLINE void load_points(D d, const double* p, V& x, V& y, V& z) {
  load3(d, p, x, y, z);
}
template <class D, class V>
HWY_INLINE void load_points(D d, const float* p, V& x, V& y, V& z) {
  const hn::Rebind<float, D> df;  // as many float lanes as double lanes
  hn::Vec<decltype(df)> fx, fy, fz;
  hn::LoadInterleaved3(df, p, fx, fy, fz);
  x = hn::PromoteTo(d, fx);
  y = hn::PromoteTo(d, fy);
  z = hn::PromoteTo(d, fz);
}
template <class D, class V>
HWY_INLINE void store_points(D d, V x, V y, V z, double* p) {
  store3(d, x, y, z, p);
}
template <class D, class V>
HWY_INLINE void store_points(D, V x, V y, V z, float* p) {
  const hn::Rebind<float, D> df;
  hn::StoreInterleaved3(hn::DemoteTo(df, x), hn::DemoteTo(df, y), hn::DemoteTo(df, z), df, p);
}

/// out = D(in) for n points of type T (double or float).
template <Kind K, int A, int B, int C, class T>
void apply_points(const GlobalParams& params, const T* in, T* out, size_t n) {
  using D = hn::ScalableTag<double>;
  using V = VecOf<D>;
  const D d;
  const Params<D> g(d, params);
  const auto run = [&](const T* src, T* dst, const auto& sc) {
    V x, y, z;
    load_points(d, src, x, y, z);
    apply_vector<K, A, B, C>(d, g, sc, x, y, z);
    store_points(d, x, y, z, dst);
  };
  const size_t i = whole_vectors<K, false, A>(
      d, g, n, [&](size_t at, V& x, V& y, V& z) { load_points(d, in + 3 * at, x, y, z); },
      [&](size_t at, const auto& sc) { run(in + 3 * at, out + 3 * at, sc); });
  if (i == n) return;
  HWY_ALIGN T tail[3 * hn::MaxLanes(d)] = {};
  std::memcpy(tail, in + 3 * i, 3 * (n - i) * sizeof(T));
  run(tail, tail, DirectSinCos<D>{d});
  std::memcpy(out + 3 * i, tail, 3 * (n - i) * sizeof(T));
}

// The float32 loops: float32 points in float32 lanes, twice as many a vector as float64 ones.
// The angle of the twist and the bend is the float64 one (a float32 product k·a would be off by
// |θ|·2⁻²⁴, too much once θ is a few radians), brought into [−π/2, π/2] in float64 and then
// rounded; every other operation is the float64 loop's, in float32. A vector with an angle
// beyond kFloatAngleRange (or not finite), the last n mod lanes points, and a warp whose
// constants float32 cannot hold run the float64-arithmetic loop of the same float32 points
// (apply_points<float>). Which loop a point takes depends on its own vector of points, so the
// bits are the same for any block split.

/// |θ/2| up to which the float32 loops reduce the angle themselves: n = round(t/π) ≤ 2²⁰/π, so
/// t − n·π in float64 (π in two parts) is off by under 1e-10 even without fused multiply-adds,
/// against the float32 rounding of the result (6e-8).
constexpr double kFloatAngleRange = 1 << 20;

/// t − n·π for n = round(t/π), in [−π/2, π/2]: the sine and cosine of t − nπ are (−1)ⁿ those
/// of t, and the twist and the bend use only sin²(θ/2) and sin(θ/2)·cos(θ/2), where the sign
/// cancels (the bend's series branch takes |θ/2| < 1e-4, where n = 0).
template <class DD, class V = VecOf<DD>>
HWY_INLINE V reduced_half_angle(DD dd, V t) {
  constexpr double kPi = 3.141592653589793116;            // π rounded to float64
  constexpr double kPiTail = 1.2246467991473532072e-16;  // π − kPi
  const V n = hn::Round(hn::Mul(t, hn::Set(dd, 1.0 / kPi)));
  return hn::Sub(hn::Sub(t, hn::Mul(n, hn::Set(dd, kPi))), hn::Mul(n, hn::Set(dd, kPiTail)));
}

/// Whether a warp's constants keep their meaning in float32: finite rate and origin within
/// float32's range (the range ends may be infinite; finite ones past it clamp nothing a
/// float32 point can reach).
inline bool float_arithmetic_holds(const GlobalParams& g) {
  constexpr double kMax = std::numeric_limits<float>::max();
  bool ok = std::fabs(g.rate) <= kMax;
  for (double o : g.origin) ok = ok && std::fabs(o) <= kMax;
  return ok;
}

#if HWY_TARGET != HWY_SCALAR  // Highway's one-lane target has no halves; it runs apply_points
/// out = D(in) for n float32 points, in float32 arithmetic where it holds (above).
template <Kind K, int A, int B, int C>
void apply_float_arithmetic(const GlobalParams& params, const float* in, float* out, size_t n) {
  using DF = hn::ScalableTag<float>;
  using VF = VecOf<DF>;
  using DH = hn::Half<DF>;
  using DD = hn::Rebind<double, DH>;  // float64 lanes for a half of the float32 ones
  const DF df;
  const DH dfh;
  const DD dd;
  const Params<DF> gf(df, params);
  const Params<DD> gd(dd, params);
  const size_t lanes = hn::Lanes(df);
  const size_t whole = n / lanes * lanes;
  const auto warp_vector = [&](size_t at, const auto& sc) {
    VF x, y, z;
    hn::LoadInterleaved3(df, in + 3 * at, x, y, z);
    apply_vector<K, A, B, C>(df, gf, sc, x, y, z);
    hn::StoreInterleaved3(x, y, z, df, out + 3 * at);
  };
  if constexpr (kHasSinCos<K>) {
    const auto half_angle = [&](auto half) {
      return sincos_argument<false>(dd, gd, hn::PromoteTo(dd, half));
    };
    const auto in_range = [&](auto t) { return hn::AllTrue(dd, hn::Abs(t) <= hn::Set(dd, kFloatAngleRange)); };
    for (size_t i = 0; i < whole; i += kFloatRun) {
      const size_t m = std::min(kFloatRun, whole - i);
      HWY_ALIGN float s[kFloatRun], c[kFloatRun];
      bool near[kFloatRun / 4];  // per vector (4 float32 lanes or more): its angles reduced here
      for (size_t j = 0; j < m; j += lanes) {
        VF x, y, z;
        hn::LoadInterleaved3(df, in + 3 * (i + j), x, y, z);
        const VF pa = coordinate<A>(x, y, z);
        const auto t_lo = half_angle(hn::LowerHalf(dfh, pa)), t_hi = half_angle(hn::UpperHalf(dfh, pa));
        near[j / lanes] = in_range(t_lo) && in_range(t_hi);
        const VF t = near[j / lanes] ? hn::Combine(df, hn::DemoteTo(dfh, reduced_half_angle(dd, t_hi)),
                                                   hn::DemoteTo(dfh, reduced_half_angle(dd, t_lo)))
                                     : hn::Zero(df);  // not used; 0 raises no exception
        hn::Store(t, df, s + j);
      }
      sincos_of_run(s, c, m);
      for (size_t j = 0; j < m; j += lanes) {
        if (near[j / lanes])
          warp_vector(i + j, StoredSinCos<DF>{df, s + j, c + j});
        else
          apply_points<K, A, B, C>(params, in + 3 * (i + j), out + 3 * (i + j), lanes);
      }
    }
  } else {
    for (size_t i = 0; i < whole; i += lanes) warp_vector(i, DirectSinCos<DF>{df});
  }
  if (whole < n) apply_points<K, A, B, C>(params, in + 3 * whole, out + 3 * whole, n - whole);
}
#endif

template <Kind K, int A, int B, int C>
void jacobian(const GlobalParams& params, const double* in, double* jacobians, size_t n) {
  using D = JacobianTag;
  using V = VecOf<D>;
  const D d;
  const Params<D> g(d, params);
  const size_t lanes = hn::Lanes(d);
  // Mat3 is column-major: lane l's 9 entries are contiguous, j[e] holds entry e of each lane.
  const auto write = [&](size_t at, size_t count, const V* j) {
#if HWY_TARGET != HWY_SCALAR
    if constexpr (hn::MaxLanes(D()) == 4) {
      if (count == 4) {
        // 4 × 4 transposes of entries 0–3 and 4–7: each point's first 8 entries in two stores,
        // the 9th alone (where the entries went out lane by lane, 36 scalar stores a vector).
        V rows[2][4];
        for (int h = 0; h < 2; ++h) {
          const V* e = j + 4 * h;
          const V t0 = hn::InterleaveLower(d, e[0], e[1]), t1 = hn::InterleaveUpper(d, e[0], e[1]);
          const V t2 = hn::InterleaveLower(d, e[2], e[3]), t3 = hn::InterleaveUpper(d, e[2], e[3]);
          rows[h][0] = hn::ConcatLowerLower(d, t2, t0);
          rows[h][1] = hn::ConcatLowerLower(d, t3, t1);
          rows[h][2] = hn::ConcatUpperUpper(d, t2, t0);
          rows[h][3] = hn::ConcatUpperUpper(d, t3, t1);
        }
        HWY_ALIGN double last[4];
        hn::Store(j[8], d, last);
        for (size_t l = 0; l < 4; ++l) {
          double* out = jacobians + 9 * (at + l);
          hn::StoreU(rows[0][l], d, out);
          hn::StoreU(rows[1][l], d, out + 4);
          out[8] = last[l];
        }
        return;
      }
    }
#endif
    HWY_ALIGN double lane_values[9][hn::MaxLanes(d)];
    for (int e = 0; e < 9; ++e) hn::Store(j[e], d, lane_values[e]);
    for (size_t l = 0; l < count; ++l)
      for (int e = 0; e < 9; ++e) jacobians[9 * (at + l) + e] = lane_values[e][l];
  };
  const auto load_at = [&](size_t i, V& x, V& y, V& z) {
    hn::LoadInterleaved3(d, in + 3 * i, x, y, z);
  };
  const size_t i = whole_vectors<K, true, A>(d, g, n, load_at, [&](size_t at, const auto& sc) {
    V x, y, z, j[9];
    load_at(at, x, y, z);
    jacobian_vector<K, A, B, C>(d, g, sc, x, y, z, j);
    write(at, lanes, j);
  });
  if (i == n) return;
  V x, y, z, j[9];
  HWY_ALIGN double tail[3 * hn::MaxLanes(d)] = {};
  std::memcpy(tail, in + 3 * i, 3 * (n - i) * sizeof(double));
  hn::LoadInterleaved3(d, tail, x, y, z);
  jacobian_vector<K, A, B, C>(d, g, DirectSinCos<D>{d}, x, y, z, j);
  write(i, n - i, j);
}

template <int I>
using Index = std::integral_constant<int, I>;

/// f(kind, A, B, C) with g's kind and axes as std::integral_constant arguments.
template <class F>
HWY_INLINE void with_kind_and_axes(const GlobalParams& g, F&& f) {
  auto axes = [&](auto kind) {
    switch (g.a * 3 + g.b) {  // (a, b) names the permutation; c is the third axis
      case 0 * 3 + 1:
        return f(kind, Index<0>{}, Index<1>{}, Index<2>{});
      case 0 * 3 + 2:
        return f(kind, Index<0>{}, Index<2>{}, Index<1>{});
      case 1 * 3 + 0:
        return f(kind, Index<1>{}, Index<0>{}, Index<2>{});
      case 1 * 3 + 2:
        return f(kind, Index<1>{}, Index<2>{}, Index<0>{});
      case 2 * 3 + 0:
        return f(kind, Index<2>{}, Index<0>{}, Index<1>{});
      case 2 * 3 + 1:
        return f(kind, Index<2>{}, Index<1>{}, Index<0>{});
      default:
        HWY_ABORT("global warp axes %d %d %d are not a permutation of 0 1 2", g.a, g.b, g.c);
    }
  };
  switch (g.kind) {
    case Kind::twist:
      return axes(std::integral_constant<Kind, Kind::twist>{});
    case Kind::taper:
      return axes(std::integral_constant<Kind, Kind::taper>{});
    case Kind::bend:
      return axes(std::integral_constant<Kind, Kind::bend>{});
    case Kind::shear:
      return axes(std::integral_constant<Kind, Kind::shear>{});
  }
}

void ApplyDouble(const GlobalParams& g, const double* in, double* out, size_t n) {
  with_kind_and_axes(g, [&](auto k, auto a, auto b, auto c) {
    apply_points<decltype(k)::value, decltype(a)::value, decltype(b)::value, decltype(c)::value>(
        g, in, out, n);
  });
}
void ApplyFloat(const GlobalParams& g, const float* in, float* out, size_t n) {
#if HWY_TARGET != HWY_SCALAR
  const bool float_arithmetic = float_arithmetic_holds(g);
#endif
  with_kind_and_axes(g, [&](auto k, auto a, auto b, auto c) {
    constexpr Kind kK = decltype(k)::value;
    constexpr int kA = decltype(a)::value, kB = decltype(b)::value, kC = decltype(c)::value;
#if HWY_TARGET != HWY_SCALAR
    if (float_arithmetic) return apply_float_arithmetic<kK, kA, kB, kC>(g, in, out, n);
#endif
    apply_points<kK, kA, kB, kC>(g, in, out, n);
  });
}
void Jacobian(const GlobalParams& g, const double* in, double* jacobians, size_t n) {
  with_kind_and_axes(g, [&](auto k, auto a, auto b, auto c) {
    jacobian<decltype(k)::value, decltype(a)::value, decltype(b)::value, decltype(c)::value>(
        g, in, jacobians, n);
  });
}

// Highway's own name for the instruction set this copy was compiled for.
int64_t CompiledTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace warpkit::simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace warpkit::simd {
HWY_EXPORT(ApplyDouble);
HWY_EXPORT(ApplyFloat);
HWY_EXPORT(Jacobian);
HWY_EXPORT(CompiledTarget);

namespace {
std::atomic<bool> scalar_selected{false};
// Blocks a multiple of every target's lane count, so the lane grouping is the same for any split.
constexpr std::size_t kBlock = 4096;

template <class F>
void in_blocks(std::size_t n, F&& f) {
  const std::ptrdiff_t blocks = static_cast<std::ptrdiff_t>((n + kBlock - 1) / kBlock);
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    const std::size_t start = static_cast<std::size_t>(b) * kBlock;
    f(start, std::min(kBlock, n - start));
  }
}
}  // namespace

bool vector_path() { return !scalar_selected.load(std::memory_order_relaxed); }

void apply(const GlobalParams& g, const double* in, double* out, std::size_t n) {
  in_blocks(n, [&](std::size_t s, std::size_t c) { HWY_DYNAMIC_DISPATCH(ApplyDouble)(g, in + 3 * s, out + 3 * s, c); });
}
void apply(const GlobalParams& g, const float* in, float* out, std::size_t n) {
  in_blocks(n, [&](std::size_t s, std::size_t c) { HWY_DYNAMIC_DISPATCH(ApplyFloat)(g, in + 3 * s, out + 3 * s, c); });
}
void jacobian(const GlobalParams& g, const double* in, double* jacobians, std::size_t n) {
  in_blocks(n, [&](std::size_t s, std::size_t c) { HWY_DYNAMIC_DISPATCH(Jacobian)(g, in + 3 * s, jacobians + 9 * s, c); });
}
}  // namespace warpkit::simd

namespace warpkit {
namespace {
std::string target_name(int64_t target) { return target == HWY_EMU128 ? "SSE2" : hwy::TargetName(target); }
}  // namespace

std::vector<std::string> simd_targets() {
  std::vector<std::string> names;
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) names.push_back(target_name(t));
  names.push_back("scalar");
  return names;
}

std::string simd_target() {
  if (simd::scalar_selected.load()) return "scalar";
  return target_name(HWY_DYNAMIC_DISPATCH(simd::CompiledTarget)());
}

void set_simd_target(const std::string& name) {
  if (name.empty() || name == "scalar") {
    hwy::SetSupportedTargetsForTest(0);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    simd::scalar_selected = name == "scalar";
    return;
  }
  hwy::SetSupportedTargetsForTest(0);
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) {
    if (target_name(t) != name) continue;
    hwy::SetSupportedTargetsForTest(t);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    simd::scalar_selected = false;
    return;
  }
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
  throw std::invalid_argument("set_simd_target: '" + name + "' is not one of this CPU's targets");
}
}  // namespace warpkit
#endif  // HWY_ONCE

#else  // !WARPKIT_HAVE_SIMD: the scalar loops only

namespace warpkit::simd {
bool vector_path() { return false; }
void apply(const GlobalParams&, const double*, double*, std::size_t) {
  throw std::logic_error("warpkit built without its SIMD library");
}
void apply(const GlobalParams&, const float*, float*, std::size_t) {
  throw std::logic_error("warpkit built without its SIMD library");
}
void jacobian(const GlobalParams&, const double*, double*, std::size_t) {
  throw std::logic_error("warpkit built without its SIMD library");
}
}  // namespace warpkit::simd

namespace warpkit {
std::vector<std::string> simd_targets() { return {"scalar"}; }
std::string simd_target() { return "scalar"; }
void set_simd_target(const std::string& name) {
  if (!name.empty() && name != "scalar")
    throw std::invalid_argument("set_simd_target: '" + name + "' is not one of this build's targets (scalar only)");
}
}  // namespace warpkit

#endif  // WARPKIT_HAVE_SIMD
