#include "warpkit/warps/lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/warp_checks.h"
#include "warpkit/core/errors.h"

namespace warpkit {
namespace {

using Kind = LatticeInterpolation;
constexpr Kind kAllKinds[] = {Kind::bezier, Kind::bspline, Kind::cardinal, Kind::catmull_rom,
                              Kind::linear};
constexpr Kind kTapKinds[] = {Kind::bspline, Kind::cardinal, Kind::catmull_rom, Kind::linear};

/// Sums of at most l·m·n = 210 products of O(1) terms: rounding stays below 1e-13 relative.
constexpr double kFormulaTolerance = 1e-13;

/// A skewed box: no axis along a coordinate axis, so every entry of A⁻¹ takes part.
Lattice::Options skewed(std::array<int, 3> divisions, Kind kind) {
  Lattice::Options o;
  o.origin = Vec3(-1.1, -0.9, -1.2);
  o.axes = {Vec3(2.1, 0.2, -0.1), Vec3(-0.3, 1.9, 0.2), Vec3(0.1, 0.3, 2.3)};
  o.divisions = divisions;
  o.interpolation = kind;
  return o;
}

/// The undeformed points moved by independent random offsets of size ≤ amount.
std::vector<Vec3> jiggled(const Lattice::Options& o, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  std::vector<Vec3> points = Lattice(o).reference();
  for (Vec3& p : points) p += Vec3(u(rng), u(rng), u(rng));
  return points;
}

/// Points with lattice coordinates uniform in [lo, hi]³.
std::vector<Vec3> at_lattice_coordinates(const Lattice::Options& o, double lo, double hi,
                                         std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(o.origin + u(rng) * o.axes[0] + u(rng) * o.axes[1] + u(rng) * o.axes[2]);
  return out;
}

double binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

/// Sederberg & Parry's formula written out: Σ C(l−1,i) sⁱ(1−s)^(l−1−i) · … · Pᵢⱼₖ, with (s, t, u)
/// from a linear solve (not the lattice's own A⁻¹).
Vec3 trivariate_bernstein(const Lattice::Options& o, const Vec3& p) {
  Mat3 a;
  for (int i = 0; i < 3; ++i) a.col(i) = o.axes[static_cast<std::size_t>(i)];
  const Vec3 stu = a.colPivHouseholderQr().solve(p - o.origin);
  const auto& n = o.divisions;
  auto b = [](int d, int i, double s) {
    return binomial(d, i) * std::pow(s, i) * std::pow(1 - s, d - i);
  };
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        sum += b(n[0] - 1, i, stu[0]) * b(n[1] - 1, j, stu[1]) * b(n[2] - 1, k, stu[2]) *
               o.points[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))];
  return sum;
}

TEST(LatticeTest, bezier_is_the_trivariate_bernstein_formula) {
  Lattice::Options o = skewed({4, 3, 5}, Kind::bezier);
  o.points = jiggled(o, 0.4, 3);
  const Lattice lattice(o);
  const std::vector<Vec3> inside = at_lattice_coordinates(o, 0, 1, 300, 5);
  for (std::size_t i = 0; i < inside.size(); ++i)
    EXPECT_LE((lattice.apply(inside[i]) - trivariate_bernstein(o, inside[i])).norm(),
              kFormulaTolerance * 4)
        << "point " << i;
  // Outside the box nothing moves, exactly.
  for (const Vec3& p : at_lattice_coordinates(o, 1.01, 1.5, 50, 6)) EXPECT_EQ(lattice.apply(p), p);
  for (const Vec3& p : at_lattice_coordinates(o, -0.5, -0.01, 50, 7))
    EXPECT_EQ(lattice.apply(p), p);
}

/// An affine map x ↦ M·x + b with det M > 0.
struct Affine {
  Mat3 m;
  Vec3 b;
  Vec3 operator()(const Vec3& x) const { return m * x + b; }
};
const Affine kAffine{(Mat3() << 1.2, 0.3, -0.1, 0.2, 0.9, 0.25, -0.15, 0.1, 1.1).finished(),
                     Vec3(0.3, -0.2, 0.5)};

Lattice affinely_moved(Kind kind, std::array<int, 3> divisions) {
  Lattice::Options o = skewed(divisions, kind);
  const Lattice undeformed(o);
  for (const Vec3& p : undeformed.reference()) o.points.push_back(kAffine(p));
  return Lattice(o);
}

TEST(LatticeTest, bezier_and_linear_reproduce_affine_maps_inside) {
  for (Kind kind : {Kind::bezier, Kind::linear}) {
    const Lattice lattice = affinely_moved(kind, {3, 4, 5});
    const std::vector<Vec3> inside = at_lattice_coordinates(lattice.options(), 0, 1, 300, 9);
    for (std::size_t i = 0; i < inside.size(); ++i)
      EXPECT_LE((lattice.apply(inside[i]) - kAffine(inside[i])).norm(), kFormulaTolerance * 4)
          << interpolation_name(kind) << " point " << i;
  }
}

