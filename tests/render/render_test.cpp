#include "warpkit/render/render.h"

#include <fenv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "warpkit/mesh/primitives.h"

// Mesa's OSMesa keeps a small framebuffer record per context in a list it never frees (and a few
// bytes more): not ours to fix. LeakSanitizer (the asan preset) reads suppressions from here.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace warpkit::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The silhouette of a 48×96 UV sphere is an inscribed polygon (−0.07 % of the disc) and the
// coverage of each edge pixel is quantised to 1/9 by 3×3 supersampling: 1 % is ample and still
// catches a wrong camera distance, field of view or aspect (measured: 0.1-0.2 %).
constexpr double kAreaTolerance = 0.01;
// One 8-bit level: the composite rounds once.
constexpr int kColourTolerance = 1;

TriangleMesh sphere(double radius = 1.0, const Vec3& center = Vec3::Zero()) {
  SphereOptions o;
  o.radius = radius;
  o.center = center;
  o.rings = 48;
  o.segments = 96;
  return uv_sphere(o);
}

Scene sphere_scene(double radius = 1.0) {
  Scene scene;
  scene.meshes.push_back({sphere(radius)});
  return scene;
}

RenderOptions small(View view = View::front) {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.view = view;
  return o;
}

double coverage(const Image& image, int x0, int x1) {
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = x0; x < x1; ++x) sum += image.pixel(x, y)[3] / 255.0;
  return sum;
}

void expect_colour(const Image& image, int x, int y, double r, double g, double b,
                   const std::string& what) {
  const std::uint8_t* p = image.pixel(x, y);
  const int expected[3] = {int(std::lround(255 * r)), int(std::lround(255 * g)),
                           int(std::lround(255 * b))};
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(int(p[k]), expected[k], kColourTolerance)
        << what << " at (" << x << ", " << y << ") channel " << k;
}

TEST(RenderTest, sphere_silhouette_matches_projected_disc_perspective) {
  const double radius = 1.3;
  const Scene scene = sphere_scene(radius);
  RenderOptions options = small();
  options.transparent_background = true;
  const Camera camera = fit_camera(scene, options);
  // A sphere at distance d seen by a pinhole projects to a disc of angular radius asin(R/d),
  // i.e. of radius f·R/√(d² − R²) on the image, f = (H/2)/tan(fov/2) pixels.
  const double d = (camera.eye - Vec3::Zero()).norm();
  const double f = 0.5 * options.height / std::tan(0.5 * options.field_of_view * kPi / 180.0);
  const double rho = f * radius / std::sqrt(d * d - radius * radius);
  const double expected = kPi * rho * rho;
  const Image image = render(scene, options);
  ASSERT_EQ(image.width, options.width);
  ASSERT_EQ(image.height, options.height);
  EXPECT_NEAR(coverage(image, 0, image.width), expected, kAreaTolerance * expected)
      << "disc radius " << rho << " px";
  EXPECT_GT(rho, 0.35 * options.height) << "the fit should fill most of the height";
}

TEST(RenderTest, sphere_silhouette_matches_projected_disc_orthographic) {
  const double radius = 0.02;  // scale does not matter
  const Scene scene = sphere_scene(radius);
  RenderOptions options = small(View::iso);
  options.projection = Projection::orthographic;
  options.transparent_background = true;
  const Camera camera = fit_camera(scene, options);
  const double rho = radius / camera.half_height * 0.5 * options.height;
  const double expected = kPi * rho * rho;
  EXPECT_NEAR(coverage(render(scene, options), 0, options.width), expected,
              kAreaTolerance * expected);
}

TEST(RenderTest, background_gradient_at_the_corners) {
  RenderOptions options = small(View::iso);
  options.background_top = {0.9, 0.8, 0.7};
  options.background_bottom = {0.2, 0.4, 0.6};
  const Image image = render(sphere_scene(), options);
  for (int x : {0, image.width - 1}) {
    expect_colour(image, x, 0, 0.9, 0.8, 0.7, "top corner");
    expect_colour(image, x, image.height - 1, 0.2, 0.4, 0.6, "bottom corner");
    EXPECT_EQ(image.pixel(x, 0)[3], 255);
  }
  options.transparent_background = true;
  const Image clear = render(sphere_scene(), options);
  EXPECT_EQ(clear.pixel(0, 0)[3], 0);
  EXPECT_EQ(clear.pixel(clear.width / 2, clear.height / 2)[3], 255);
  // The object is in the middle, and not in background colours.
  const std::uint8_t* centre = image.pixel(image.width / 2, image.height / 2);
  EXPECT_GT(std::abs(int(centre[0]) - int(centre[2])) + std::abs(int(centre[1]) - 153), 10);
}

