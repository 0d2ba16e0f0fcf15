#include "warpkit/curves/bspline.h"

#include <gtest/gtest.h>

#include <random>

#include "error_of.h"
#include "warpkit/core/errors.h"
#include "warpkit/curves/curve.h"

namespace warpkit {
namespace {

// Evaluations by different algorithms agree to rounding on unit-size data.
constexpr double kEvalTol = 1e-12;
// Central differences with h = 1e-5 on unit-size curves: truncation ~h², rounding ~1e-16/h.
constexpr double kDiffTol = 1e-7;

BSpline random_spline(std::mt19937& rng, int degree, std::size_t n, bool rational) {
  std::uniform_real_distribution<double> coord(-1, 1), weight(0.3, 3);
  BSpline s;
  s.degree = degree;
  for (std::size_t i = 0; i < n; ++i) s.points.emplace_back(coord(rng), coord(rng), coord(rng));
  if (rational)
    for (std::size_t i = 0; i < n; ++i) s.weights.push_back(weight(rng));
  // Non-uniform clamped knots, one interior double knot when there is room.
  s.knots = clamped_uniform_knots(n, degree);
  for (std::size_t i = static_cast<std::size_t>(degree) + 1; i < n; ++i)
    s.knots[i] += 0.3 / static_cast<double>(n) * (i % 2);
  std::sort(s.knots.begin(), s.knots.end());
  if (degree >= 2 && n > static_cast<std::size_t>(degree) + 2)
    s.knots[static_cast<std::size_t>(degree) + 2] = s.knots[static_cast<std::size_t>(degree) + 1];
  validate(s);
  return s;
}

Vec3 spans_point(const std::vector<BezierSpan>& spans, double u) {
  for (const BezierSpan& s : spans)
    if (u <= s.end) {
      Vec3 d[1];
      bezier_derivatives(s, (u - s.begin) / (s.end - s.begin), 0, d);
      return d[0];
    }
  return Vec3::Zero();
}

TEST(BSplineTest, de_boor_matches_bezier_spans_and_knot_insertion) {
  std::mt19937 rng(7);
  for (int degree : {1, 2, 3, 5, 9}) {
    for (bool rational : {false, true}) {
      const BSpline s = random_spline(rng, degree, static_cast<std::size_t>(degree) + 5, rational);
      const std::vector<BezierSpan> spans = bezier_spans(s);
      const BSpline refined = insert_knot(insert_knot(s, 0.37, 2), 0.81, 1);
      for (int i = 0; i <= 100; ++i) {
        const double u = i / 100.0;
        const Vec3 a = de_boor(s, u);
        EXPECT_LT((spans_point(spans, u) - a).norm(), kEvalTol)
            << "degree " << degree << " u index " << i;
        EXPECT_LT((de_boor(refined, u) - a).norm(), kEvalTol)
            << "degree " << degree << " u index " << i;
      }
    }
  }
}

TEST(BSplineTest, basis_functions_sum_to_one_and_evaluate_the_curve_as_de_boor) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int degree = 1; degree <= 5; ++degree) {
    const BSpline s = random_spline(rng, degree, static_cast<std::size_t>(degree) + 4, false);
    const std::size_t p = static_cast<std::size_t>(degree);
    for (int k = 0; k <= 40; ++k) {
      // Both domain ends, and interior parameters (the double knot among them).
      const double u = k == 0 ? s.domain_begin() : k == 40 ? s.domain_end() : unit(rng);
      const std::size_t span = find_knot_span(s.knots, degree, s.points.size(), u);
      EXPECT_EQ(span, find_knot_span(s, u)) << "degree " << degree << " u " << u;
      ASSERT_LT(s.knots[span], s.knots[span + 1]) << "empty span, degree " << degree;
      double basis[max_spline_degree + 1];
      basis_functions(s.knots, degree, span, u, basis);
      double sum = 0;
      Vec3 point = Vec3::Zero();
      for (std::size_t i = 0; i <= p; ++i) {
        EXPECT_GE(basis[i], 0.0) << "degree " << degree << " u " << u << " i " << i;
        sum += basis[i];
        point += basis[i] * s.points[span - p + i];
      }
      EXPECT_NEAR(sum, 1.0, kEvalTol) << "degree " << degree << " u " << u;
      EXPECT_NEAR((point - de_boor(s, u)).norm(), 0.0, kEvalTol)
          << "degree " << degree << " u " << u;
    }
  }
}

