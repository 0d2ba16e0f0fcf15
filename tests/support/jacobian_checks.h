#pragma once
// The oracle for the local deformers' closed-form Jacobians (issue 9 §6): Richardson-extrapolated
// central differences of apply (bind + deform at every probe, nothing of the deformer's own
// Jacobian), and the test of whether a point's difference stencil stays inside one smooth piece
// of the map (it crosses neither x = 1, a corner wedge's boundary, an end region's boundary nor
// a tie between spans or patches).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "warpkit/core/binding.h"

namespace warpkit::test {

/// Issue 9 §6's bound on ‖J − J_differences‖_F / max(1, ‖J‖_F). The oracle below is good to
/// ~1e-11 on unit-size rigs (truncation O(h⁶) ≈ 1e-13, rounding ≈ 1e-16/h ≈ 1e-13, closest
/// points to ~1e-15), so this leaves four orders of magnitude for the closed forms' rounding.
constexpr double kJacobianTolerance = 1e-7;

/// Largest step of the oracle, model units: small against the radii of the test rigs (≥ 0.2)
/// so that h⁶·D⁷ stays below 1e-12, large against rounding.
constexpr double kRichardsonStep = 2e-3;

/// The 18 probes p ± (h/2^k)·e_a, a = 0..2, k = 0..2, in that order (a outer, k, sign inner).
inline PointMatrix richardson_probes(const Vec3& p, double h) {
  PointMatrix probes(18, 3);
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k < 3; ++k)
      for (int sign = 0; sign < 2; ++sign) {
        const double step = (sign ? -h : h) / (1 << k);
        probes.row(6 * a + 2 * k + sign) = (p + step * Vec3::Unit(a)).transpose();
      }
  return probes;
}

/// ∂D/∂p at p by central differences D(h), D(h/2), D(h/4) and two Richardson steps (the error
/// expansion of central differences is even in h): R₁ = (4D(h/2) − D(h))/3, R₂ = (16R₁' − R₁)/15.
inline Mat3 richardson_jacobian(const Warp& warp, const Vec3& p, double h = kRichardsonStep) {
  const PointMatrix probes = richardson_probes(p, h);
  PointMatrix mapped(18, 3);
  warp.apply(ConstPointsView(probes.data(), 18, 3), PointsView(mapped.data(), 18, 3));
  Mat3 j;
  for (int a = 0; a < 3; ++a) {
    Vec3 d[3];
    for (int k = 0; k < 3; ++k)
      d[k] = (mapped.row(6 * a + 2 * k) - mapped.row(6 * a + 2 * k + 1)).transpose() /
             (2 * h / (1 << k));
    const Vec3 r1 = (4 * d[1] - d[0]) / 3, r1b = (4 * d[2] - d[1]) / 3;
    j.col(a) = (16 * r1b - r1) / 15;
  }
  return j;
}

/// Why p's stencil is not inside one smooth piece of the deformer's map, or "" when it is:
/// every probe is bound to the same (source, span or patch, held flags, corner or not) as p, with
/// local parameters within 0.25 (no jump to another minimum of the same span).
inline std::string stencil_break(const BoundDeformer& d, const Vec3& p,
                                 double h = kRichardsonStep) {
  PointMatrix probes(19, 3);
  probes.topRows(18) = richardson_probes(p, h);
  probes.row(18) = p.transpose();
  const Binding b = d.bind(ConstPointsView(probes.data(), 19, 3));
  auto at = [&](std::size_t i) {
    return std::vector<Influence>(b.influences.begin() + static_cast<long>(b.offsets[i]),
                                  b.influences.begin() + static_cast<long>(b.offsets[i + 1]));
  };
  const std::vector<Influence> centre = at(18);
  for (std::size_t i = 0; i < 18; ++i) {
    const std::vector<Influence> probe = at(i);
    std::ostringstream why;
    if (probe.size() != centre.size()) {
      why << "probe " << i << " has " << probe.size() << " influences, the point " << centre.size();
      return why.str();
    }
    for (std::size_t k = 0; k < probe.size(); ++k) {
      const Influence &q = probe[k], &c = centre[k];
      if (q.source != c.source || q.span != c.span || q.held != c.held ||
          (q.corner >= 0) != (c.corner >= 0) || std::abs(q.u - c.u) > 0.25 ||
          std::abs(q.v - c.v) > 0.25) {
        why << "probe " << i << " influence " << k << " changes piece";
        return why.str();
      }
    }
  }
  return "";
}

/// The oracle's step at p: kRichardsonStep, or 1/20 of the distance to the nearest closest
/// point R_p where that is smaller (the map's features there, the corner rule's t(p) and
/// smoothstep's |v|³, have size |v|), and at least 1e-5 (rounding then ≈ 1e-11).
inline double richardson_step(const BoundDeformer& d, const Vec3& p) {
  const Binding b = d.bind(ConstPointsView(p.data(), 1, 3));
  double nearest = INFINITY;
  for (const Influence& inf : b.influences) nearest = std::min(nearest, (p - inf.closest).norm());
  return std::clamp(nearest / 100, 1e-5, kRichardsonStep);
}

/// ‖J − J_oracle‖_F / max(1, ‖J‖_F) at p with the oracle's step h.
inline double jacobian_error(const Warp& warp, const Vec3& p, double h = kRichardsonStep) {
  const Mat3 j = warp.jacobian_point(p);
  const Mat3 oracle = richardson_jacobian(warp, p, h);
  return (j - oracle).norm() / std::max(1.0, j.norm());
}

/// Checks the closed-form Jacobian against the oracle at every point of `points` whose stencil
/// is clean (stencil_break); returns how many were checked. `label` names the case in failures.
inline int expect_jacobians_match(const BoundDeformer& d, const std::vector<Vec3>& points,
                                  const std::string& label, double* worst = nullptr) {
  int checked = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double h = richardson_step(d, points[i]);
    if (!stencil_break(d, points[i], h).empty()) continue;
    ++checked;
    const double e = jacobian_error(d, points[i], h);
    if (worst) *worst = std::max(*worst, e);
    EXPECT_LE(e, kJacobianTolerance) << label << ": point " << i << " = " << points[i].transpose()
                                     << " (step " << h << ")\nclosed form\n"
                                     << d.jacobian_point(points[i]) << "\ndifferences\n"
                                     << richardson_jacobian(d, points[i], h);
  }
  return checked;
}

}  // namespace warpkit::test
