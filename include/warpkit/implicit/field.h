#pragma once
/// \file field.h
/// Implicit surfaces: scalar fields f: R³ → R whose zero set {x : f(x) = 0} is the surface.
///
/// Conventions (docs/implicit.md):
///  - f < 0 inside, f > 0 outside, the surface at f = 0;
///  - the primitives (sphere, ellipsoid, box, torus, cylinder, capsule, plane) are exact signed
///    Euclidean distances; Blob (Wyvill soft objects) is not a distance: f = iso − Σ kernel;
///  - a value of +∞ means "undefined here, treat as outside, never a surface" (WarpedField
///    returns it where the warp has no preimage);
///  - every node evaluates whole batches: one virtual call per node per batch of contiguous
///    N×3 points, tight loops inside. All gradients are analytic (no finite differences).
///
/// A field of the scene tree is immutable after construction and shared through FieldPtr.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "warpkit/core/geometry.h"
#include "warpkit/core/types.h"
#include "warpkit/core/warp.h"

namespace warpkit::implicit {

/// An axis-aligned box; components may be ±∞ (an unbounded field) and min > max means empty.
struct Bounds {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  /// The whole space (an unbounded field such as a plane).
  static Bounds infinite();
  bool empty() const { return (min.array() > max.array()).any(); }
  /// Non-empty with finite corners.
  bool finite() const;
  /// Smallest box containing both (empty boxes are ignored).
  Bounds merged(const Bounds& other) const;
  /// Largest box inside both (possibly empty).
  Bounds intersected(const Bounds& other) const;
  /// Grown by `margin` (model units) on every side; empty and infinite boxes are returned as is.
  Bounds padded(double margin) const;
};

/// A scalar field with gradient, evaluated in batches.
class Field {
 public:
  virtual ~Field() = default;

  /// The scene `type` of this node ("sphere", "union", …; "warped" for WarpedField).
  virtual std::string type() const = 0;

  /// values[i] = f(points.row(i)). \pre values has points.rows() entries.
  virtual void values(ConstPointsView points, double* values) const = 0;

  /// values[i] = f(pᵢ) and gradients.row(i) = ∇f(pᵢ). Where ∇f is undefined (a sphere's centre,
  /// a torus' core circle, a medial point) some unit vector is returned, never NaN.
  /// \pre values has points.rows() entries; gradients.rows() == points.rows().
  virtual void gradients(ConstPointsView points, double* values, PointsView gradients) const = 0;

  /// A box containing every point where f ≤ 0 (the inside and the surface); infinite for
  /// unbounded fields (a plane), empty when the inside is empty.
  virtual Bounds bounds() const = 0;

  /// A Lipschitz constant L of f: |f(x) − f(y)| ≤ L·|x − y| for all x, y (1 for the exact
  /// distances; composites from their children). nullopt where none is known (the default,
  /// and WarpedField, whose constant depends on where the warp is looked at). The sparse
  /// polygoniser skips a box of the grid where |f(centre)| > L·half-diagonal (docs/implicit.md).
  virtual std::optional<double> lipschitz() const { return std::nullopt; }