TEST(RenderTest, overlay_colour_where_the_polyline_projects) {
  Scene scene = sphere_scene();
  // A half circle in front of the sphere (z = 1.2 > radius), seen from the front.
  PointMatrix arc(9, 3);
  for (int i = 0; i < 9; ++i) {
    const double a = kPi * i / 8;
    arc.row(i) << 0.9 * std::cos(a), 0.9 * std::sin(a) - 0.3, 1.2;
  }
  Polyline line;
  line.points = arc;
  line.colour = {0.0, 0.8, 0.2};
  line.width = 4.0;
  scene.polylines.push_back(line);
  const RenderOptions options = small();
  const Camera camera = fit_camera(scene, options);
  const Image image = render(scene, camera, options);
  for (int i = 0; i + 1 < arc.rows(); ++i) {
    for (double t : {0.0, 0.5}) {
      const Vec3 p = (1 - t) * arc.row(i).transpose() + t * arc.row(i + 1).transpose();
      const Vec3 q = project(camera, p);
      expect_colour(image, int(q.x()), int(q.y()), 0.0, 0.8, 0.2,
                    "polyline point " + std::to_string(i) + "+" + std::to_string(t));
    }
  }
}

TEST(RenderTest, hidden_overlay_is_faint_visible_overlay_is_full) {
  Scene scene = sphere_scene();
  Polyline behind;  // a segment behind the sphere, crossing its centre as seen from the front
  behind.points.resize(2, 3);
  behind.points << -0.5, 0.0, -1.5, 0.5, 0.0, -1.5;
  behind.colour = {0.0, 0.0, 1.0};
  behind.width = 5.0;
  scene.polylines.push_back(behind);
  RenderOptions options = small();
  const Camera camera = fit_camera(scene, options);
  const Vec3 q = project(camera, Vec3(0.0, 0.0, -1.5));
  const int x = int(q.x()), y = int(q.y());

  options.show_hidden_overlays = false;
  const Image hidden = render(scene, camera, options);
  Scene bare = scene;
  bare.polylines.clear();
  const Image reference = render(bare, camera, options);
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(hidden.pixel(x, y)[k], reference.pixel(x, y)[k]) << "channel " << k;

  options.show_hidden_overlays = true;
  const Image faint = render(scene, camera, options);
  // 28 % blue over the sphere: bluer than the sphere, far from pure blue.
  EXPECT_GT(int(faint.pixel(x, y)[2]) - int(faint.pixel(x, y)[0]),
            int(reference.pixel(x, y)[2]) - int(reference.pixel(x, y)[0]) + 10);
  EXPECT_GT(faint.pixel(x, y)[0], 40);
}

TEST(RenderTest, same_input_same_pixels) {
  Scene scene = sphere_scene();
  PointMatrix curve(5, 3);
  curve << -1, 0, 1, -0.5, 0.5, 1.1, 0, 0.7, 1.2, 0.5, 0.5, 1.1, 1, 0, 1;
  scene.polylines.push_back(reference_curve(curve));
  scene.polylines.push_back(deformed_curve(curve * 1.1));
  scene.points.push_back(deformed_points(curve.topRows(2)));
  InfluenceRegion region;
  region.centerline = curve;
  region.radius = 0.3;
  scene.influences.push_back(region);
  RenderOptions options = small(View::iso);
  options.wire_frame = true;
  const Image a = render(scene, options), b = render(scene, options);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  for (std::size_t i = 0; i < a.rgba.size(); ++i) ASSERT_EQ(a.rgba[i], b.rgba[i]) << "byte " << i;
}

