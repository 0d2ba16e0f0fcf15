// fit_camera and project: pure arithmetic (src/render/camera.cpp has no OpenGL), tested without
// making a GL context.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "warpkit/mesh/primitives.h"
#include "warpkit/render/render.h"

namespace warpkit::render {
namespace {

// The fit is closed form: rounding only, relative to the image size.
constexpr double kFitTolerance = 1e-9;

RenderOptions options_for(View view, Projection projection) {
  RenderOptions o;
  o.width = 300;
  o.height = 200;
  o.view = view;
  o.projection = projection;
  o.azimuth = 70.0;
  o.elevation = -25.0;
  return o;
}

/// |offset from the image centre| / usable half size (1 at the margin), over both image axes.
double reach(const Camera& camera, const RenderOptions& o, const Vec3& point) {
  const Vec3 q = project(camera, point);
  const double u = std::abs(q.x() - 0.5 * o.width) / (0.5 * o.width * (1 - 2 * o.margin));
  const double v = std::abs(q.y() - 0.5 * o.height) / (0.5 * o.height * (1 - 2 * o.margin));
  return std::max(u, v);
}

TEST(CameraTest, fitted_view_contains_the_bounding_box_within_the_margins) {
  BoxGridOptions box;
  box.size = Vec3(4.0, 0.5, 1.5);
  box.center = Vec3(-3.0, 7.0, 0.25);
  Scene scene;
  scene.meshes.push_back({box_grid(box)});
  for (Projection projection : {Projection::perspective, Projection::orthographic})
    for (View view : {View::iso, View::front, View::side, View::top, View::orbit}) {
      const RenderOptions o = options_for(view, projection);
      const Camera camera = fit_camera(scene, o);
      double widest = 0.0;
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
        const Vec3 p = box.center + 0.5 * box.size.cwiseProduct(sign);
        const double r = reach(camera, o, p);
        EXPECT_LE(r, 1.0 + kFitTolerance) << "corner " << corner << " view " << int(view);
        const double depth = project(camera, p).z();
        EXPECT_GT(depth, camera.near) << "corner " << corner << " view " << int(view);
        EXPECT_LT(depth, camera.far) << "corner " << corner << " view " << int(view);
        widest = std::max(widest, r);
      }
      // Tight: some corner touches the margin (orthographic exactly; perspective recentres on
      // the projected extent of the nearest points, leaving a little slack).
      if (projection == Projection::orthographic)
        EXPECT_NEAR(widest, 1.0, kFitTolerance) << "view " << int(view);
      else
        EXPECT_GT(widest, 0.85) << "view " << int(view);
      // The image axes are orthonormal and the eye looks at the target.
      EXPECT_NEAR(camera.right.norm(), 1.0, kFitTolerance);
      EXPECT_NEAR(camera.up.norm(), 1.0, kFitTolerance);
      EXPECT_NEAR(camera.right.dot(camera.up), 0.0, kFitTolerance);
      const Vec3 centre = project(camera, camera.target);
      EXPECT_NEAR(centre.x(), 0.5 * o.width, kFitTolerance * o.width);
      EXPECT_NEAR(centre.y(), 0.5 * o.height, kFitTolerance * o.height);
    }
}

TEST(CameraTest, influence_radius_and_overlay_points_are_framed_too) {
  Scene scene;
  PointMatrix centre(1, 3);
  centre << 1.0, 2.0, 3.0;
  InfluenceRegion region;
  region.centerline = centre;
  region.radius = 2.0;
  scene.influences.push_back(region);
  PointMatrix far_point(1, 3);
  far_point << 9.0, 2.0, 3.0;
  scene.points.push_back(deformed_points(far_point));
  for (Projection projection : {Projection::perspective, Projection::orthographic}) {
    const RenderOptions o = options_for(View::front, projection);
    const Camera camera = fit_camera(scene, o);
    EXPECT_LE(reach(camera, o, far_point.row(0).transpose()), 1.0 + kFitTolerance);
    // The sphere of influence seen from the front: its left and top extremes.
    const Vec3 c = centre.row(0).transpose();
    EXPECT_LE(reach(camera, o, c - region.radius * camera.right), 1.0 + kFitTolerance);
    EXPECT_LE(reach(camera, o, c + region.radius * camera.up), 1.0 + kFitTolerance);
  }
}

TEST(CameraTest, fit_is_unchanged_in_pixels_when_the_scene_is_scaled_and_moved) {
  const auto scene_at = [](double scale, const Vec3& shift) {
    BoxGridOptions box;
    box.size = scale * Vec3(1.0, 2.0, 3.0);
    box.center = shift;
    Scene scene;
    scene.meshes.push_back({box_grid(box)});
    return scene;
  };
  const RenderOptions o = options_for(View::iso, Projection::perspective);
  const Vec3 probe(0.3, -0.7, 1.1);
  const Camera unit = fit_camera(scene_at(1.0, Vec3::Zero()), o);
  const Vec3 expected = project(unit, probe);
  for (double scale : {1e-6, 1e6}) {
    const Vec3 shift(5 * scale, -2 * scale, 0);
    const Camera camera = fit_camera(scene_at(scale, shift), o);
    const Vec3 q = project(camera, scale * probe + shift);
    EXPECT_NEAR(q.x(), expected.x(), 1e-6 * o.width) << "scale " << scale;
    EXPECT_NEAR(q.y(), expected.y(), 1e-6 * o.height) << "scale " << scale;
  }
}

TEST(CameraTest, a_single_point_is_framed_as_a_unit_cube) {
  Scene scene;
  PointMatrix point(1, 3);
  point << 4.0, 5.0, 6.0;
  scene.points.push_back(deformed_points(point));
  const RenderOptions o = options_for(View::front, Projection::orthographic);
  const Camera camera = fit_camera(scene, o);
  EXPECT_NEAR((camera.target - point.row(0).transpose()).norm(), 0.0, kFitTolerance);
  // Half a unit above and below the point fills the usable height.
  EXPECT_NEAR(camera.half_height, 0.5 / (1 - 2 * o.margin), kFitTolerance);
}

TEST(CameraTest, points_behind_a_perspective_eye_project_to_nan) {
  Camera camera;
  camera.eye = Vec3(0, 0, 5);
  camera.target = Vec3::Zero();
  camera.right = Vec3::UnitX();
  camera.up = Vec3::UnitY();
  camera.width = camera.height = 100;
  const Vec3 behind = project(camera, Vec3(0, 0, 6));
  EXPECT_TRUE(std::isnan(behind.x()) && std::isnan(behind.y()));
  EXPECT_EQ(behind.z(), -1.0);
  const Vec3 centre = project(camera, Vec3::Zero());
  EXPECT_EQ(centre, Vec3(50, 50, 5));
}

TEST(CameraTest, nothing_to_frame_is_an_error) {
  EXPECT_THROW(fit_camera(Scene{}, RenderOptions{}), std::invalid_argument);
  Scene empty_mesh;
  empty_mesh.meshes.emplace_back();
  EXPECT_THROW(fit_camera(empty_mesh, RenderOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit::render
