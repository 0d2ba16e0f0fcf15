#include "warpkit/curves/closest_point.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace warpkit {
namespace {

// The tree must find the global minimum: never farther than brute force (beyond rounding),
// and brute force with 400 samples per span plus a Newton polish finds the same minimum.
constexpr double kDistanceTol = 1e-10;

struct Brute {
  double distance = INFINITY, parameter = 0;
};

// Dense sampling of every span (400 samples), then Newton on (C − P)·C' = 0 from the best
// sample of each span, clamped to the span.
Brute brute_force(const Curve& c, const Vec3& p) {
  Brute best;
  const int samples = 400;
  for (const BezierSpan& s : c.spans()) {
    double t = 0, best_d = INFINITY;
    for (int i = 0; i <= samples; ++i) {
      Vec3 d[1];
      bezier_derivatives(s, static_cast<double>(i) / samples, 0, d);
      const double dist = (d[0] - p).norm();
      if (dist < best_d) {
        best_d = dist;
        t = static_cast<double>(i) / samples;
      }
    }
    for (int it = 0; it < 30; ++it) {
      Vec3 d[3];
      bezier_derivatives(s, t, 2, d);
      const double h = s.end - s.begin;
      const double f = (d[0] - p).dot(d[1]) * h;
      const double df = (d[1].squaredNorm() + (d[0] - p).dot(d[2])) * h * h;
      if (!(df > 0)) break;
      const double next = std::clamp(t - f / df, 0.0, 1.0);
      if (std::abs(next - t) < 1e-16) break;
      t = next;
    }
    Vec3 d[1];
    bezier_derivatives(s, t, 0, d);
    const double dist = std::min(best_d, (d[0] - p).norm());
    if (dist < best.distance) best = {dist, s.begin + t * (s.end - s.begin)};
  }
  return best;
}

void expect_matches_brute_force(const Curve& c, int queries, unsigned seed, const char* name) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-2, 2), along(0, 1), offset(-0.05, 0.05);
  const CurveTree tree(c);
  for (int q = 0; q < queries; ++q) {
    // Half the queries anywhere, half close to the curve, where minima crowd.
    const Vec3 p = q % 2 ? Vec3(coord(rng), coord(rng), coord(rng))
                         : Vec3(c.point(c.begin() + along(rng) * (c.end() - c.begin())) +
                                Vec3(offset(rng), offset(rng), offset(rng)));
    const Brute b = brute_force(c, p);
    const std::optional<CurvePoint> r = tree.closest_point(p);
    ASSERT_TRUE(r.has_value()) << name << " query " << q;
    EXPECT_LE(r->distance, b.distance + kDistanceTol) << name << " query " << q;
    EXPECT_NEAR(r->distance, b.distance, kDistanceTol) << name << " query " << q;
    EXPECT_LT((c.point(r->parameter) - r->point).norm(), 1e-12) << name << " query " << q;
    EXPECT_NEAR((r->point - p).norm(), r->distance, 1e-12) << name << " query " << q;
    if (r->local > 1e-9 && r->local < 1 - 1e-9) {
      // An interior minimum is an orthogonal foot: (C − P)·t̂ = 0 to the parameter accuracy.
      const Vec3 t = c.derivative(r->parameter).normalized();
      EXPECT_LT(std::abs((r->point - p).dot(t)), 1e-10) << name << " query " << q;
    }
  }
}

std::vector<Vec3> random_points(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) pts.emplace_back(coord(rng), coord(rng), coord(rng));
  return pts;
}

TEST(CurveClosestPointTest, polyline_matches_brute_force) {
  std::mt19937 rng(1);
  expect_matches_brute_force(Curve::polyline(random_points(rng, 12)), 1000, 2, "polyline");
  expect_matches_brute_force(Curve::polyline(random_points(rng, 7), true), 600, 3,
                             "closed polyline");
}

TEST(CurveClosestPointTest, cubic_bspline_matches_brute_force) {
  std::mt19937 rng(4);
  expect_matches_brute_force(Curve::bspline(3, random_points(rng, 20)), 1000, 5, "cubic");
  expect_matches_brute_force(Curve::bspline(3, random_points(rng, 9), {}, {}, true), 500, 6,
                             "closed cubic");
}

TEST(CurveClosestPointTest, rational_and_high_degree_match_brute_force) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> weight(0.2, 5);
  std::vector<double> w;
  for (int i = 0; i < 10; ++i) w.push_back(weight(rng));
  expect_matches_brute_force(Curve::bspline(4, random_points(rng, 10), {}, w), 500, 9,
                             "rational quartic");
  expect_matches_brute_force(Curve::bezier(random_points(rng, 12)), 300, 10, "degree 11 bezier");
  std::vector<double> w16;
  for (int i = 0; i < 16; ++i) w16.push_back(weight(rng));
  expect_matches_brute_force(Curve::bezier(random_points(rng, 16), w16), 200, 11,
                             "rational degree 15 bezier");
}

TEST(CurveClosestPointTest, degenerate_curves_match_brute_force) {
  std::mt19937 rng(12);
  // Coincident control points and a C0 knot (multiplicity 3 in a cubic).
  std::vector<Vec3> pts = random_points(rng, 9);
  pts[3] = pts[2];
  pts[4] = pts[2];
  const std::vector<double> knots = {0, 0, 0, 0, 0.3, 0.5, 0.5, 0.5, 0.8, 1, 1, 1, 1};
  expect_matches_brute_force(Curve::bspline(3, pts, knots), 400, 13, "coincident points, C0 knot");
  // Nearly straight cubic (a flat, badly scaled span) and a curve collapsed to a point.
  expect_matches_brute_force(
      Curve::bezier({Vec3(0, 0, 0), Vec3(1, 1e-9, 0), Vec3(2, -1e-9, 0), Vec3(3, 0, 0)}), 200, 14,
      "flat cubic");
  expect_matches_brute_force(Curve::bezier({Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)}), 50, 15,
                             "point");
}

