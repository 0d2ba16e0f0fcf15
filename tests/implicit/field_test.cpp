#include "warpkit/implicit/field.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "implicit/test_warps.h"
#include "warpkit/core/errors.h"

namespace warpkit::implicit {
namespace {

// Closed forms are evaluated with a different formula than the library's: rounding only.
constexpr double closed_form_tolerance = 1e-12;
// Central differences with step 1e-6 on unit-scale fields: truncation O(h²·f''') ≈ 1e-12 and
// cancellation O(eps/h) ≈ 1e-10, amplified near creases; 1e-6 leaves a wide margin.
constexpr double gradient_tolerance = 1e-6;
constexpr double difference_step = 1e-6;

std::vector<Vec3> random_points(int count, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

// Batch evaluation of `points` (also checks the batch and single-point paths agree).
std::vector<double> batch_values(const Field& f, const std::vector<Vec3>& points) {
  PointMatrix m(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  std::vector<double> v(points.size());
  f.values(ConstPointsView(m.data(), m.rows(), 3), v.data());
  return v;
}

// ∇f against central differences of values() at every point; `skip` excludes points on creases.
void expect_gradient_matches_differences(const Field& f, const std::vector<Vec3>& points) {
  PointMatrix m(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  std::vector<double> v(points.size());
  PointMatrix g(m.rows(), 3);
  f.gradients(ConstPointsView(m.data(), m.rows(), 3), v.data(), PointsView(g.data(), g.rows(), 3));
  const std::vector<double> v_only = batch_values(f, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(v[i], v_only[i], closed_form_tolerance) << f.type() << " point " << i;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = difference_step;
      const double fd = (f.value(points[i] + e) - f.value(points[i] - e)) / (2 * difference_step);
      EXPECT_NEAR(g(static_cast<Eigen::Index>(i), a), fd, gradient_tolerance)
          << f.type() << " point " << i << " axis " << a;
    }
  }
}

// For an exact signed distance, p − f(p)∇f(p) is the closest surface point: f vanishes there
// and |∇f| = 1.
void expect_exact_distance_projection(const Field& f, const std::vector<Vec3>& points, double tolerance) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 g = f.gradient(points[i]);
    EXPECT_NEAR(g.norm(), 1.0, 1e-12) << f.type() << " point " << i;
    const Vec3 foot = points[i] - f.value(points[i]) * g;
    EXPECT_NEAR(f.value(foot), 0.0, tolerance) << f.type() << " point " << i;
  }
}

TEST(FieldTest, sphere_matches_closed_form) {
  const Vec3 c(0.5, -1, 2);
  const Sphere s(c, 1.5);
  const auto points = random_points(200, 4, 1);
  const auto v = batch_values(s, points);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(v[i], std::sqrt((points[i] - c).squaredNorm()) - 1.5, closed_form_tolerance) << "point " << i;
  expect_gradient_matches_differences(s, points);
  EXPECT_NEAR(s.gradient(c).norm(), 1.0, 1e-15) << "the centre still gets a unit gradient";
}

TEST(FieldTest, ellipsoid_is_exact_distance) {
  const Vec3 c(0.1, 0.2, -0.3), radii(2.0, 0.7, 1.2);
  const Ellipsoid e(c, radii);
  // Closed forms on the axes: the distance from the centre along axis a is |t| − radius_a
  // (for |t| beyond the smallest radius's evolute: here points outside).
  for (int a = 0; a < 3; ++a) {
    Vec3 p = c;
    p[a] += radii[a] + 0.4;
    EXPECT_NEAR(e.value(p), 0.4, closed_form_tolerance) << "axis " << a;
  }
  // Inside on the longest axis, far from the centre: nearest surface point is the axis tip.
  EXPECT_NEAR(e.value(c + Vec3(1.9, 0, 0)), -0.1, closed_form_tolerance);
  // The centre: nearest point is the end of the shortest axis.
  EXPECT_NEAR(e.value(c), -0.7, closed_form_tolerance);
  // Equal radii: a sphere.
  const Ellipsoid round(c, Vec3::Constant(1.3));
  const Sphere sphere(c, 1.3);
  for (const Vec3& p : random_points(100, 3, 2)) EXPECT_NEAR(round.value(p), sphere.value(p), 1e-12);
  const auto points = random_points(200, 3, 3);
  expect_exact_distance_projection(e, points, 1e-10);
  expect_gradient_matches_differences(e, points);
  // Brute force: no sampled surface point is nearer than |f|, and one is within the sampling gap.
  std::vector<Vec3> surface;
  const int n = 400;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double theta = M_PI * i / n, phi = M_PI * j / n;
      surface.push_back(c + Vec3(radii.x() * std::sin(theta) * std::cos(phi),
                                 radii.y() * std::sin(theta) * std::sin(phi), radii.z() * std::cos(theta)));
    }
  const double gap = 2 * M_PI * radii.maxCoeff() / n;
  const auto probes = random_points(8, 3, 4);
  for (std::size_t i = 0; i < probes.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& s : surface) best = std::min(best, (probes[i] - s).norm());
    const double d = std::abs(e.value(probes[i]));
    EXPECT_LE(d, best + 1e-12) << "probe " << i;
    EXPECT_GE(d, best - gap) << "probe " << i;
  }
}