TEST(BSplineTest, knot_span_clamps_to_the_domain_and_skips_empty_spans) {
  // Degree 2, domain [0, 3], an interior double knot at 1: spans 2 ([0, 1)), 4 ([1, 3)).
  const std::vector<double> knots = {0, 0, 0, 1, 1, 3, 3, 3};
  EXPECT_EQ(find_knot_span(knots, 2, 5, -1.0), 2u);
  EXPECT_EQ(find_knot_span(knots, 2, 5, 0.5), 2u);
  EXPECT_EQ(find_knot_span(knots, 2, 5, 1.0), 4u);
  EXPECT_EQ(find_knot_span(knots, 2, 5, 3.0), 4u);
  EXPECT_EQ(find_knot_span(knots, 2, 5, 7.0), 4u);
}

TEST(BSplineTest, bezier_matches_power_basis) {
  // C(t) = Σ_k a_k t^k with a_k = C(n,k) Σ_{i≤k} (−1)^{k−i} C(k,i) P_i.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-1, 1);
  for (int n : {1, 2, 3, 6}) {
    std::vector<Vec3> pts;
    for (int i = 0; i <= n; ++i) pts.emplace_back(coord(rng), coord(rng), coord(rng));
    const Curve c = Curve::bezier(pts);
    auto binom = [](int a, int b) {
      double r = 1;
      for (int i = 1; i <= b; ++i) r = r * (a - b + i) / i;
      return r;
    };
    std::vector<Vec3> a(static_cast<std::size_t>(n) + 1, Vec3::Zero());
    for (int k = 0; k <= n; ++k)
      for (int i = 0; i <= k; ++i)
        a[static_cast<std::size_t>(k)] += binom(n, k) * ((k - i) % 2 ? -1.0 : 1.0) * binom(k, i) *
                                          pts[static_cast<std::size_t>(i)];
    for (int j = 0; j <= 20; ++j) {
      const double t = j / 20.0;
      Vec3 power = Vec3::Zero(), dpower = Vec3::Zero();
      for (int k = n; k >= 0; --k) power = power * t + a[static_cast<std::size_t>(k)];
      for (int k = n; k >= 1; --k) dpower = dpower * t + k * a[static_cast<std::size_t>(k)];
      EXPECT_LT((c.point(t) - power).norm(), kEvalTol) << "degree " << n << " sample " << j;
      EXPECT_LT((c.derivative(t) - dpower).norm(), 1e-11) << "degree " << n << " sample " << j;
    }
  }
}

TEST(BSplineTest, derivatives_match_central_differences) {
  std::mt19937 rng(11);
  const double h = 1e-5;
  for (bool rational : {false, true}) {
    const BSpline s = random_spline(rng, 3, 8, rational);
    const Curve c = Curve::bspline(3, s.points, s.knots, s.weights);
    for (int i = 1; i < 50; ++i) {
      const double u = (i + 0.123) / 50.0;  // off the knots, where C'' may jump
      Vec3 d[3];
      c.derivatives(u, 2, d);
      const Vec3 fd1 = (de_boor(s, u + h) - de_boor(s, u - h)) / (2 * h);
      const Vec3 fd2 = (de_boor(s, u + h) - 2 * de_boor(s, u) + de_boor(s, u - h)) / (h * h);
      EXPECT_LT((d[1] - fd1).norm(), kDiffTol * (1 + d[1].norm())) << "sample " << i;
      EXPECT_LT((d[2] - fd2).norm(), 1e-3 * (1 + d[2].norm()))
          << "sample " << i;  // h² rounding ~1e-6
    }
  }
}

TEST(BSplineTest, direction_falls_back_to_higher_derivative_at_coincident_points) {
  // Cubic Bézier with P0 = P1: C'(0) = 0, the limit direction is that of C''(0) ∝ P2 − P0.
  const Curve c = Curve::bezier({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)});
  EXPECT_LT(c.derivative(0).norm(), 1e-15);
  const Vec3 d = c.direction(0);
  const Vec3 limit = (c.point(1e-7) - c.point(0)).normalized();
  EXPECT_LT((d - limit).norm(), 1e-6);
  // A curve collapsed to a point has no direction at all.
  const Curve dot = Curve::bezier({Vec3(1, 2, 3), Vec3(1, 2, 3)});
  EXPECT_EQ(dot.direction(0.5), Vec3::Zero());
}

