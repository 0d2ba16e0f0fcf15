#pragma once
/// \file mask.h
/// Procedural masks for weighted stages (core/weight.h; issue 14 §2): w: R³ → [0, 1] with its
/// exact gradient. Each has a falloff f (core/falloff.h, default smooth) and `invert`
/// (w → 1 − w, ∇w → −∇w):
///  - sphere:   w = f(|p − c| / r)
///  - box:      w = 1 inside [min, max], w = f(d / margin) outside, d the distance to the box
///  - gradient: x = clamp((p·a − r₀) / (r₁ − r₀), 0, 1), w = f(1 − x): 0 at r₀ rising to 1 at r₁
///  - curve:    w = f(d / r), d = |p − C(u*)| through the exact closest point (curves/closest_point.h)
/// Every falloff has f(0) = 1, f(1) = 0 and f'(0) = f'(1) = 0, so every mask is C¹: the box's
/// border, the gradient's two ends and the sphere's and curve's radius are smooth joins.
/// Gradients: sphere f'(x)(p − c)/(r|p − c|); box f'(d/m)(p − q)/(m d), q the box's closest
/// point; gradient −f'(1 − x)·a/(r₁ − r₀) inside the range; curve f'(d/r)(p − C(u*))/(r d),
/// the gradient of the distance to a set where its closest point is unique.

#include <array>
#include <optional>

#include "warpkit/core/falloff.h"
#include "warpkit/core/weight.h"
#include "warpkit/curves/closest_point.h"
#include "warpkit/curves/curve.h"

namespace warpkit {

/// What every mask has besides its shape.
struct MaskProfile {
  Falloff falloff = Falloff::smooth;  ///< rig field `falloff`
  bool invert = false;                ///< rig field `invert`: w → 1 − w
};

/// w = f(|p − center| / radius).
class SphereMask final : public Mask {
 public:
  struct Options {
    Vec3 center = Vec3::Zero();  ///< model units
    double radius = 1.0;         ///< > 0, model units
    MaskProfile profile;
  };
  /// \throw InputError (file "<mask>", path "radius") for a radius ≤ 0 or non-finite values.
  explicit SphereMask(Options options);
  const Options& options() const { return options_; }
  std::string type() const override { return "sphere"; }
  void weights(ConstPointsView in, double* weights, Vec3* gradients) const override;

 private:
  Options options_;
};

/// w = 1 inside the box [min, max], f(d / margin) outside, d the distance to the box.
class BoxMask final : public Mask {
 public:
  struct Options {
    Vec3 min = -Vec3::Ones();  ///< model units
    Vec3 max = Vec3::Ones();   ///< ≥ min per coordinate, model units
    double margin = 1.0;       ///< width of the falloff outside the box, > 0, model units
    MaskProfile profile;
  };
  /// \throw InputError (file "<mask>", path "max" or "margin").
  explicit BoxMask(Options options);
  const Options& options() const { return options_; }
  std::string type() const override { return "box"; }
  void weights(ConstPointsView in, double* weights, Vec3* gradients) const override;

 private:
  Options options_;
};

/// x = clamp((p·axis − range[0]) / (range[1] − range[0]), 0, 1), w = f(1 − x).
class GradientMask final : public Mask {
 public:
  struct Options {
    Vec3 axis = Vec3::UnitZ();                ///< unit vector (|axis| = 1 within 1e-9)
    std::array<double, 2> range = {0.0, 1.0};  ///< model units along axis, range[0] ≠ range[1]
    MaskProfile profile;
  };
  /// \throw InputError (file "<mask>", path "axis" or "range").
  explicit GradientMask(Options options);
  const Options& options() const { return options_; }
  std::string type() const override { return "gradient"; }
  void weights(ConstPointsView in, double* weights, Vec3* gradients) const override;

 private:
  Options options_;
};

/// w = f(d / radius), d the distance to the curve (exact closest point).
class CurveMask final : public Mask {
 public:
  struct Options {
    Curve curve = Curve::polyline({Vec3::Zero(), Vec3::UnitZ()});
    double radius = 1.0;  ///< > 0, model units
    MaskProfile profile;
  };
  /// \throw InputError (file "<mask>", path "radius").
  explicit CurveMask(Options options);
  const Options& options() const { return options_; }
  std::string type() const override { return "curve"; }
  void weights(ConstPointsView in, double* weights, Vec3* gradients) const override;

 private:
  Options options_;
  CurveTree tree_;
};

}  // namespace warpkit