TEST(RenderTest, compare_doubles_the_width_with_one_camera) {
  const Scene left = sphere_scene();
  Scene right;
  right.meshes.push_back({sphere(1.0, Vec3(2.5, 0.0, 0.0))});
  RenderOptions options = small();
  options.transparent_background = true;
  const Image image = render_compare(left, right, options);
  ASSERT_EQ(image.width, 2 * options.width);
  ASSERT_EQ(image.height, options.height);
  const double half = options.width;
  EXPECT_GT(coverage(image, 0, options.width), 0.05 * half * options.height)
      << "left half is empty";
  EXPECT_GT(coverage(image, options.width, 2 * options.width), 0.05 * half * options.height)
      << "right half empty";
  // Same camera: the right sphere sits 2.5 units right of the left one, so its disc is centred
  // right of the left disc's centre (each measured in its own half).
  auto centroid_x = [&](int x0) {
    double sum = 0.0, weight = 0.0;
    for (int y = 0; y < image.height; ++y)
      for (int x = x0; x < x0 + options.width; ++x) {
        sum += (x - x0) * image.pixel(x, y)[3];
        weight += image.pixel(x, y)[3];
      }
    return sum / weight;
  };
  EXPECT_GT(centroid_x(options.width) - centroid_x(0), 0.25 * options.width);

  const Image same = render_compare(left, left, options);
  for (int y = 0; y < same.height; ++y)
    for (int x = 0; x < options.width; ++x)
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(same.pixel(x, y)[k], same.pixel(x + options.width, y)[k])
            << "pixel (" << x << ", " << y << ")";
}

TEST(RenderTest, fitted_camera_frames_every_point_within_the_margins) {
  BoxGridOptions box;
  box.size = Vec3(0.5, 1.0, 3.0);
  box.center = Vec3(10.0, -4.0, 2.0);
  Scene scene;
  scene.meshes.push_back({box_grid(box)});
  constexpr double kFitTolerance = 1e-9;  // the fit is closed form: rounding only
  for (Projection projection : {Projection::perspective, Projection::orthographic}) {
    for (View view : {View::iso, View::front, View::side, View::top, View::orbit}) {
      RenderOptions options = small(view);
      options.projection = projection;
      options.azimuth = -130.0;
      options.elevation = 20.0;
      const Camera camera = fit_camera(scene, options);
      double widest = 0.0;  // largest |offset from the centre| / usable half size, over both axes
      const auto& p = scene.meshes[0].mesh.positions;
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        const Vec3 q = project(camera, p.row(i).transpose());
        const double u = std::abs(q.x() - 0.5 * options.width) /
                         (0.5 * options.width * (1 - 2 * options.margin));
        const double v = std::abs(q.y() - 0.5 * options.height) /
                         (0.5 * options.height * (1 - 2 * options.margin));
        EXPECT_LE(u, 1.0 + kFitTolerance) << "vertex " << i << " view " << int(view);
        EXPECT_LE(v, 1.0 + kFitTolerance) << "vertex " << i << " view " << int(view);
        EXPECT_GT(q.z(), camera.near) << "vertex " << i;
        EXPECT_LT(q.z(), camera.far) << "vertex " << i;
        widest = std::max({widest, u, v});
      }
      if (projection == Projection::orthographic)
        EXPECT_NEAR(widest, 1.0, kFitTolerance) << "view " << int(view);
      else
        EXPECT_GT(widest, 0.9) << "view " << int(view);  // recentring leaves a little slack
    }
  }
}

TEST(RenderTest, picture_unchanged_when_the_scene_is_scaled) {
  // Float rounding in GL may move a few silhouette samples (measured here: none); nothing else
  // may change.
  constexpr int kLevelTolerance = 2;
  constexpr double kChangedShare = 0.002;
  auto scene_at = [](double scale) {
    Scene scene;
    scene.meshes.push_back({sphere(scale, Vec3(3.0, -1.0, 2.0) * scale)});
    PointMatrix curve(3, 3);
    curve << 2.0, -1.0, 3.2, 3.0, 0.0, 3.3, 4.0, -1.0, 3.2;
    scene.polylines.push_back(deformed_curve(curve * scale));
    return scene;
  };
  const RenderOptions options = small(View::iso);
  const Image unit = render(scene_at(1.0), options);
  for (double scale : {1e-6, 1e6}) {
    const Image scaled = render(scene_at(scale), options);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < unit.rgba.size(); ++i) {
      const int difference = std::abs(int(unit.rgba[i]) - int(scaled.rgba[i]));
      if (difference > kLevelTolerance) ++changed;
    }
    EXPECT_LE(changed, kChangedShare * unit.rgba.size()) << "scale " << scale;
  }
}

