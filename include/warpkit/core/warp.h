#pragma once
/// \file warp.h
/// The core abstraction: a warp D: R³ → R³ with its Jacobian and (where it exists) its inverse,
/// applied in batches to contiguous N×3 point arrays. One warp moves mesh vertices, surface
/// control points and implicit-field samples alike.
///
/// Two API shapes (see STYLE.md):
///  - a pure map (Twist, Taper, Bend, Shear) is a small value type with inline
///    `Vec3 apply(Vec3)`, `Mat3 jacobian(Vec3)`, `std::optional<Vec3> inverse(Vec3)`;
///    MapWarp<T> wraps it into the virtual batch interface with a tight, parallel loop;
///  - a bound deformer (wires, points, surfaces) binds once and deforms many; it also implements
///    Warp so it can sit in a Rig.

#include <cstdint>
#include <functional>
#include <type_traits>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

/// What a warp found about the points it is applied to (Warp::check_domain).
struct DomainReport {
  std::size_t invalid = 0;  ///< points where the warp is undefined: an error (e.g. taper scale < 0)
  std::size_t folded = 0;   ///< points where the warp folds space (det J ≤ 0): a warning
  std::size_t first = 0;    ///< index of the first invalid (else first folded) point
  std::string what;         ///< one-line description of the condition, for messages
};

/// A map D: R³ → R³ applied to batches of points. Virtual at the batch level only.
class Warp {
 public:
  virtual ~Warp() = default;

  /// The rig `type` of this warp ("twist", "wires", …).
  virtual std::string type() const = 0;

  /// out.row(i) = D(in.row(i)). \pre in.rows() == out.rows(); in and out may be the same buffer.
  virtual void apply(ConstPointsView in, PointsView out) const = 0;

  /// float32 points in and out (Blender's, three.js's and glTF's positions), computed in at
  /// least float32 precision: every coordinate within 2⁻²² of the result's bounding-box
  /// diagonal of the float64 apply (about 2 float32 ulps where that box holds the origin). The
  /// global warps (MapWarp) read and write the floats in place, in float32 arithmetic on the
  /// vector path (their angles in float64; warps/simd.h); this default runs blocks of 65536
  /// points through one float64 buffer (no copy of the whole array) and rounds once. The entry
  /// point for the float32 buffers of the Python and browser bindings.
  /// \pre in.rows() == out.rows(); in and out may be the same buffer.
  virtual void apply(ConstPointsViewF in, PointsViewF out) const;

  /// jacobians[i] = ∂D/∂p at in.row(i) (exact where the warp has a closed form).
  /// \pre jacobians has in.rows() entries.
  virtual void jacobian(ConstPointsView in, Mat3* jacobians) const = 0;

  /// out.row(i) = D⁻¹(in.row(i)) and has_preimage[i] = 1, or has_preimage[i] = 0 (out row NaN)
  /// where no preimage exists (never a made-up point). Default: Newton on apply/jacobian,
  /// seeded by the fixed point x − (D(x) − x), with damping (invert_numerically).
  virtual void inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const;

  /// Checks the points the warp is about to move: invalid (an error) and folded (a warning).
  virtual DomainReport check_domain(ConstPointsView in) const;

  // Single-point conveniences (not for hot loops).
  Vec3 apply_point(const Vec3& p) const;
  Mat3 jacobian_point(const Vec3& p) const;
  std::optional<Vec3> inverse_point(const Vec3& p) const;
};

/// Options of the numeric inverse used by local warps.
struct InverseOptions {
  int max_iterations = 50;   ///< Newton steps before giving up
  double tolerance = 1e-12;  ///< stop when |D(x) − y| ≤ tolerance · (1 + |y|), model units
};

/// Newton for one point: x with |D(x) − y| ≤ tolerance·(1 + |y|), starting at `seed` (at y
/// where D(seed) is not finite), halving the step while the residual does not decrease;
/// nullopt where it does not converge or J is singular. The single-point core of
/// invert_numerically, for pure maps without a closed-form inverse (Lattice).
std::optional<Vec3> newton_inverse(const std::function<Vec3(const Vec3&)>& apply,
                                   const std::function<Mat3(const Vec3&)>& jacobian, const Vec3& y,
                                   const Vec3& seed, const InverseOptions& options = {});

