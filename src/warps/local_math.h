#pragma once
/// \file local_math.h (internal)
/// The formulas shared by the local deformers (issue 3): the one-reference-set displacement
/// with its rotation rule, the blend of several displacements, and the parallel bind loop.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "warpkit/core/errors.h"
#include "warpkit/core/run_options.h"
#include "warpkit/core/binding.h"

namespace warpkit::local {

/// Tangents (or normals) closer to parallel than this (|t̂_R × t̂_W|) count as parallel.
constexpr double parallel_tolerance = 1e-12;

/// Rodrigues: v rotated about the unit axis a by angle phi.
inline Vec3 rotate(const Vec3& a, double phi, const Vec3& v) {
  const double c = std::cos(phi), s = std::sin(phi);
  return c * v + s * a.cross(v) + (1 - c) * a.dot(v) * a;
}

/// The rotation turning unit r into unit w: axis unit(r × w), angle atan2(|r × w|, r·w).
/// Parallel: none (false). Anti-parallel: angle π about unit(r × e), e the coordinate axis of
/// the smallest |r| component (x before y before z on ties). r or w zero: none.
inline bool turn(const Vec3& r, const Vec3& w, Vec3& axis, double& angle) {
  if (r.squaredNorm() == 0 || w.squaredNorm() == 0) return false;
  const Vec3 c = r.cross(w);
  const double sine = c.norm(), cosine = r.dot(w);
  if (sine > parallel_tolerance) {
    axis = c / sine;
    angle = std::atan2(sine, cosine);
    return true;
  }
  if (cosine > 0) return false;
  int e = 0;
  const Vec3 m = r.cwiseAbs();
  if (m[1] < m[e]) e = 1;
  if (m[2] < m[e]) e = 2;
  axis = r.cross(Vec3::Unit(e)).normalized();
  angle = M_PI;
  return true;
}

/// Δp of one reference set (issue 3):
/// p' = R_p + F·(W_p − R_p) + Rot(â, ρ·θ·F)·[(1 + (s − 1)·F)·(p − R_p)], Δp = p' − p.
inline Vec3 displacement(const Vec3& p, const Vec3& rp, const Vec3& wp, const Vec3& tr,
                         const Vec3& tw, double f, double scale, double rotation) {
  Vec3 arm = (1 + (scale - 1) * f) * (p - rp);
  Vec3 axis;
  double angle = 0;
  if (rotation > 0 && turn(tr, tw, axis, angle)) arm = rotate(axis, rotation * angle * f, arm);
  return rp + f * (wp - rp) + arm - p;
}

/// Blends d[0..n): biased p' = p + Σ Δ_i |Δ_i|^m / Σ |Δ_i|^m skipping |Δ_i| < skip (all
/// skipped: 0); sum Σ Δ_i; max Σ Δ_i shortened to max_i |Δ_i|. Weights are taken relative to
/// the largest |Δ_i| so |Δ|^m neither overflows nor underflows.
inline Vec3 blend(const Vec3* d, std::size_t n, Blend mode, double m, double skip) {
  if (n == 1 && mode != Blend::biased) return d[0];
  Vec3 sum = Vec3::Zero();
  double largest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += d[i];
    largest = std::max(largest, d[i].norm());
  }
  switch (mode) {
    case Blend::sum:
      return sum;
    case Blend::max: {
      const double length = sum.norm();
      return length > largest ? Vec3(sum * (largest / length)) : sum;
    }
    case Blend::biased:
      break;
  }
  if (!(largest >= skip) || largest == 0) return Vec3::Zero();
  Vec3 num = Vec3::Zero();
  double den = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double length = d[i].norm();
    if (length < skip) continue;
    const double w = std::pow(length / largest, m);
    num += w * d[i];
    den += w;
  }
  return num / den;
}