  // Single-point conveniences (not for hot loops).
  double value(const Vec3& p) const;
  Vec3 gradient(const Vec3& p) const;
};

using FieldPtr = std::shared_ptr<const Field>;

// --- primitives: exact signed distances ----------------------------------------------------

/// |p − c| − r. \throw std::invalid_argument unless radius > 0.
class Sphere final : public Field {
 public:
  Sphere(const Vec3& center, double radius);
  std::string type() const override { return "sphere"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 center_;
  double radius_;
};

/// Axis-aligned ellipsoid Σ ((x − c)ᵢ / aᵢ)² = 1. Its exact signed distance has no closed form
/// (the closest point is the root of a degree-6 polynomial); it is computed to machine
/// precision by Eberly's robust bisection on the closest-point equation ("Distance from a Point
/// to an Ellipse, an Ellipsoid, or a Hyperellipsoid", 2013), so the value *is* the exact signed
/// distance up to rounding, not a bound. Gradient: the unit normal at the closest point
/// (analytic). \throw std::invalid_argument unless every radius > 0.
class Ellipsoid final : public Field {
 public:
  Ellipsoid(const Vec3& center, const Vec3& radii);
  std::string type() const override { return "ellipsoid"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 center_, radii_;
};

/// Axis-aligned box of full extents `size` centred at `center`, its edges and corners rounded
/// with radius `rounding` (0: sharp). Exact signed distance; analytic gradient.
/// \throw std::invalid_argument unless size > 0 and 0 ≤ rounding ≤ min(size)/2.
class Box final : public Field {
 public:
  Box(const Vec3& center, const Vec3& size, double rounding = 0.0);
  std::string type() const override { return "box"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 center_, half_core_;  // half_core_ = size/2 − rounding
  double rounding_;
};

/// Torus around `axis` through `center`: distance to the core circle of radius `major`, minus
/// `minor`. Exact signed distance; analytic gradient.
/// \throw std::invalid_argument unless major > 0, minor > 0 and axis ≠ 0 (normalised here).
class Torus final : public Field {
 public:
  Torus(const Vec3& center, const Vec3& axis, double major, double minor);
  std::string type() const override { return "torus"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 center_, axis_;
  double major_, minor_;
};

/// Capped cylinder around `axis` through `center`, of radius `radius` and full length `height`
/// (from −height/2 to +height/2 along the axis). Exact signed distance; analytic gradient.
/// \throw std::invalid_argument unless radius > 0, height > 0 and axis ≠ 0.
class Cylinder final : public Field {
 public:
  Cylinder(const Vec3& center, const Vec3& axis, double radius, double height);
  std::string type() const override { return "cylinder"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 center_, axis_;
  double radius_, half_height_;
};

/// Points within `radius` of the segment ab (a = b gives a sphere). Exact signed distance.
/// \throw std::invalid_argument unless radius > 0.
class Capsule final : public Field {
 public:
  Capsule(const Vec3& a, const Vec3& b, double radius);
  std::string type() const override { return "capsule"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 a_, b_;
  double radius_;
};

/// Half-space n̂·x ≤ offset (n̂ = normal/|normal|): f = n̂·x − offset, inside below the plane.
/// Unbounded: polygonise it only inside given bounds or intersected with a bounded field.
/// \throw std::invalid_argument unless normal ≠ 0.
class Plane final : public Field {
 public:
  Plane(const Vec3& normal, double offset);
  std::string type() const override { return "plane"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  std::optional<double> lipschitz() const override { return 1.0; }  ///< an exact distance

 private:
  Vec3 normal_;
  double offset_;
};

// --- soft objects --------------------------------------------------------------------------

/// Wyvill soft objects (G. Wyvill, C. McPheeters, B. Wyvill, "Data Structure for Soft Objects",
/// The Visual Computer 2(4), 1986): each centre cᵢ with radius Rᵢ contributes the kernel
///   C(r) = 1 − 4/9 (r/R)⁶ + 17/9 (r/R)⁴ − 22/9 (r/R)²  for r < R, 0 beyond
/// (C(0) = 1, C(R) = 0, C'(0) = C'(R) = 0). The field is f = iso − Σ C(|x − cᵢ|), so f < 0
/// inside (where the summed density exceeds iso) and the surface is the density's iso-surface.
/// f is not a distance (|∇f| varies, f = iso far away). Analytic gradient.
/// \throw std::invalid_argument unless centres and radii have the same non-zero count, every
///        radius > 0 and iso > 0.
class Blob final : public Field {
 public:
  Blob(std::vector<Vec3> centers, std::vector<double> radii, double iso = 0.5);
  std::string type() const override { return "blob"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  /// Σᵢ max|C'|/Rᵢ: the kernel's steepest slope, max over r ∈ [0, R] of |dC/dr|, is 1.583430/R
  /// (at r = 0.50347·R, a root of C''), bounded here by 1.5835/R.
  std::optional<double> lipschitz() const override;

 private:
  std::vector<Vec3> centers_;
  std::vector<double> radii_;
  double iso_;
};

// --- composition ---------------------------------------------------------------------------

enum class CsgOperation {
  union_,        ///< min over the children
  intersection,  ///< max over the children
  difference     ///< the first child minus all others: max(f₀, −f₁, −f₂, …)
};

/// Constructive solid geometry over one or more children, folded left to right. With
/// blend = k > 0 the min/max become the polynomial smooth min/max (Quilez):
///   smin(a, b) = min(a, b) − h² k/4,  h = max(k − |a − b|, 0)/k,  smax(a, b) = −smin(−a, −b),
/// which differs from min/max only where |a − b| < k, by at most k/4; the result is then no
/// longer an exact distance near the blend. Analytic gradient: (1 − w)∇a + w∇b with w = h/2,
/// a the argument min/max picks and b the other one.
/// \throw std::invalid_argument unless children is non-empty without null entries and blend ≥ 0.
class Csg final : public Field {
 public:
  Csg(CsgOperation operation, std::vector<FieldPtr> children, double blend = 0.0);
  std::string type() const override;
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  /// The largest of the children's (min, max and the smooth blend have partial derivatives in
  /// [0, 1] summing to 1); nullopt when a child has none.
  std::optional<double> lipschitz() const override;