// The clamped taps break affine reproduction in the outer cell of each axis; from index
// coordinate 1 to n − 2 every tap is a real lattice point, and the cubic B-spline (and
// Catmull–Rom) weights reproduce linear functions.
TEST(LatticeTest, bspline_and_catmull_rom_reproduce_affine_maps_away_from_the_boundary) {
  const std::array<int, 3> n = {5, 6, 7};
  for (Kind kind : {Kind::bspline, Kind::catmull_rom}) {
    const Lattice lattice = affinely_moved(kind, n);
    std::mt19937 rng(13);
    for (int i = 0; i < 300; ++i) {
      Vec3 stu;
      for (int a = 0; a < 3; ++a)
        stu[a] =
            std::uniform_real_distribution<double>(1, n[static_cast<std::size_t>(a)] - 2)(rng) /
            (n[static_cast<std::size_t>(a)] - 1);
      const Lattice::Options& o = lattice.options();
      const Vec3 p = o.origin + stu[0] * o.axes[0] + stu[1] * o.axes[1] + stu[2] * o.axes[2];
      EXPECT_LE((lattice.apply(p) - kAffine(p)).norm(), kFormulaTolerance * 4)
          << interpolation_name(kind) << " point " << i;
    }
  }
  // Within the outer cell the bspline does not reproduce it (the clamped tap pulls it).
  const Lattice bspline = affinely_moved(Kind::bspline, n);
  const Vec3 near_corner = bspline.options().origin + 0.05 * bspline.options().axes[0] +
                           0.5 * bspline.options().axes[1] + 0.5 * bspline.options().axes[2];
  EXPECT_GT((bspline.apply(near_corner) - kAffine(near_corner)).norm(), 1e-3);
}

// Blender's cardinal tangents 0.71·(P₊₁ − P₋₁) overshoot linear data (a linear function needs
// ½): a documented difference from the other kinds (docs/lattice.md).
TEST(LatticeTest, cardinal_does_not_reproduce_affine_maps) {
  const Lattice lattice = affinely_moved(Kind::cardinal, {6, 6, 6});
  const Lattice::Options& o = lattice.options();
  // Index coordinates 2.3 on each axis: interior, and not at a lattice point.
  const Vec3 p = o.origin + (2.3 / 5) * (o.axes[0] + o.axes[1] + o.axes[2]);
  EXPECT_GT((lattice.apply(p) - kAffine(p)).norm(), 1e-3);
  // At the lattice points it interpolates.
  const Vec3 q = o.origin + 0.4 * (o.axes[0] + o.axes[1] + o.axes[2]);
  EXPECT_LE((lattice.apply(q) - kAffine(q)).norm(), kFormulaTolerance * 4);
}

TEST(LatticeTest, undeformed_lattice_is_the_identity_bit_for_bit) {
  for (Kind kind : kAllKinds) {
    Lattice::Options o = skewed({4, 5, 3}, kind);
    const Lattice absent(o);
    o.points = absent.reference();  // given explicitly, equal to the undeformed points
    const Lattice given(o);
    EXPECT_TRUE(absent.undeformed());
    EXPECT_TRUE(given.undeformed());
    // Inside, in the outer cells and far outside.
    for (const Vec3& p : at_lattice_coordinates(o, -3, 4, 400, 17)) {
      // The issue asks 1e-15 for bezier; the displacement form makes it exact too.
      EXPECT_EQ(absent.apply(p), p) << interpolation_name(kind);
      EXPECT_EQ(given.apply(p), p) << interpolation_name(kind);
      EXPECT_EQ(given.jacobian(p), Mat3::Identity()) << interpolation_name(kind);
    }
  }
}