TEST(RenderTest, views_follow_the_documented_axes) {
  Scene scene = sphere_scene();
  auto offset = [&](View view, Axis up, const Vec3& direction) {
    RenderOptions options = small(view);
    options.up = up;
    const Camera camera = fit_camera(scene, options);
    const Vec3 c = project(camera, Vec3::Zero()), q = project(camera, 0.5 * direction);
    return Vec2(q.x() - c.x(), q.y() - c.y());  // image y grows downwards
  };
  EXPECT_GT(offset(View::front, Axis::y, Vec3::UnitX()).x(), 10.0);   // +x right
  EXPECT_LT(offset(View::front, Axis::y, Vec3::UnitY()).y(), -10.0);  // +y up
  EXPECT_LT(offset(View::side, Axis::y, Vec3::UnitZ()).x(), -10.0);   // from +x: +z to the left
  EXPECT_GT(offset(View::top, Axis::y, Vec3::UnitZ()).y(), 10.0);  // from +y: front at the bottom
  EXPECT_LT(offset(View::front, Axis::z, Vec3::UnitZ()).y(), -10.0);  // z-up: +z up
  EXPECT_GT(offset(View::front, Axis::z, Vec3::UnitX()).x(), 10.0);   // z-up: +x right
}

TEST(RenderTest, missing_normals_are_computed) {
  // The angle-weighted normals of a fine UV sphere are within ~1e-3 of the exact ones the
  // primitive stores: shading may move by a level or two, not more.
  constexpr int kLevelTolerance = 2;
  Scene with = sphere_scene();
  Scene without = with;
  without.meshes[0].mesh.normals.resize(0, 3);
  const RenderOptions options = small(View::iso);
  const Image a = render(with, options), b = render(without, options);
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    ASSERT_LE(std::abs(int(a.rgba[i]) - int(b.rgba[i])), kLevelTolerance) << "byte " << i;
  Scene wrong = with;
  wrong.meshes[0].mesh.normals.conservativeResize(5, 3);
  EXPECT_THROW(render(wrong, options), std::invalid_argument);
}

TEST(RenderTest, wire_frame_darkens_the_edges_only_on_the_object) {
  const Scene scene = sphere_scene();
  RenderOptions options = small();
  const Image plain = render(scene, options);
  options.wire_frame = true;
  const Image wired = render(scene, options);
  std::size_t darker = 0;
  for (int y = 0; y < plain.height; ++y) {
    for (int x = 0; x < plain.width; ++x) {
      const int before = plain.pixel(x, y)[1], after = wired.pixel(x, y)[1];
      EXPECT_LE(after, before + 1) << "pixel (" << x << ", " << y << ") got lighter";
      if (after + 8 < before) ++darker;
    }
  }
  EXPECT_GT(darker, std::size_t(500)) << "a 48×96 sphere has many edges in view";
  for (int x : {0, plain.width - 1})
    for (int y : {0, plain.height - 1})
      EXPECT_EQ(plain.pixel(x, y)[1], wired.pixel(x, y)[1]) << "corner (" << x << ", " << y << ")";
}

TEST(RenderTest, crease_angle_shades_a_box_face_flat) {
  BoxGridOptions box;
  box.size = Vec3(2.0, 2.0, 2.0);
  box.cells_x = box.cells_y = box.cells_z = 4;
  Scene scene;
  scene.meshes.push_back({box_grid(box)});
  RenderOptions options = small();
  options.projection = Projection::orthographic;  // one view direction: a flat face has one colour
  auto spread = [&](const Image& image) {  // channel range over the front face's inner pixels
    int lo = 255, hi = 0;
    const Camera camera = fit_camera(scene, options);
    const Vec3 a = project(camera, Vec3(-0.95, 0.95, 1.0)),
               b = project(camera, Vec3(0.95, -0.95, 1.0));
    for (int y = int(a.y()) + 1; y < int(b.y()); ++y)
      for (int x = int(a.x()) + 1; x < int(b.x()); ++x)
        lo = std::min<int>(lo, image.pixel(x, y)[0]), hi = std::max<int>(hi, image.pixel(x, y)[0]);
    return hi - lo;
  };
  const int smooth = spread(render(scene, options));
  scene.meshes[0].crease_angle = 45.0;
  const int creased = spread(render(scene, options));
  EXPECT_LE(creased, kColourTolerance);
  EXPECT_GT(smooth, 5) << "the averaged edge normals should shade the face's border cells";
}

