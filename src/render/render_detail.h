#pragma once
// Internal to the renderer: the checks and camera arithmetic its files share (render.h is the
// public interface). No OpenGL here: camera.cpp builds and is tested without it.

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "warpkit/render/render.h"

namespace warpkit::render::detail {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
constexpr int kMaxSide = 16384;  // OSMESA_MAX_WIDTH / HEIGHT of Mesa's llvmpipe

/// Build messages only on failure in loops: `if (!ok) require(false, "..." + ...)`.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("render: " + message);
}

inline bool finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

/// \throw std::invalid_argument naming the first option out of range.
void validate(const RenderOptions& options);

/// A point the camera must see, with a radius around it (influence regions).
struct FitPoint {
  Vec3 p;
  double radius;
};

/// Checks that every point of `scene` is finite and appends them to `out` unless it is null.
void gather(const Scene& scene, std::vector<FitPoint>* out);

/// The camera that sees every scene of `scenes` together (fit_camera, render_compare).
Camera fit(const std::vector<const Scene*>& scenes, const RenderOptions& options);

double tan_half_fov(const Camera& c);

/// Normalised device depth in [−1, 1] of a point `depth` in front of the eye (glFrustum / glOrtho).
double ndc_depth(const Camera& c, double depth);

}  // namespace warpkit::render::detail