TEST(FieldTest, box_matches_closed_form) {
  const Box b(Vec3(1, 0, 0), Vec3(2, 4, 6));
  EXPECT_NEAR(b.value(Vec3(1, 0, 0)), -1.0, closed_form_tolerance);           // nearest face x
  EXPECT_NEAR(b.value(Vec3(3, 0, 0)), 1.0, closed_form_tolerance);            // face
  EXPECT_NEAR(b.value(Vec3(3, 3, 0)), std::sqrt(2.0), closed_form_tolerance);  // edge
  EXPECT_NEAR(b.value(Vec3(3, 3, 4)), std::sqrt(3.0), closed_form_tolerance);  // corner
  // Rounding r: the sharp box of size − 2r, offset by r.
  const Box rounded(Vec3(1, 0, 0), Vec3(2, 4, 6), 0.5);
  const Box core(Vec3(1, 0, 0), Vec3(1, 3, 5));
  const auto points = random_points(200, 5, 5);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(rounded.value(points[i]), core.value(points[i]) - 0.5, closed_form_tolerance) << "point " << i;
  expect_exact_distance_projection(rounded, points, 1e-12);
  expect_gradient_matches_differences(rounded, points);
  expect_gradient_matches_differences(b, points);
}

TEST(FieldTest, torus_matches_closed_form) {
  const Vec3 c(0, 1, 0);
  const Vec3 axis = Vec3(1, 1, 0).normalized();
  const Torus t(c, Vec3(2, 2, 0), 2.0, 0.5);
  const auto points = random_points(200, 4, 6);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 d = points[i] - c;
    const double h = d.dot(axis), rho = std::sqrt(std::max(0.0, d.squaredNorm() - h * h));
    EXPECT_NEAR(t.value(points[i]), std::hypot(rho - 2.0, h) - 0.5, 1e-10) << "point " << i;
  }
  expect_exact_distance_projection(t, points, 1e-12);
  expect_gradient_matches_differences(t, points);
}

TEST(FieldTest, cylinder_matches_closed_form) {
  const Cylinder cyl(Vec3(0, 0, 1), Vec3(0, 0, 3), 1.0, 4.0);  // z from −1 to 3
  EXPECT_NEAR(cyl.value(Vec3(0, 0, 1)), -1.0, closed_form_tolerance);  // side nearer than caps
  EXPECT_NEAR(cyl.value(Vec3(0, 0, 2.5)), -0.5, closed_form_tolerance);
  EXPECT_NEAR(cyl.value(Vec3(3, 0, 1)), 2.0, closed_form_tolerance);
  EXPECT_NEAR(cyl.value(Vec3(0, 0.5, 5)), 2.0, closed_form_tolerance);
  EXPECT_NEAR(cyl.value(Vec3(4, 0, 7)), 5.0, closed_form_tolerance);  // rim: (3, 4) away
  const auto points = random_points(200, 4, 7);
  expect_exact_distance_projection(cyl, points, 1e-12);
  expect_gradient_matches_differences(cyl, points);
}

TEST(FieldTest, capsule_matches_closed_form) {
  const Capsule cap(Vec3(0, 0, 0), Vec3(2, 0, 0), 0.5);
  EXPECT_NEAR(cap.value(Vec3(1, 1, 0)), 0.5, closed_form_tolerance);
  EXPECT_NEAR(cap.value(Vec3(-1, 0, 0)), 0.5, closed_form_tolerance);
  EXPECT_NEAR(cap.value(Vec3(5, 4, 0)), 4.5, closed_form_tolerance);
  EXPECT_NEAR(cap.value(Vec3(1, 0, 0)), -0.5, closed_form_tolerance);
  const Capsule point_like(Vec3(1, 1, 1), Vec3(1, 1, 1), 0.5);
  const Sphere sphere(Vec3(1, 1, 1), 0.5);
  const auto points = random_points(200, 3, 8);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(point_like.value(points[i]), sphere.value(points[i]), closed_form_tolerance) << "point " << i;
  expect_exact_distance_projection(cap, points, 1e-12);
  expect_gradient_matches_differences(cap, points);
}