TEST(LatticeTest, outside_points_follow_the_clamped_boundary_displacement) {
  // Each sum of 64 weighted copies of one displacement: a few ulps of it.
  constexpr double kClampTolerance = 1e-15;
  for (Kind kind : kTapKinds) {
    Lattice::Options o = skewed({4, 4, 5}, kind);
    o.points = jiggled(o, 0.3, 21);
    const Lattice lattice(o);
    const Vec3 corner_shift = o.points[0] - lattice.reference()[0];
    const Vec3 far_shift = o.points.back() - lattice.reference().back();
    // More than one cell beyond the corner on every axis: the corner point's displacement.
    for (const Vec3& p : at_lattice_coordinates(o, -3, -0.34, 50, 23))
      EXPECT_LE((lattice.apply(p) - p - corner_shift).norm(), kClampTolerance)
          << interpolation_name(kind);
    for (const Vec3& p : at_lattice_coordinates(o, 1.34, 4, 50, 24))
      EXPECT_LE((lattice.apply(p) - p - far_shift).norm(), kClampTolerance)
          << interpolation_name(kind);
    // Beyond one cell on one axis only: constant along it (the face's displacement), while
    // within the outer cell it still varies (it does not fade to zero or jump).
    const Vec3 face = o.origin + 0.4 * o.axes[1] + 0.6 * o.axes[2];
    const Vec3 d1 = lattice.apply(face - 0.5 * o.axes[0]) - (face - 0.5 * o.axes[0]);
    const Vec3 d2 = lattice.apply(face - 9.0 * o.axes[0]) - (face - 9.0 * o.axes[0]);
    EXPECT_LE((d1 - d2).norm(), kClampTolerance * 10) << interpolation_name(kind);
    EXPECT_GT(d1.norm(), 1e-3) << interpolation_name(kind);
    if (kind != Kind::linear) {  // linear is constant from the face outward
      const Vec3 in_cell = face - 0.1 * o.axes[0];
      EXPECT_GT((lattice.apply(in_cell) - in_cell - d1).norm(), 1e-6) << interpolation_name(kind);
    }
  }
}

/// Richardson extrapolation of central differences: (4·D(h/2) − D(h)) / 3, error O(h⁴).
Mat3 richardson_jacobian(const Lattice& lattice, const Vec3& p, double h) {
  auto central = [&](double step) {
    Mat3 j;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = step;
      j.col(a) = (lattice.apply(p + e) - lattice.apply(p - e)) / (2 * step);
    }
    return j;
  };
  return (4 * central(h / 2) - central(h)) / 3;
}

TEST(LatticeTest, jacobian_matches_richardson_differences) {
  // h = 1e-3: truncation O(h⁴) ~ 1e-12, rounding ε/h ~ 1e-13. The interpolants are piecewise
  // polynomials: points closer than 2h (model units, |a| ≈ 2) to a cell boundary in index
  // space, where the one-sided pieces differ, are skipped.
  constexpr double kStep = 1e-3;
  for (Kind kind : kAllKinds) {
    Lattice::Options o = skewed({4, 5, 3}, kind);
    o.points = jiggled(o, 0.25, 31);
    const Lattice lattice(o);
    const double lo = kind == Kind::bezier ? 0 : -0.7, hi = kind == Kind::bezier ? 1 : 1.7;
    int checked = 0;
    for (const Vec3& p : at_lattice_coordinates(o, lo, hi, 400, 33)) {
      const Vec3 x = lattice.index_coordinates(p);
      const Vec3 cells(3, 4, 2);
      bool near_boundary = false;
      for (int a = 0; a < 3; ++a) {
        const double to_integer = std::fabs(x[a] - std::round(x[a]));
        if (kind == Kind::bezier) {
          const double s = x[a] / cells[a];
          near_boundary = near_boundary || s < 0.01 || s > 0.99;
        } else {
          near_boundary = near_boundary || to_integer < 0.01;
        }
      }
      if (near_boundary) continue;
      const Mat3 exact = lattice.jacobian(p);
      const Mat3 fd = richardson_jacobian(lattice, p, kStep);
      EXPECT_LE((exact - fd).norm(), test::kFiniteDifferenceTolerance * exact.norm())
          << interpolation_name(kind) << " at " << p.transpose() << "\nexact\n"
          << exact << "\nrichardson\n"
          << fd;
      ++checked;
    }
    EXPECT_GE(checked, 250) << interpolation_name(kind);
  }
}

TEST(LatticeTest, inverse_round_trip_through_newton) {
  // Newton stops at a residual of 1e-12·(1 + |y|); with σ_min(J) ≳ 0.5 the preimage is as close.
  constexpr double kInverseTolerance = 1e-11;
  for (Kind kind : kAllKinds) {
    Lattice::Options o = skewed({4, 4, 4}, kind);
    o.points = jiggled(o, 0.15, 41);
    const MapWarp<Lattice> warp{Lattice(o)};
    const double lo = kind == Kind::bezier ? 0.02 : -0.5, hi = kind == Kind::bezier ? 0.98 : 1.5;
    for (const Vec3& p : at_lattice_coordinates(o, lo, hi, 200, 43)) {
      const std::optional<Vec3> back = warp.inverse_point(warp.apply_point(p));
      ASSERT_TRUE(back) << interpolation_name(kind) << " at " << p.transpose();
      EXPECT_LE((*back - p).norm(), kInverseTolerance * (1 + p.norm())) << interpolation_name(kind);
    }
  }
}