/// Numeric inverse of any warp: Newton with the warp's Jacobian, seeded by y − (D(y) − y),
/// halving the step while the residual grows. has_preimage[i] = 0 where it does not converge.
void invert_numerically(const Warp& warp, ConstPointsView in, PointsView out,
                        std::uint8_t* has_preimage, const InverseOptions& options = {});

/// Jacobians by central differences of apply (step h relative to the point's magnitude);
/// for warps without a closed-form Jacobian.
void jacobian_by_differences(const Warp& warp, ConstPointsView in, Mat3* jacobians,
                             double relative_step = 1e-6);

namespace detail {
// Whether a pure map has its own batch loops (the global warps' vectorised ones) besides the
// per-point apply/jacobian.
template <class T, class = void>
struct has_batch_apply : std::false_type {};
template <class T>
struct has_batch_apply<T, std::void_t<decltype(std::declval<const T&>().apply(std::declval<ConstPointsView>(),
                                                                               std::declval<PointsView>()))>>
    : std::true_type {};
template <class T, class = void>
struct has_batch_apply_f32 : std::false_type {};
template <class T>
struct has_batch_apply_f32<T, std::void_t<decltype(std::declval<const T&>().apply(
                                  std::declval<ConstPointsViewF>(), std::declval<PointsViewF>()))>>
    : std::true_type {};
template <class T, class = void>
struct has_batch_jacobian : std::false_type {};
template <class T>
struct has_batch_jacobian<T, std::void_t<decltype(std::declval<const T&>().jacobian(
                                 std::declval<ConstPointsView>(), std::declval<Mat3*>()))>> : std::true_type {};
}  // namespace detail

/// Adapts a pure map value type T (with inline apply/jacobian/inverse/type, and optionally
/// check_domain) into the batch interface: one tight loop per batch, parallel over points.
template <class T>
class MapWarp final : public Warp {
 public:
  explicit MapWarp(T map) : map_(std::move(map)) {}
  const T& map() const { return map_; }
  /// Replaces the map (an edit of a rig stage's parameters: `T` validated them).
  void set_map(T map) { map_ = std::move(map); }

  std::string type() const override { return T::type_name; }

  void apply(ConstPointsView in, PointsView out) const override {
    if constexpr (detail::has_batch_apply<T>::value) {
      map_.apply(in, out);
    } else {
      const Eigen::Index n = in.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
      for (Eigen::Index i = 0; i < n; ++i) out.row(i) = map_.apply(in.row(i).transpose()).transpose();
    }
  }
  /// float32 in place: the map's own float32 batch loop where it has one (the global warps), else
  /// each point widened to float64 in registers, warped, rounded back.
  void apply(ConstPointsViewF in, PointsViewF out) const override {
    if constexpr (detail::has_batch_apply_f32<T>::value) {
      map_.apply(in, out);
    } else {
      const Eigen::Index n = in.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
      for (Eigen::Index i = 0; i < n; ++i)
        out.row(i) = map_.apply(in.row(i).transpose().template cast<double>()).transpose().template cast<float>();
    }
  }
  void jacobian(ConstPointsView in, Mat3* jacobians) const override {
    if constexpr (detail::has_batch_jacobian<T>::value) {
      map_.jacobian(in, jacobians);
    } else {
      const Eigen::Index n = in.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
      for (Eigen::Index i = 0; i < n; ++i) jacobians[i] = map_.jacobian(in.row(i).transpose());
    }
  }
  void inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const override {
    const Eigen::Index n = in.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::optional<Vec3> q = map_.inverse(in.row(i).transpose());
      has_preimage[i] = q.has_value();
      const Vec3 v = q ? *q : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
      out.row(i) = v.transpose();
    }
  }
  DomainReport check_domain(ConstPointsView in) const override { return map_.check_domain(in); }

 private:
  T map_;
};

}  // namespace warpkit