TEST(RenderTest, progress_rises_to_one) {
  std::vector<double> fractions;
  const Progress progress = [&](double fraction, const char* stage) {
    EXPECT_STREQ(stage, "rendering");
    fractions.push_back(fraction);
  };
  RenderOptions options = small();
  options.wire_frame = true;
  (void)render_compare(sphere_scene(), sphere_scene(), options, progress);
  ASSERT_GE(fractions.size(), 4u);
  EXPECT_EQ(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
  bool halfway = false;
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    if (i > 0) EXPECT_GE(fractions[i], fractions[i - 1]) << "report " << i;
    halfway = halfway || fractions[i] == 0.5;
  }
  EXPECT_TRUE(halfway) << "the left picture is the first half";
}

TEST(RenderTest, renderer_is_available_here) { EXPECT_NO_THROW(check_renderer()); }

TEST(RenderTest, floating_point_traps_survive_rendering) {
#if defined(__GLIBC__) && !defined(WARPKIT_NO_FP_TRAPS)
  const int before = fegetexcept();
  (void)render(sphere_scene(), small());
  EXPECT_EQ(fegetexcept(), before);
#endif
}

TEST(RenderTest, docs_example_writes_a_png) {
  const std::string path = ::testing::TempDir() + "warpkit_render_docs_example.png";
  {
    // docs/rendering.md, verbatim but for the file name.
    using namespace warpkit;
    PointMatrix rest(3, 3);  // a rig curve, N×3
    rest << -1.0, 0.0, 1.1, 0.0, 0.5, 1.1, 1.0, 0.0, 1.1;
    PointMatrix moved = rest;
    moved(1, 2) += 0.5;
    render::Scene scene;
    scene.meshes.push_back({uv_sphere({})});                   // colour palette::object
    scene.polylines.push_back(render::reference_curve(rest));  // thin grey
    scene.polylines.push_back(render::deformed_curve(moved));  // orange
    render::RenderOptions options;                             // 800×600, iso, antialiased
    render::write_png(render::render(scene, options), path);
  }
  const Image image = read_png(path);
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 600);
  std::remove(path.c_str());
}

TEST(RenderTest, view_and_size_texts_parse) {
  RenderOptions options;
  parse_view("top", options);
  EXPECT_EQ(options.view, View::top);
  parse_view("30,-15.5", options);
  EXPECT_EQ(options.view, View::orbit);
  EXPECT_EQ(options.azimuth, 30.0);
  EXPECT_EQ(options.elevation, -15.5);
  parse_size("1024x768", options);
  EXPECT_EQ(options.width, 1024);
  EXPECT_EQ(options.height, 768);
  for (const char* bad : {"", "isometric", "30", "30;4", "30,4,5", "a,b", "30,nan"})
    EXPECT_THROW(parse_view(bad, options), std::invalid_argument) << bad;
  for (const char* bad : {"", "800", "800x", "0x10", "10x-5", "800x600x2", "20000x10", "8.5x6"})
    EXPECT_THROW(parse_size(bad, options), std::invalid_argument) << bad;
  EXPECT_EQ(options.width, 1024) << "a failed parse leaves the options as they were";
}

TEST(RenderTest, points_behind_a_given_camera_are_left_out) {
  Scene scene = sphere_scene();
  const RenderOptions options = small();
  const Camera camera = fit_camera(scene, options);
  scene.polylines.push_back(
      deformed_curve(PointMatrix(camera.eye.transpose() - 5.0 * camera.forward().transpose())));
  Scene bare = sphere_scene();
  EXPECT_EQ(render(scene, camera, options).rgba, render(bare, camera, options).rgba);
}

TEST(RenderTest, bad_scenes_and_options_are_rejected) {
  EXPECT_THROW(render(Scene{}, small()), std::invalid_argument);
  Scene broken = sphere_scene();
  broken.meshes[0].mesh.triangles.push_back({0, 1, 999999});
  EXPECT_THROW(render(broken, small()), std::invalid_argument);
  Scene nan = sphere_scene();
  nan.meshes[0].mesh.positions(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(render(nan, small()), std::invalid_argument);
  RenderOptions options = small();
  options.width = 0;
  EXPECT_THROW(render(sphere_scene(), options), std::invalid_argument);
  options = small();
  options.supersampling = 9;
  EXPECT_THROW(render(sphere_scene(), options), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit::render