/// Runs influences_of(i, p, out) for every point (appending its influences to out) in
/// parallel chunks and assembles the binding, influences sorted by point. Between blocks of
/// chunks it reports progress ("binding") and checks for cancellation (run_options.h).
template <class F>
Binding bind_points(ConstPointsView points, const RunOptions& run, std::uint64_t fingerprint,
                    F influences_of) {
  Binding b;
  b.rest = points;
  b.fingerprint = fingerprint;
  const std::size_t n = static_cast<std::size_t>(points.rows());
  if (n > 0xffffffffu) throw Error("cannot bind more than 2^32 − 1 points");
  // Checked before the parallel loop, which must not throw.
  for (std::size_t i = 0; i < n; ++i)
    if (!points.row(static_cast<Eigen::Index>(i)).allFinite())
      throw Error("bind: point " + std::to_string(i) + " is not finite");
  const std::size_t chunk = 1024, block = 32;  // a block: ~32k points, a few ms
  const std::size_t chunks = (n + chunk - 1) / chunk;
  std::vector<std::vector<Influence>> parts(chunks);
  std::vector<std::size_t> counts(n, 0);
  for (std::size_t c0 = 0; c0 < chunks; c0 += block) {
    run.check_cancel();
    if (chunks > block) run.report(static_cast<double>(c0) / static_cast<double>(chunks), "binding");
    const std::size_t c1 = std::min(chunks, c0 + block);
#pragma omp parallel for schedule(dynamic, 1) if (c1 - c0 > 1)
    for (std::size_t c = c0; c < c1; ++c) {
      const std::size_t end = std::min(n, (c + 1) * chunk);
      for (std::size_t i = c * chunk; i < end; ++i) {
        const std::size_t before = parts[c].size();
        influences_of(static_cast<std::uint32_t>(i),
                      Vec3(points.row(static_cast<Eigen::Index>(i)).transpose()), parts[c]);
        counts[i] = parts[c].size() - before;
      }
    }
  }
  run.check_cancel();
  b.offsets.resize(n + 1);
  b.offsets[0] = 0;
  for (std::size_t i = 0; i < n; ++i) b.offsets[i + 1] = b.offsets[i] + counts[i];
  b.influences.reserve(b.offsets[n]);
  for (auto& part : parts) b.influences.insert(b.influences.end(), part.begin(), part.end());
  if (chunks > block) run.report(1.0, "binding");
  return b;
}

/// Deforms every bound point: out_i = p_i + blend(Δ_1 … Δ_k) over its influences, with
/// Δ = delta(p_i, influence); unbound points are copied. Parallel over points.
template <class Delta>
void deform_points(const Binding& b, PointsView out, Blend mode, double m, double skip,
                   Delta delta) {
  const Eigen::Index n = static_cast<Eigen::Index>(b.point_count());
#pragma omp parallel if (n > 1024)
  {
    std::vector<Vec3> deltas;
#pragma omp for schedule(dynamic, 1024)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec3 p = b.rest.row(i).transpose();
      const std::size_t k0 = b.offsets[static_cast<std::size_t>(i)],
                        k1 = b.offsets[static_cast<std::size_t>(i) + 1];
      if (k0 == k1) {
        out.row(i) = p.transpose();
        continue;
      }
      deltas.clear();
      for (std::size_t k = k0; k < k1; ++k) deltas.push_back(delta(p, b.influences[k]));
      out.row(i) = (p + blend(deltas.data(), deltas.size(), mode, m, skip)).transpose();
    }
  }
}

/// Checks that a binding can be deformed into out by the deformer with `fingerprint`
/// (BoundDeformer::bind_fingerprint): any other binding is refused before a single read.
inline void check_binding(const Binding& b, const PointsView& out, std::uint64_t fingerprint) {
  if (b.fingerprint != fingerprint)
    throw Error(
        "deform: the binding was made by another deformer, or before a change of this one's "
        "reference set, radius, falloff or mode: bind again");
  if (static_cast<std::size_t>(out.rows()) != b.point_count())
    throw Error("deform: output has " + std::to_string(out.rows()) +
                " points but the binding has " + std::to_string(b.point_count()));
  if (b.offsets.size() != b.point_count() + 1) throw Error("deform: malformed binding (offsets)");
}

/// Jacobians of deform at the bound points by central differences of bind + deform at each
/// bound point's neighbours (jacobian_by_differences): exact identity at unbound points.
/// The oracle for the closed forms; used where a deformer has none.
void jacobians_by_differences(const BoundDeformer& deformer, const Binding& b, Mat3* jacobians);

}  // namespace warpkit::local
