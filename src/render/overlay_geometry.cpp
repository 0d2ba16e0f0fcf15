#include "render/overlay_geometry.h"

#include <GL/gl.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "warpkit/mesh/primitives.h"
#include "render/gl_api.h"  // last: the GL names become the loaded pointers

namespace warpkit::render::detail {

namespace {

// Overlays are pulled towards the eye by this fraction of the view height before the depth test,
// so that curves lying on a (tessellated) surface stay visible.
constexpr double kOverlayDepthBias = 0.01;

}  // namespace

std::vector<TriangleMesh> influence_meshes(const InfluenceRegion& region) {
  std::vector<Vec3> c;
  for (Eigen::Index i = 0; i < region.centerline.rows(); ++i) {
    const Vec3 p = region.centerline.row(i).transpose();
    if (c.empty() || (p - c.back()).norm() > 1e-12 * region.radius) c.push_back(p);
  }
  std::vector<TriangleMesh> meshes;
  if (c.empty()) return meshes;
  SphereOptions cap;
  cap.radius = region.radius;
  cap.rings = 16;
  cap.segments = 32;
  cap.center = c.front();
  meshes.push_back(uv_sphere(cap));
  if (c.size() == 1) return meshes;
  cap.center = c.back();
  meshes.push_back(uv_sphere(cap));

  constexpr int kAround = 32;
  const std::size_t n = c.size();
  TriangleMesh tube;
  tube.positions.resize(static_cast<Eigen::Index>(n * kAround), 3);
  tube.normals.resize(static_cast<Eigen::Index>(n * kAround), 3);
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 tangent = (c[std::min(i + 1, n - 1)] - c[i == 0 ? 0 : i - 1]);
    if (tangent.norm() == 0.0) tangent = Vec3::UnitZ();  // unreachable: duplicates were removed
    tangent.normalize();
    // Parallel transport: keep the previous normal, minus its tangent component.
    Vec3 candidate = normal - normal.dot(tangent) * tangent;
    if (candidate.norm() < 1e-6) {
      const Vec3 helper = std::abs(tangent.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      candidate = helper - helper.dot(tangent) * tangent;
    }
    normal = candidate.normalized();
    const Vec3 binormal = tangent.cross(normal);
    for (int j = 0; j < kAround; ++j) {
      const double phi = 2.0 * kPi * j / kAround;
      const Vec3 radial = std::cos(phi) * normal + std::sin(phi) * binormal;
      const auto row = static_cast<Eigen::Index>(i * kAround + j);
      tube.positions.row(row) = (c[i] + region.radius * radial).transpose();
      tube.normals.row(row) = radial.transpose();
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < kAround; ++j) {
      auto at = [&](std::size_t ring, int k) {
        return static_cast<std::uint32_t>(ring * kAround + (k % kAround));
      };
      const std::uint32_t a = at(i, j), b = at(i, j + 1), cc = at(i + 1, j), d = at(i + 1, j + 1);
      tube.triangles.push_back({a, b, d});
      tube.triangles.push_back({a, d, cc});
    }
  }
  meshes.insert(meshes.begin(), std::move(tube));
  return meshes;
}

ScreenGeometry::ScreenGeometry(const Camera& camera) : camera_(camera) {
  const Vec3 view_centre = camera.target - camera.eye;
  const double view_height = camera.projection == Projection::perspective
                                 ? 2.0 * tan_half_fov(camera) * view_centre.norm()
                                 : 2.0 * camera.half_height;
  bias_ = kOverlayDepthBias * view_height;
}

void ScreenGeometry::draw_and_clear() {
  if (!xyz_.empty()) {
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, xyz_.data());
    glColorPointer(4, GL_FLOAT, 0, rgba_.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xyz_.size() / 3));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
  }
  xyz_.clear();
  rgba_.clear();
}

void begin_single_layer() {
  glClear(GL_STENCIL_BUFFER_BIT);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
}

void end_single_layer() { glDisable(GL_STENCIL_TEST); }

void draw_overlays(const Scene& scene, ScreenGeometry& geometry, double scale, double alpha,
                   bool single_layer) {
  for (const Polyline& line : scene.polylines) {
    require(std::isfinite(line.width) && line.width >= 0.0, "polyline width must be ≥ 0");
    const double half_width = 0.5 * line.width * scale;
    geometry.set_colour(line.colour, alpha);
    std::vector<Vec3> w;
    for (Eigen::Index i = 0; i < line.points.rows(); ++i)
      w.push_back(geometry.window(line.points.row(i).transpose()));
    for (std::size_t i = 0; i < w.size(); ++i) {
      geometry.disc(w[i], half_width);
      if (i + 1 < w.size()) geometry.segment(w[i], w[i + 1], half_width);
    }
    if (single_layer) begin_single_layer();
    geometry.draw_and_clear();
    if (single_layer) end_single_layer();
  }
  for (const PointMarkers& markers : scene.points) {
    require(std::isfinite(markers.diameter) && markers.diameter >= 0.0,
            "marker diameter must be ≥ 0");
    const double radius = 0.5 * markers.diameter * scale;
    const Colour rim{0.55 * markers.colour.r, 0.55 * markers.colour.g, 0.55 * markers.colour.b};
    for (int layer = 0; layer < (single_layer ? 1 : 2); ++layer) {
      geometry.set_colour(layer == 0 && !single_layer ? rim : markers.colour, alpha);
      const double r = layer == 0 ? radius : std::max(0.0, radius - 1.5 * scale);
      for (Eigen::Index i = 0; i < markers.points.rows(); ++i)
        geometry.disc(geometry.window(markers.points.row(i).transpose()), r);
      if (single_layer) begin_single_layer();
      geometry.draw_and_clear();
      if (single_layer) end_single_layer();
    }
  }
}

}  // namespace warpkit::render::detail