TEST(LatticeTest, check_domain_warns_where_the_lattice_folds) {
  for (Kind kind : kAllKinds) {
    Lattice::Options o = skewed({3, 3, 3}, kind);
    const Lattice undeformed(o);
    o.points = undeformed.reference();
    // The middle point pushed far past its neighbour along a₀: the cells between them turn
    // inside out. Point 1 sits there (index coordinates (1.5, 1, 1)); point 0 is far outside,
    // where nothing varies (J = I).
    o.points[13] += 6.0 * o.axes[0];
    const Lattice folded(o);
    PointMatrix p(2, 3);
    p.row(0) = (o.origin - 2.0 * (o.axes[0] + o.axes[1] + o.axes[2])).transpose();
    p.row(1) = (o.origin + 0.75 * o.axes[0] + 0.5 * o.axes[1] + 0.5 * o.axes[2]).transpose();
    EXPECT_EQ(undeformed.check_domain(test::view(p)).folded, 0u);
    const DomainReport r = folded.check_domain(test::view(p));
    EXPECT_EQ(r.folded, 1u) << interpolation_name(kind);
    EXPECT_LE(folded.jacobian(p.row(1).transpose()).determinant(), 0.0);
    EXPECT_EQ(r.first, 1u) << interpolation_name(kind);
    EXPECT_NE(r.what.find("det J <= 0"), std::string::npos) << r.what;
  }
}

TEST(LatticeTest, check_domain_counts_points_at_a_displaced_bezier_face) {
  Lattice::Options o = skewed({3, 3, 3}, Kind::bezier);
  o.points = Lattice(o).reference();
  o.points[0] += Vec3(0, 0, 0.1);  // a corner point: the faces through it are displaced
  const Lattice lattice(o);
  PointMatrix p(4, 3);
  const Vec3 centre = o.origin + 0.5 * (o.axes[0] + o.axes[1] + o.axes[2]);
  p.row(0) = centre.transpose();                                          // inside: no jump
  p.row(1) = (o.origin - 0.1 * o.axes[0] + 0.1 * o.axes[1]).transpose();  // at the s = 0 face
  p.row(2) = (o.origin - 3.0 * o.axes[0]).transpose();  // far outside: no neighbour
  p.row(3) = (o.origin + 1.1 * o.axes[0] + o.axes[1] + o.axes[2]).transpose();  // undisplaced
  const DomainReport r = lattice.check_domain(test::view(p));
  EXPECT_EQ(r.folded, 1u);
  EXPECT_EQ(r.first, 1u);
  EXPECT_NE(r.what.find("1 points just outside a displaced face"), std::string::npos) << r.what;
  // The 4-tap kinds are continuous: no such warning.
  o.interpolation = Kind::bspline;
  EXPECT_EQ(Lattice(o).check_domain(test::view(p)).folded, 0u);
}

TEST(LatticeTest, error_catalogue) {
  auto error_of = [](Lattice::Options o) -> std::string {
    try {
      Lattice l(std::move(o));
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  Lattice::Options o = skewed({2, 3, 4}, Kind::bspline);
  auto with = [&](auto change) {
    Lattice::Options c = o;
    change(c);
    return c;
  };
  EXPECT_EQ(error_of(with([](auto& c) { c.divisions[1] = 1; })),
            "<lattice>: divisions[1]: must be between 2 and 64, got 1");
  EXPECT_EQ(error_of(with([](auto& c) { c.divisions[2] = 65; })),
            "<lattice>: divisions[2]: must be between 2 and 64, got 65");
  EXPECT_EQ(error_of(with([](auto& c) { c.points.assign(5, Vec3::Zero()); })),
            "<lattice>: points: expected 24 points (divisions 2 x 3 x 4), got 5");
  const std::string dependent = error_of(with([](auto& c) { c.axes[2] = c.axes[0] + c.axes[1]; }));
  EXPECT_EQ(dependent.rfind("<lattice>: axes: the three axes must be linearly independent, got "
                            "det [a0 a1 a2] = ",
                            0),
            0u)
      << dependent;
  EXPECT_EQ(error_of(with([](auto& c) { c.axes[1] = Vec3::Zero(); })),
            "<lattice>: axes: the three axes must be linearly independent, got det [a0 a1 a2] = 0");
  EXPECT_EQ(error_of(with([](auto& c) { c.origin[0] = NAN; })),
            "<lattice>: origin: must be finite");
  EXPECT_EQ(error_of(with([](auto& c) { c.axes[1][2] = INFINITY; })),
            "<lattice>: axes[1]: must be finite");
  EXPECT_EQ(error_of(with([&](auto& c) {
              c.points = Lattice(o).reference();
              c.points[7][1] = NAN;
            })),
            "<lattice>: points[7]: must be finite");
}

}  // namespace
}  // namespace warpkit
