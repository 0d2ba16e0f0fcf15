#pragma once
/// \file geometry.h
/// Small geometric formulas shared by every layer: how normals follow a warp, and the length
/// that relative tolerances are measured against.

#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

/// The cofactor matrix cof(J) = det(J)·J⁻ᵀ, built from its columns (j₁×j₂, j₂×j₀, j₀×j₁): no
/// inverse, and defined where J is singular too. Normals transform as n' ∝ cof(J)·n
/// \cite barr1984global.
Mat3 cofactor(const Mat3& j);

/// The normal n carried by a warp with Jacobian J at its point: cof(J)·n / |cof(J)·n|
/// \cite barr1984global. J exactly the identity returns n with its bits unchanged (normalised or
/// not); a zero or non-finite cof(J)·n (J singular across n, n zero, NaN or infinite entries)
/// returns the zero vector: no direction, never NaN.
Vec3 transform_normal(const Mat3& j, const Vec3& n);

/// Length of the diagonal of the axis-aligned bounding box of `points` (N×3, a PointMatrix or a
/// view, model units);
/// 0 for no points.
double bounding_box_diagonal(const Eigen::Ref<const PointMatrix>& points);
/// Length of the diagonal of the axis-aligned bounding box of `points`; 0 for no points.
double bounding_box_diagonal(const std::vector<Vec3>& points);

/// The scale of a set of control points that their tolerances are relative to (e.g. ties within
/// 1e-12 × scale): the bounding-box diagonal, or 1 where that is 0 (one point, or none).
double control_point_scale(const std::vector<Vec3>& points);

}  // namespace warpkit