  CsgOperation operation() const { return operation_; }
  const std::vector<FieldPtr>& children() const { return children_; }

 private:
  CsgOperation operation_;
  std::vector<FieldPtr> children_;
  double blend_;
};

/// Similarity transform of a child: x = s·R·y + t (scale first, then rotate about `axis` by
/// `angle` radians, right-handed, then translate), evaluated as g(x) = s·f(Rᵀ(x − t)/s) so a
/// distance stays a distance; ∇g(x) = R ∇f(y) (analytic).
/// \throw std::invalid_argument unless child is non-null, scale > 0, and axis ≠ 0 (any axis is
///        accepted when angle = 0).
class Transform final : public Field {
 public:
  Transform(FieldPtr child, const Vec3& translate, const Vec3& axis, double angle, double scale);
  std::string type() const override { return "transform"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  Bounds bounds() const override;
  /// The child's (s·f(y/s) keeps the constant; rotations keep lengths).
  std::optional<double> lipschitz() const override;

 private:
  FieldPtr child_;
  Vec3 translate_;
  Mat3 rotation_;
  double scale_;
};

// --- warping -------------------------------------------------------------------------------

/// The field of a warped surface, g(P) = f(D⁻¹(P)), with ∇g(P) = J_D(q)⁻ᵀ ∇f(q), q = D⁻¹(P)
/// (Wyvill & van Overveld, "Warping as a Modelling Tool for CSG/Implicit Models", SMI 1997 —
/// the inverse map, not the forward one). Uses Warp::inverse (closed form for global warps,
/// Newton for local ones) and Warp::jacobian. Where D⁻¹(P) does not exist (or did not
/// converge) the value is +∞ — outside, never a surface: the polygoniser counts such samples
/// and emits nothing next to them — and the gradient is zero. Where det J = 0 (a fold) the
/// gradient is cof(J)·∇f = det(J)·J⁻ᵀ∇f, keeping the direction without a
/// division by zero.
/// Not a distance field even when f is one.
/// \throw std::invalid_argument unless field and warp are non-null.
class WarpedField final : public Field {
 public:
  WarpedField(FieldPtr field, std::shared_ptr<const Warp> warp);
  std::string type() const override { return "warped"; }
  void values(ConstPointsView points, double* values) const override;
  void gradients(ConstPointsView points, double* values, PointsView gradients) const override;
  /// Infinite: the warped field's extent is found by the polygoniser (forward-warped samples).
  Bounds bounds() const override { return Bounds::infinite(); }

  const Field& field() const { return *field_; }
  const Warp& warp() const { return *warp_; }

 private:
  FieldPtr field_;
  std::shared_ptr<const Warp> warp_;
};

/// The cofactor matrix cof(J) = det(J)·J⁻ᵀ; its one home is core/geometry.h.
using warpkit::cofactor;

}  // namespace warpkit::implicit