TEST(CurveClosestPointTest, exact_circle_distance) {
  // Quarter circles as rational quadratics, weights 1, √½, 1: distance = |‖p‖ − 1| in-plane.
  const double s = std::sqrt(0.5);
  const Curve c = Curve::bspline(
      2, {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(-1, 1, 0), Vec3(-1, 0, 0)},
      {0, 0, 0, 0.5, 0.5, 1, 1, 1}, {1, s, 1, s, 1});
  const CurveTree tree(c);
  for (int i = 0; i <= 20; ++i) {
    const double a = M_PI * i / 20.0;
    const Vec3 p(0.3 * std::cos(a), 0.3 * std::sin(a), 0);
    const auto r = tree.closest_point(p);
    ASSERT_TRUE(r);
    EXPECT_NEAR(r->distance, 0.7, 1e-13) << "sample " << i;
    EXPECT_NEAR(r->point.norm(), 1.0, 1e-13) << "sample " << i;
  }
}

TEST(CurveClosestPointTest, ties_resolve_to_the_smallest_parameter) {
  const Curve roof = Curve::polyline({Vec3(-2, 0, 0), Vec3(0, 1, 0), Vec3(2, 0, 0)});
  const auto r = CurveTree(roof).closest_point(Vec3(0, -5, 0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->parameter, 0.0);
  // Centre of a closed circle: every point is a minimum; the smallest parameter is the start.
  const double s = std::sqrt(0.5);
  const Curve circle = Curve::bspline(
      2,
      {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(-1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0),
       Vec3(0, -1, 0), Vec3(1, -1, 0), Vec3(1, 0, 0)},
      {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1}, {1, s, 1, s, 1, s, 1, s, 1});
  const auto c = CurveTree(circle).closest_point(Vec3(0, 0, 0));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->parameter, 0.0);
}

TEST(CurveClosestPointTest, centre_of_a_rotated_circular_arc_terminates) {
  // A circular arc as a rational quadratic, rotated and moved so that rounding makes the
  // critical-point polynomial noise around 0: the search must stop and return distance ≈ radius.
  const double a = 0.7, h = std::cos(a / 2);
  const Vec3 c(0.3, -1.7, 2.9);
  const Vec3 e1 = Vec3(1, 2, 3).normalized(), e2 = Vec3(1, 2, 3).cross(Vec3(0, 0, 1)).normalized();
  const double r = 2.3;
  const Curve arc =
      Curve::bezier({c + r * e1, c + r / h * (std::cos(a / 2) * e1 + std::sin(a / 2) * e2),
                     c + r * (std::cos(a) * e1 + std::sin(a) * e2)},
                    {1, h, 1});
  const auto hit = CurveTree(arc).closest_point(c);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, r, 1e-12);
}

TEST(CurveClosestPointTest, many_short_spans_match_brute_force_within_a_radius) {
  // 240 short spans of a smooth wobble (each nearly its chord, so the chord bound skips most
  // spans whose boxes are within reach) and queries within a radius many spans wide, half of
  // them at span junctions, where the chord bounds of both neighbours are tight: the same
  // minimum as brute force, and nothing exactly where brute force is beyond the radius.
  std::vector<Vec3> pts;
  for (int m = 0; m < 243; ++m) {
    const double s = m / 242.0;
    pts.emplace_back(std::cos(M_PI * s), std::sin(M_PI * s), 0.1 * std::sin(9 * M_PI * s));
  }
  const Curve c = Curve::bspline(3, pts);
  const CurveTree tree(c);
  const double radius = 0.13;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> along(0, 1), offset(-0.12, 0.12);
  std::uniform_int_distribution<std::size_t> junction(1, c.spans().size() - 1);
  int inside = 0;
  for (int q = 0; q < 240; ++q) {
    const double u = q % 2 ? c.begin() + along(rng) * (c.end() - c.begin())
                           : c.spans()[junction(rng)].begin;
    const Vec3 p = c.point(u) + Vec3(offset(rng), offset(rng), offset(rng));
    const Brute b = brute_force(c, p);
    const std::optional<CurvePoint> r = tree.closest_point(p, radius);
    if (b.distance > radius + kDistanceTol) {
      EXPECT_FALSE(r.has_value()) << "query " << q;
      continue;
    }
    if (b.distance < radius - kDistanceTol) {
      ASSERT_TRUE(r.has_value()) << "query " << q;
      EXPECT_NEAR(r->distance, b.distance, kDistanceTol) << "query " << q;
      ++inside;
    }
  }
  EXPECT_GT(inside, 150);  // most queries land within the radius
}

TEST(CurveClosestPointTest, far_points_are_pruned_by_max_distance) {
  const Curve line = Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0)});
  const CurveTree tree(line);
  EXPECT_FALSE(tree.closest_point(Vec3(0.5, 2, 0), 1.0).has_value());
  const auto r = tree.closest_point(Vec3(0.5, 0.5, 0), 1.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->parameter, 0.5, 1e-15);
}

TEST(CurveClosestPointTest, corner_reports_both_directions) {
  const Curve c = Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)});
  const auto r = CurveTree(c).closest_point(Vec3(2, -1, 0));
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->corner);
  EXPECT_EQ(r->parameter, 1.0);
  EXPECT_LT((r->incoming - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((r->outgoing - Vec3(0, 1, 0)).norm(), 1e-15);
  const auto inside = CurveTree(c).closest_point(Vec3(0.5, 0.2, 0));
  ASSERT_TRUE(inside);
  EXPECT_FALSE(inside->corner);
}

}  // namespace
}  // namespace warpkit
