#pragma once
// Internal to the renderer: the overlay geometry (rig curves, markers, influence regions) built
// as triangles — influence tubes and spheres in model space, curves and dots in screen space with
// exact pixel widths — and drawn over the meshes.

#include <array>
#include <vector>

#include "render/render_detail.h"
#include "warpkit/mesh/triangle_mesh.h"
#include "warpkit/render/render.h"

namespace warpkit::render::detail {

/// A tube of `radius` around a polyline, rings oriented by a parallel-transported frame, plus a
/// sphere at each end (a single point gives just the sphere).
std::vector<TriangleMesh> influence_meshes(const InfluenceRegion& region);

/// Triangles in normalised device coordinates with premultiplied colours, drawn with identity
/// matrices; built from points projected by the camera, so widths are exact in pixels.
class ScreenGeometry {
 public:
  explicit ScreenGeometry(const Camera& camera);

  /// Window position (pixels, y up) and NDC depth of a model point, pulled towards the eye.
  Vec3 window(const Vec3& p) const {
    const Vec3 to_eye = camera_.projection == Projection::perspective
                            ? Vec3((camera_.eye - p).normalized())
                            : Vec3(-camera_.forward());
    const Vec3 q = project(camera_, p + bias_ * to_eye);
    if (std::isnan(q.x())) return q;  // behind the eye
    return Vec3(q.x(), camera_.height - q.y(), ndc_depth(camera_, q.z()));
  }

  void set_colour(const Colour& c, double alpha) {
    colour_ = {static_cast<float>(c.r * alpha), static_cast<float>(c.g * alpha),
               static_cast<float>(c.b * alpha), static_cast<float>(alpha)};
  }

  void disc(const Vec3& w, double radius) {
    if (!finite(w)) return;  // behind the eye of a caller's camera
    const int sides = std::clamp(static_cast<int>(std::ceil(2.0 * radius)), 12, 64);
    for (int k = 0; k < sides; ++k) {
      const double a0 = 2.0 * kPi * k / sides, a1 = 2.0 * kPi * (k + 1) / sides;
      vertex(w.x(), w.y(), w.z());
      vertex(w.x() + radius * std::cos(a0), w.y() + radius * std::sin(a0), w.z());
      vertex(w.x() + radius * std::cos(a1), w.y() + radius * std::sin(a1), w.z());
    }
  }

  void segment(const Vec3& w0, const Vec3& w1, double half_width) {
    if (!finite(w0) || !finite(w1)) return;
    const double dx = w1.x() - w0.x(), dy = w1.y() - w0.y();
    const double length = std::hypot(dx, dy);
    if (!(length > 0.0)) return;  // end-on: the discs at the ends cover it
    const double nx = -dy / length * half_width, ny = dx / length * half_width;
    vertex(w0.x() + nx, w0.y() + ny, w0.z());
    vertex(w0.x() - nx, w0.y() - ny, w0.z());
    vertex(w1.x() - nx, w1.y() - ny, w1.z());
    vertex(w0.x() + nx, w0.y() + ny, w0.z());
    vertex(w1.x() - nx, w1.y() - ny, w1.z());
    vertex(w1.x() + nx, w1.y() + ny, w1.z());
  }

  /// Draws the triangles gathered so far (identity matrices, current GL state) and forgets them.
  void draw_and_clear();

 private:
  void vertex(double x, double y, double z) {
    xyz_.push_back(static_cast<float>(2.0 * x / camera_.width - 1.0));
    xyz_.push_back(static_cast<float>(2.0 * y / camera_.height - 1.0));
    xyz_.push_back(static_cast<float>(z));
    rgba_.insert(rgba_.end(), colour_.begin(), colour_.end());
  }

  const Camera& camera_;
  double bias_ = 0.0;
  std::array<float, 4> colour_{};
  std::vector<float> xyz_, rgba_;
};

/// The polylines and markers, scaled to the supersampled buffer; `alpha` < 1 for the hidden pass.
/// `single_layer`: each item is drawn with the stencil letting every pixel be written once, so
/// the translucent passes do not darken where the item's own pieces overlap (joins, tube ends).
void draw_overlays(const Scene& scene, ScreenGeometry& geometry, double scale, double alpha,
                   bool single_layer);

/// Stencil set-up of one translucent item drawn as a single layer (draw_overlays, influence
/// regions).
void begin_single_layer();
void end_single_layer();

}  // namespace warpkit::render::detail