TEST(BSplineTest, polyline_parameter_is_vertex_index_and_corners_marked) {
  const Curve c = Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)});
  EXPECT_EQ(c.begin(), 0.0);
  EXPECT_EQ(c.end(), 2.0);
  EXPECT_LT((c.point(1.5) - Vec3(1, 1, 0)).norm(), kEvalTol);
  EXPECT_LT((c.direction(1.0, Side::below) - Vec3(1, 0, 0)).norm(), kEvalTol);
  EXPECT_LT((c.direction(1.0, Side::above) - Vec3(0, 1, 0)).norm(), kEvalTol);
  EXPECT_FALSE(c.corner_before(0));
  EXPECT_TRUE(c.corner_before(1));
  const Curve loop = Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, true);
  EXPECT_EQ(loop.end(), 3.0);
  EXPECT_LT((loop.point(2.5) - Vec3(0, 0.5, 0)).norm(), kEvalTol);
  EXPECT_TRUE(loop.corner_before(0));
}

TEST(BSplineTest, closed_bspline_is_smooth_at_the_seam) {
  const Curve c = Curve::bspline(3, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)},
                                 {}, {}, true);
  EXPECT_LT((c.point(c.begin()) - c.point(c.end())).norm(), kEvalTol);
  EXPECT_LT((c.derivative(c.begin()) - c.derivative(c.end(), Side::below)).norm(), 1e-11);
  EXPECT_FALSE(c.corner_before(0));
}

using test::error_of;

TEST(BSplineTest, invalid_input_gives_clear_errors) {
  const std::vector<Vec3> four = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 0, 0)};
  EXPECT_EQ(error_of([&] { Curve::bspline(16, four); }),
            "<curve>: degree must be between 1 and 15, got 16");
  EXPECT_EQ(error_of([&] { Curve::bspline(0, four); }),
            "<curve>: degree must be between 1 and 15, got 0");
  EXPECT_EQ(error_of([&] { Curve::bspline(4, four); }),
            "<curve>: a degree-4 curve needs at least 5 points, got 4");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(3, four, {0, 0, 0, 0, 1, 1, 1});
            }),
            "<curve>: knots: expected 8 values (points + degree + 1), got 7");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(3, four, {0, 0, 0, 0, 1, 1, 0.5, 1});
            }),
            "<curve>: knots[6]: must be non-decreasing, got 0.5 after 1");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(1, four, {0, 0, 0.5, 0.5, 1, 1});
            }),
            "<curve>: knots[2]: interior knot 0.5 repeated 2 times, at most degree (1) allowed");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(3, four, {0, 0, 0, 1, 1, 1, 1, 1});
            }),
            "<curve>: knots: empty domain, knots[3] = knots[4] = 1");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(3, four, {}, {1, 1, 1});
            }),
            "<curve>: weights: expected 4 values (one per point), got 3");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(3, four, {}, {1, 0, 1, 1});
            }),
            "<curve>: weights[1]: must be finite and > 0, got 0");
  EXPECT_EQ(error_of([&] { Curve::polyline({Vec3(0, 0, 0)}); }),
            "<curve>: a polyline needs at least 2 points, got 1");
  EXPECT_EQ(error_of([&] {
              Curve::bspline(3, four, {0, 0, 0, 0, 1, 1, 1, 1}, {}, true);
            }),
            "<curve>: knots: cannot be given for a closed curve (uniform periodic knots are used)");
  EXPECT_EQ(error_of([&] { Curve::bezier(std::vector<Vec3>(17, Vec3::Zero())); }),
            "<curve>: a bezier curve needs 2 to 16 points (degree 1 to 15), got 17");
}

TEST(BSplineTest, structure_mismatch_names_what_differs) {
  const std::vector<Vec3> four = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 0, 0)};
  const Curve r = Curve::bspline(3, four);
  EXPECT_EQ(error_of([&] { check_same_structure(r, Curve::polyline(four)); }),
            "<curve>: deformed is a polyline but reference is a bspline");
  EXPECT_EQ(error_of([&] { check_same_structure(r, Curve::bspline(2, four)); }),
            "<curve>: deformed has degree 2 but reference has degree 3");
  EXPECT_EQ(error_of([&] {
              check_same_structure(r, Curve::bspline(2, {four[0], four[1], four[2]}));
            }),
            "<curve>: deformed has 3 points but reference has 4");
  EXPECT_EQ(error_of([&] {
              check_same_structure(r, Curve::bspline(3, four, {0, 0, 0, 0, 2, 2, 2, 2}));
            }),
            "<curve>: deformed knots differ from reference knots at knots[4]: 2 vs 1");
  EXPECT_EQ(error_of([&] {
              check_same_structure(r, Curve::bspline(3, four, {}, {1, 2, 1, 1}));
            }),
            "<curve>: deformed has weights but reference has none");
  EXPECT_EQ(error_of([&] { check_same_structure(r, r.with_points(four)); }), "no error");
}

}  // namespace
}  // namespace warpkit