TEST(FieldTest, plane_is_signed_distance_to_unit_normal_plane) {
  const Plane p(Vec3(0, 0, 2), 1.0);  // z = 1, inside below
  EXPECT_NEAR(p.value(Vec3(5, -3, 4)), 3.0, closed_form_tolerance);
  EXPECT_NEAR(p.value(Vec3(0, 0, 0)), -1.0, closed_form_tolerance);
  EXPECT_FALSE(p.bounds().finite());
  expect_gradient_matches_differences(p, random_points(20, 3, 9));
}

TEST(FieldTest, blob_is_iso_minus_wyvill_density) {
  const Blob single({Vec3(0, 0, 0)}, {2.0}, 0.5);
  EXPECT_NEAR(single.value(Vec3(0, 0, 0)), 0.5 - 1.0, closed_form_tolerance);
  EXPECT_NEAR(single.value(Vec3(2, 0, 0)), 0.5, closed_form_tolerance);
  EXPECT_NEAR(single.value(Vec3(0, 3, 0)), 0.5, closed_form_tolerance);
  // r = R/√2: t = 1/2, C = 1 − 4/9·t³ + 17/9·t² − 22/9·t = 7/36.
  EXPECT_NEAR(single.value(Vec3(0, std::sqrt(2.0), 0)), 0.5 - 7.0 / 36, closed_form_tolerance);
  // C(R/2) = 1 − 1/144 + 17/144 − 88/144 = 1/2: the iso-0.5 surface of one blob is that sphere.
  EXPECT_NEAR(single.value(Vec3(0, 0, 1)), 0.0, closed_form_tolerance);
  const Blob pair({Vec3(0, 0, 0), Vec3(1.5, 0, 0)}, {2.0, 1.5}, 0.4);
  const auto points = random_points(200, 3, 10);
  expect_gradient_matches_differences(pair, points);
  const Bounds b = pair.bounds();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (pair.value(points[i]) <= 0)
      EXPECT_TRUE((points[i].array() >= b.min.array()).all() && (points[i].array() <= b.max.array()).all())
          << "point " << i;
}

TEST(FieldTest, csg_without_blend_is_min_max) {
  auto a = std::make_shared<Sphere>(Vec3(0, 0, 0), 1.0);
  auto b = std::make_shared<Box>(Vec3(0.8, 0, 0), Vec3(1, 1, 1));
  auto c = std::make_shared<Torus>(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 0.3);
  const Csg uni(CsgOperation::union_, {a, b, c});
  const Csg inter(CsgOperation::intersection, {a, b, c});
  const Csg diff(CsgOperation::difference, {a, b, c});
  const auto points = random_points(300, 2, 11);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double fa = a->value(p), fb = b->value(p), fc = c->value(p);
    EXPECT_EQ(uni.value(p), std::min({fa, fb, fc})) << "point " << i;
    EXPECT_EQ(inter.value(p), std::max({fa, fb, fc})) << "point " << i;
    EXPECT_EQ(diff.value(p), std::max({fa, -fb, -fc})) << "point " << i;
  }
  expect_gradient_matches_differences(uni, points);
  expect_gradient_matches_differences(inter, points);
  expect_gradient_matches_differences(diff, points);
}

TEST(FieldTest, smooth_blend_rounds_only_within_blend_radius) {
  // Two planes x = 0 and y = 0 as half-spaces: |a − b| = |x − y| measures closeness to the crease.
  auto a = std::make_shared<Plane>(Vec3(1, 0, 0), 0.0);
  auto b = std::make_shared<Plane>(Vec3(0, 1, 0), 0.0);
  const double k = 0.4;
  const Csg uni(CsgOperation::union_, {a, b}, k);
  const Csg inter(CsgOperation::intersection, {a, b}, k);
  const Csg diff(CsgOperation::difference, {a, b}, k);
  const auto points = random_points(300, 1, 12);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double fa = a->value(points[i]), fb = b->value(points[i]);
    const double h = std::max(k - std::abs(fa - fb), 0.0) / k;
    EXPECT_NEAR(uni.value(points[i]), std::min(fa, fb) - h * h * k / 4, closed_form_tolerance) << "point " << i;
    EXPECT_NEAR(inter.value(points[i]), std::max(fa, fb) + h * h * k / 4, closed_form_tolerance) << "point " << i;
    const double hd = std::max(k - std::abs(fa + fb), 0.0) / k;
    EXPECT_NEAR(diff.value(points[i]), std::max(fa, -fb) + hd * hd * k / 4, closed_form_tolerance) << "point " << i;
    EXPECT_LE(uni.value(points[i]), std::min(fa, fb)) << "smooth union only grows, point " << i;
  }
  // On the crease the blend lowers the union by exactly k/4; beyond k it changes nothing.
  EXPECT_NEAR(uni.value(Vec3(0.3, 0.3, 0)), 0.3 - k / 4, closed_form_tolerance);
  EXPECT_EQ(uni.value(Vec3(0.0, 0.5, 0)), 0.0);
  expect_gradient_matches_differences(uni, points);
  expect_gradient_matches_differences(inter, points);
  expect_gradient_matches_differences(diff, points);
}

