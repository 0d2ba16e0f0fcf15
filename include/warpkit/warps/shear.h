#pragma once
/// \file shear.h
/// Shear: q[direction] += k·â (Wyvill & van Overveld, "Warping as a Modelling Tool for
/// CSG/Implicit Models", SMI 1997: X = x + k·z). det J = 1; the inverse always exists.

#include <optional>

#include "warpkit/core/warp.h"
#include "warpkit/warps/axis_frame.h"

namespace warpkit {

class Shear {
 public:
  struct Options {
    Axis axis = Axis::z;         ///< the coordinate that drives the shear
    Axis direction = Axis::x;    ///< the coordinate that moves; must differ from axis
    Vec3 origin = Vec3::Zero();  ///< model units
    double rate = 0.0;           ///< k, displacement per model unit along the axis (dimensionless)
    AxisRange range;
  };
  static constexpr const char* type_name = "shear";

  /// \throw std::invalid_argument if rate is not finite, range.lo > range.hi or direction == axis.
  explicit Shear(const Options& options);
  const Options& options() const { return options_; }

  Vec3 apply(const Vec3& p) const {
    Vec3 r = p;
    r[id_] += options_.rate * options_.range.clamp(p[ia_] - options_.origin[ia_]);
    return r;
  }
  Mat3 jacobian(const Vec3& p) const {
    Mat3 j = Mat3::Identity();
    if (options_.range.contains(p[ia_] - options_.origin[ia_])) j(id_, ia_) = options_.rate;
    return j;
  }
  /// a is unchanged by the shear, so the offset is known and subtracted.
  std::optional<Vec3> inverse(const Vec3& p) const {
    Vec3 r = p;
    r[id_] -= options_.rate * options_.range.clamp(p[ia_] - options_.origin[ia_]);
    return r;
  }
  DomainReport check_domain(ConstPointsView) const { return {}; }
  /// Batch loops (MapWarp calls them): vectorised with run-time dispatch (warps/simd.h) where
  /// the build has Highway and SLEEF, else the per-point formulas above, in parallel. Within
  /// 1e-15 of the bounding box of the per-point results; the same bits for any thread count.
  /// \pre in.rows() == out.rows() (in and out may be the same buffer); jacobians has in.rows().
  void apply(ConstPointsView in, PointsView out) const;
  void apply(ConstPointsViewF in, PointsViewF out) const;
  void jacobian(ConstPointsView in, Mat3* jacobians) const;

 private:
  Options options_;
  int ia_, id_;
};

}  // namespace warpkit
