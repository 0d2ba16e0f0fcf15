#include "warpkit/warps/mask.h"

#include <algorithm>
#include <cmath>

#include "core/number_text.h"
#include "warpkit/core/errors.h"

namespace warpkit {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<mask>", path, message);
}

void check_positive(double v, const char* path) {
  if (!(v > 0) || !std::isfinite(v)) fail(path, "must be > 0, got " + number_text(v));
}

void check_finite(const Vec3& v, const char* path) {
  if (!v.allFinite()) fail(path, "must be finite");
}

/// w = f(x) and ∇w = f'(x)·∇x with the profile's inversion.
void finish(const MaskProfile& profile, double x, const Vec3& grad_x, double& w, Vec3* gradient) {
  w = falloff(profile.falloff, x);
  if (profile.invert) w = 1.0 - w;
  if (gradient) {
    const double df = falloff_derivative(profile.falloff, x);
    *gradient = (profile.invert ? -df : df) * grad_x;
  }
}

}  // namespace

SphereMask::SphereMask(Options options) : options_(std::move(options)) {
  check_finite(options_.center, "center");
  check_positive(options_.radius, "radius");
}

void SphereMask::weights(ConstPointsView in, double* weights, Vec3* gradients) const {
  const Eigen::Index n = in.rows();
  const double r = options_.radius;
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 v = in.row(i).transpose() - options_.center;
    const double d = v.norm();
    // ∂(|v|/r)/∂p = v/(r|v|); at the centre f'(0) = 0, so any direction gives ∇w = 0.
    const Vec3 grad_x = d > 0 ? Vec3(v / (r * d)) : Vec3::Zero();
    finish(options_.profile, d / r, grad_x, weights[i], gradients ? &gradients[i] : nullptr);
  }
}

BoxMask::BoxMask(Options options) : options_(std::move(options)) {
  check_finite(options_.min, "min");
  check_finite(options_.max, "max");
  for (int a = 0; a < 3; ++a)
    if (!(options_.max[a] >= options_.min[a]))
      fail("max", "must be ≥ min in every coordinate, got " + number_text(options_.max[a]) +
                      " < " + number_text(options_.min[a]) + " in " + "xyz"[a]);
  check_positive(options_.margin, "margin");
}

void BoxMask::weights(ConstPointsView in, double* weights, Vec3* gradients) const {
  const Eigen::Index n = in.rows();
  const double m = options_.margin;
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 p = in.row(i).transpose();
    const Vec3 q = p.cwiseMax(options_.min).cwiseMin(options_.max);  // closest point of the box
    const Vec3 v = p - q;
    const double d = v.norm();
    Vec3* g = gradients ? &gradients[i] : nullptr;
    if (d == 0) {  // inside: w = 1 (f(0)), ∇w = 0
      finish(options_.profile, 0.0, Vec3::Zero(), weights[i], g);
      continue;
    }
    finish(options_.profile, d / m, Vec3(v / (m * d)), weights[i], g);
  }
}

GradientMask::GradientMask(Options options) : options_(std::move(options)) {
  check_finite(options_.axis, "axis");
  if (!(std::abs(options_.axis.norm() - 1.0) <= 1e-9))
    fail("axis", "must be a unit vector, got length " + number_text(options_.axis.norm()));
  if (!std::isfinite(options_.range[0]) || !std::isfinite(options_.range[1]))
    fail("range", "must be finite");
  if (options_.range[0] == options_.range[1])
    fail("range", "must be two different numbers, got " + number_text(options_.range[0]) +
                      " twice");
}

void GradientMask::weights(ConstPointsView in, double* weights, Vec3* gradients) const {
  const Eigen::Index n = in.rows();
  const double r0 = options_.range[0], span = options_.range[1] - options_.range[0];
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = (in.row(i).dot(options_.axis.transpose()) - r0) / span;
    const double x = std::clamp(t, 0.0, 1.0);
    // w = f(1 − x); ∂(1 − x)/∂p = −axis/span inside the range, 0 where x is clamped.
    const Vec3 grad = t > 0 && t < 1 ? Vec3(-options_.axis / span) : Vec3::Zero();
    finish(options_.profile, 1.0 - x, grad, weights[i], gradients ? &gradients[i] : nullptr);
  }
}

CurveMask::CurveMask(Options options)
    : options_(std::move(options)), tree_(options_.curve) {
  check_positive(options_.radius, "radius");
}

void CurveMask::weights(ConstPointsView in, double* weights, Vec3* gradients) const {
  const Eigen::Index n = in.rows();
  const double r = options_.radius;
#pragma omp parallel for schedule(dynamic, 256) if (n > 1024)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 p = in.row(i).transpose();
    const std::optional<CurvePoint> c = tree_.closest_point(p, r);
    Vec3* g = gradients ? &gradients[i] : nullptr;
    if (!c) {  // farther than r: x ≥ 1
      finish(options_.profile, 1.0, Vec3::Zero(), weights[i], g);
      continue;
    }
    const Vec3 v = p - c->point;
    const double d = v.norm();
    finish(options_.profile, d / r, d > 0 ? Vec3(v / (r * d)) : Vec3::Zero(), weights[i], g);
  }
}

}  // namespace warpkit