TEST(FieldTest, transform_moves_rotates_and_scales_the_child) {
  auto torus = std::make_shared<Torus>(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 0.25);
  const Vec3 t(1, 2, 3), axis = Vec3(1, -1, 2).normalized();
  const double angle = 0.7, s = 1.5;
  const Transform tr(torus, t, axis, angle, s);
  const Mat3 r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  // The same torus built directly: centre t, axis R·z, radii scaled by s.
  const Torus direct(t, r * Vec3::UnitZ(), 1.5, 0.375);
  const auto points = random_points(200, 4, 13);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(tr.value(points[i] + t), direct.value(points[i] + t), 1e-12) << "point " << i;
  expect_gradient_matches_differences(tr, points);
  // Bounds contain the transformed inside.
  const Bounds b = tr.bounds();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 p = points[i] + t;
    if (tr.value(p) <= 0)
      EXPECT_TRUE((p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all()) << "point " << i;
  }
}

TEST(FieldTest, warped_field_applies_the_inverse_map) {
  const test::TwistZ twist{0.8};
  auto warp = test::make_warp(twist);
  auto box = std::make_shared<Box>(Vec3(0.3, 0, 0), Vec3(1, 0.6, 2), 0.1);
  const WarpedField g(box, warp);
  const auto points = random_points(200, 2, 14);
  for (std::size_t i = 0; i < points.size(); ++i) {
    // g(D(q)) = f(q): the warped field carries the rest field along the warp.
    EXPECT_NEAR(g.value(twist.apply(points[i])), box->value(points[i]), 1e-12) << "point " << i;
  }
  expect_gradient_matches_differences(g, points);
}

TEST(FieldTest, warped_field_is_outside_without_preimage) {
  auto warp = test::make_warp(test::ClipX{0.0});
  const WarpedField g(std::make_shared<Sphere>(Vec3::Zero(), 1.0), warp);
  EXPECT_TRUE(std::isinf(g.value(Vec3(0.5, 0, 0))));
  EXPECT_GT(g.value(Vec3(0.5, 0, 0)), 0.0);
  EXPECT_EQ(g.gradient(Vec3(0.5, 0, 0)), Vec3::Zero());
  EXPECT_NEAR(g.value(Vec3(-0.5, 0, 0)), -0.5, closed_form_tolerance);
}

TEST(FieldTest, cofactor_is_det_times_inverse_transpose) {
  Mat3 j;
  j << 1.0, 0.2, -0.3, 0.1, 2.0, 0.4, 0.0, -0.5, 1.5;
  const Mat3 expected = j.determinant() * j.inverse().transpose();
  EXPECT_TRUE(cofactor(j).isApprox(expected, 1e-14));
}

TEST(FieldTest, constructors_reject_bad_parameters) {
  EXPECT_THROW(Sphere(Vec3::Zero(), 0.0), std::invalid_argument);
  // The library's constructor error: InputError naming the node as its file (docs/errors.md).
  try {
    Sphere(Vec3::Zero(), -1.0);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "<sphere>: radius must be > 0");
  }
  EXPECT_THROW(Torus(Vec3::Zero(), Vec3::Zero(), 1, 0.2), InputError);
  EXPECT_THROW(Ellipsoid(Vec3::Zero(), Vec3(1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(Box(Vec3::Zero(), Vec3(1, 1, 1), 0.6), std::invalid_argument);
  EXPECT_THROW(Torus(Vec3::Zero(), Vec3::Zero(), 1, 0.2), std::invalid_argument);
  EXPECT_THROW(Blob({Vec3::Zero()}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Csg(CsgOperation::union_, {}), std::invalid_argument);
  EXPECT_THROW(Transform(nullptr, Vec3::Zero(), Vec3::UnitZ(), 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit::implicit
