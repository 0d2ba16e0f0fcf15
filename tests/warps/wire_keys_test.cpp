// Issue 10 §1: twist, frames, radius and scale keys along a wire, against closed forms, the
// identity, an exact inverse, continuity, bind-once/deform-many and Richardson differences.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include "error_of.h"
#include "support/jacobian_checks.h"
#include "warpkit/core/errors.h"
#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

using test::error_of;

// Closed forms evaluated the same way up to rounding on unit-size data (a few rotations and a
// quadrature of the arc length, each good to ~1e-15).
constexpr double kTol = 1e-12;

KeyTrack linear(std::vector<Key> keys) { return KeyTrack(std::move(keys), KeyInterp::linear); }

/// A straight wire from (0,0,0) to (2,0,0), W = R unless given.
Wire straight(double radius, const Vec3& wb = Vec3(2, 0, 0)) {
  Wire w{Curve::polyline({Vec3(0, 0, 0), Vec3(2, 0, 0)}),
         Curve::polyline({Vec3(0, 0, 0), wb}), {}};
  w.options.radius = radius;
  return w;
}

/// Rotation of v about the x axis by angle a (the closed form of a roll about the straight R).
Vec3 roll_x(const Vec3& v, double a) {
  return Vec3(v.x(), std::cos(a) * v.y() - std::sin(a) * v.z(),
              std::sin(a) * v.y() + std::cos(a) * v.z());
}

std::vector<Vec3> random_points_near_x_axis(unsigned seed, int n, double radius) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0.05, 1.95), c(-radius, radius);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 p(x(rng), c(rng), c(rng));
    if (std::hypot(p.y(), p.z()) < radius) out.push_back(p);
  }
  return out;
}

TEST(WireKeysTest, straight_wire_twist_rolls_points_by_the_interpolated_angle) {
  // The candy wrapper: twist_keys [[0,0],[1,2π]], s = 1: a roll by ρ·F·2π·t* about R.
  for (double rotation : {1.0, 0.4}) {
    Wire w = straight(0.8);
    w.options.twist_keys = linear({{0, 0}, {1, 2 * M_PI}});
    w.options.rotation = rotation;
    const WireDeformer d({w});
    const std::vector<Vec3> pts = random_points_near_x_axis(3, 60, 0.8);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec3& p = pts[i];
      const double f = falloff(Falloff::smooth, std::hypot(p.y(), p.z()) / 0.8);
      const double t = p.x() / 2;
      EXPECT_LT((d.apply_point(p) - roll_x(p, rotation * f * 2 * M_PI * t)).norm(), kTol)
          << "point " << i << " rotation " << rotation;
    }
  }
}

TEST(WireKeysTest, twist_inverts_by_the_negated_keys) {
  // W = R, twist only: F (a distance) and t* (along R) are invariant under the roll, so the wire
  // with the negated keys undoes it exactly.
  Wire w = straight(0.8), back = straight(0.8);
  w.options.twist_keys = KeyTrack({{0, 0.3}, {0.4, -2.0}, {1, 7.0}}, KeyInterp::smooth);
  back.options.twist_keys = KeyTrack({{0, -0.3}, {0.4, 2.0}, {1, -7.0}}, KeyInterp::smooth);
  const WireDeformer d({w}), inverse({back});
  const std::vector<Vec3> pts = random_points_near_x_axis(5, 60, 0.8);
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_LT((inverse.apply_point(d.apply_point(pts[i])) - pts[i]).norm(), kTol) << "point " << i;
}

TEST(WireKeysTest, zero_twist_unit_radius_and_constant_scale_keys_are_the_plain_wire) {
  // Bit for bit: a roll of 0 is skipped, r·1 = r, s(t) = s.
  std::vector<Vec3> r = {Vec3(0, 0, 0), Vec3(0.6, 0.3, 0), Vec3(1.2, -0.2, 0.2), Vec3(1.9, 0, 0)};
  std::vector<Vec3> wp = r;
  for (Vec3& q : wp) q += Vec3(0.05, 0.2 * q.x(), -0.1);
  Wire plain{Curve::bspline(3, r), Curve::bspline(3, wp), {}};
  plain.options.radius = 0.6;
  plain.options.scale = 1.4;
  Wire keyed = plain;
  keyed.options.scale = 1;
  keyed.options.twist_keys = linear({{0, 0}, {1, 0}});
  keyed.options.radius_keys = KeyTrack({{0, 1}, {0.5, 1}}, KeyInterp::smooth);
  keyed.options.scale_keys = linear({{0.2, 1.4}});
  const WireDeformer a({plain}), b({keyed});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> c(-0.5, 2.4);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(c(rng), 0.4 * c(rng), 0.4 * c(rng));
    EXPECT_EQ(a.apply_point(p), b.apply_point(p)) << "point " << i;
  }
}

TEST(WireKeysTest, radius_keys_scale_the_influence_radius_at_t) {
  // R straight, W translated by h·e_z: p' = p + F·h·e_z with F = f(d / (r·k_r(t*))).
  Wire w = straight(0.5);
  w.deformed = Curve::polyline({Vec3(0, 0, 0.3), Vec3(2, 0, 0.3)});
  w.options.radius_keys = linear({{0, 1}, {1, 3}});
  const WireDeformer d({w});
  const std::vector<Vec3> pts = random_points_near_x_axis(7, 80, 1.4);
  int reached = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3& p = pts[i];
    const double distance = std::hypot(p.y(), p.z());
    const double k = 1 + 2 * (p.x() / 2), x = distance / (0.5 * k);
    const double f = falloff(Falloff::smooth, x);
    if (x >= 1) {
      EXPECT_EQ(d.apply_point(p), p) << "point " << i;  // beyond r·k_r(t*): not moved
    } else {
      reached += distance > 0.5;  // beyond the unkeyed radius
      EXPECT_LT((d.apply_point(p) - (p + f * Vec3(0, 0, 0.3))).norm(), kTol) << "point " << i;
    }
  }
  EXPECT_GT(reached, 5);
}

TEST(WireKeysTest, scale_keys_scale_the_offset_by_s_of_t) {
  Wire w = straight(0.8);
  w.options.scale_keys = linear({{0, 1}, {1, 3}});
  const WireDeformer d({w});
  const std::vector<Vec3> pts = random_points_near_x_axis(9, 60, 0.8);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3& p = pts[i];
    const double f = falloff(Falloff::smooth, std::hypot(p.y(), p.z()) / 0.8);
    const double s = 1 + 2 * (p.x() / 2);
    const Vec3 rp(p.x(), 0, 0);
    EXPECT_LT((d.apply_point(p) - (rp + (1 + (s - 1) * f) * (p - rp))).norm(), kTol)
        << "point " << i;
  }
}

TEST(WireKeysTest, rmf_roll_of_a_rotated_up_equals_the_same_constant_twist) {
  // R and W straight (their RMFs constant): deformed_up turned by α about t̂_W from the default
  // gives ψ = α everywhere, which a frame-tangent wire gives with constant twist keys α.
  const double alpha = 2.5;
  Wire framed = straight(0.9, Vec3(1.6, 0.8, 0.5));
  framed.options.frame = WireFrame::rmf;
  framed.options.up = Vec3(0, 0.3, 1);
  const Vec3 tr(1, 0, 0), tw = Vec3(1.6, 0.8, 0.5).normalized();
  const Vec3 nr = (Vec3(0, 0.3, 1) - Vec3(0, 0.3, 1).dot(tr) * tr).normalized();
  const Vec3 axis = tr.cross(tw).normalized();
  const double angle = std::atan2(tr.cross(tw).norm(), tr.dot(tw));
  const Vec3 default_up = Eigen::AngleAxisd(angle, axis) * nr;
  framed.options.deformed_up = Eigen::AngleAxisd(alpha, tw) * default_up;
  Wire keyed = straight(0.9, Vec3(1.6, 0.8, 0.5));
  keyed.options.twist_keys = linear({{0, alpha}});
  Wire plain_rmf = framed;
  plain_rmf.options.deformed_up.reset();
  Wire plain = keyed;
  plain.options.twist_keys.reset();
  const WireDeformer a({framed}), b({keyed}), c({plain_rmf}), e({plain});
  const std::vector<Vec3> pts = random_points_near_x_axis(13, 60, 0.9);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_LT((a.apply_point(pts[i]) - b.apply_point(pts[i])).norm(), kTol) << "point " << i;
    // The default deformed_up: ψ = 0, the plain wire.
    EXPECT_LT((c.apply_point(pts[i]) - e.apply_point(pts[i])).norm(), kTol) << "point " << i;
  }
}

TEST(WireKeysTest, rmf_of_a_planar_bend_adds_no_roll) {
  // R straight along x, W a planar arc in the xy plane: both RMFs keep N in (or normal to) the
  // plane and Rot(â, θ) turns about e_z, so ψ = 0: the rmf wire is the tangent wire.
  std::vector<Vec3> wp;
  for (int i = 0; i < 5; ++i) {
    const double a = 0.25 * i;
    wp.emplace_back(std::sin(a) * 2.0, 2.0 * (1 - std::cos(a)), 0);
  }
  std::vector<Vec3> rp;
  for (int i = 0; i < 5; ++i) rp.emplace_back(0.5 * i, 0, 0);
  Wire tangent{Curve::bspline(3, rp), Curve::bspline(3, wp), {}};
  tangent.options.radius = 0.7;
  Wire framed = tangent;
  framed.options.frame = WireFrame::rmf;
  framed.options.up = Vec3(0, 0.2, 1);
  const WireDeformer a({tangent}), b({framed});
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> x(0, 2), c(-0.6, 0.6);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p(x(rng), c(rng), c(rng));
    // Both frames come from the double-reflection table: good to ~1e-10 rad.
    EXPECT_LT((a.apply_point(p) - b.apply_point(p)).norm(), 1e-9) << "point " << i;
  }
}

/// W: the straight R wound onto a helix about the x axis, `turns` turns (rolling its RMF).
Wire helix_wire(double turns) {
  std::vector<Vec3> rp, wp;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const double s = 2.0 * i / (n - 1), a = 2 * M_PI * turns * s / 2;
    rp.emplace_back(s, 0, 0);
    wp.emplace_back(s, 0.25 * std::cos(a) - 0.25, 0.25 * std::sin(a));
  }
  Wire w{Curve::bspline(3, rp), Curve::bspline(3, wp), {}};
  w.options.radius = 0.6;
  w.options.frame = WireFrame::rmf;
  return w;
}

TEST(WireKeysTest, rmf_roll_past_pi_does_not_tear_the_mesh) {
  // A line of points beside R through a W whose frame rolls by several turns against R's: the
  // principal ψ wraps at ±π many times; the lifted ψ keeps p' Lipschitz along the line.
  const WireDeformer d({helix_wire(3)});
  const int n = 4000;
  PointMatrix line(n, 3), out(n, 3);
  for (int i = 0; i < n; ++i) line.row(i) = Vec3(2.0 * i / (n - 1), 0.15, 0.1).transpose();
  d.apply(ConstPointsView(line.data(), n, 3), PointsView(out.data(), n, 3));
  std::vector<Mat3> j(n);
  d.jacobian(ConstPointsView(line.data(), n, 3), j.data());
  const double step = 2.0 / (n - 1);
  for (int i = 1; i < n; ++i) {
    const double bound = std::max(j[i].norm(), j[i - 1].norm()) * step;
    // Twice the local Lipschitz bound: a tear (a jump of ψ by 2π) moves points by ~0.3.
    EXPECT_LE((out.row(i) - out.row(i - 1)).norm(), 2 * bound + 1e-12) << "between " << i - 1
                                                                        << " and " << i;
  }
}

/// Whether p's Richardson stencil sees one piece of the keys: no key t between the probes' t*.
bool stencil_within_keys(const WireDeformer& d, const Vec3& p, double h,
                         const std::vector<const KeyTrack*>& tracks) {
  PointMatrix probes(19, 3);
  probes.topRows(18) = test::richardson_probes(p, h);
  probes.row(18) = p.transpose();
  const Binding b = d.bind(ConstPointsView(probes.data(), 19, 3));
  double lo = INFINITY, hi = -INFINITY;
  for (const Influence& inf : b.influences) {
    lo = std::min(lo, inf.arc);
    hi = std::max(hi, inf.arc);
  }
  for (const KeyTrack* k : tracks)
    for (const Key& key : k->keys())
      if (key.t >= lo - 1e-9 && key.t <= hi + 1e-9) return false;
  return true;
}

Curve kind_curve(int kind) {
  const std::vector<Vec3> path = {Vec3(0, 0, 0),     Vec3(0.4, 0.35, 0.1), Vec3(0.9, 0, 0.2),
                                  Vec3(1.3, 0.3, 0), Vec3(1.8, -0.1, 0.1), Vec3(2.2, 0.2, 0),
                                  Vec3(2.6, 0, -0.1)};
  std::vector<Vec3> ring;
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6;
    ring.emplace_back(std::cos(a), std::sin(a), 0.15 * std::sin(2 * a));
  }
  switch (kind) {
    case 0:
      return Curve::polyline({path.begin(), path.begin() + 5});
    case 1:
      return Curve::bspline(3, path);
    case 2:
      return Curve::bspline(3, path, {}, {1, 0.7, 1.6, 0.9, 1.3, 0.8, 1});
    case 3:
      return Curve::bspline(3, ring, {}, {}, true);
    default:
      return Curve::polyline({ring[0], ring[2], ring[3], ring[5]}, true);
  }
}

TEST(WireKeysJacobianTest, matches_differences_with_keys_and_frames) {
  double worst = 0;
  const char* kinds[] = {"polyline", "bspline", "rational", "closed_bspline", "closed_polyline"};
  for (int kind = 0; kind < 5; ++kind) {
    const Curve R = kind_curve(kind);
    std::mt19937 rng(5 + kind);
    std::uniform_real_distribution<double> c(-0.15, 0.15);
    std::vector<Vec3> wp = R.points();
    for (Vec3& q : wp) q += Vec3(c(rng), c(rng), c(rng));
    for (int variant = 0; variant < 4; ++variant) {
      Wire w{R, R.with_points(wp), {}};
      w.options.radius = 0.4;
      w.options.rotation = variant == 3 ? 0.6 : 1.0;
      w.options.twist_keys = KeyTrack({{0.1, -1}, {0.6, 2.5}, {0.9, 0.5}}, KeyInterp::smooth);
      if (variant >= 1) w.options.frame = WireFrame::rmf;
      if (variant == 2) {
        w.options.radius_keys = KeyTrack({{0.2, 1.3}, {0.7, 0.6}}, KeyInterp::smooth);
        w.options.scale_keys = KeyTrack({{0.3, 0.5}, {0.8, 1.8}}, KeyInterp::smooth);
      }
      if (variant == 3) w.options.scale_keys = linear({{0.0, 1.7}, {1.0, 0.6}});
      const WireDeformer d({w});
      std::vector<const KeyTrack*> tracks = {&*w.options.twist_keys};
      if (w.options.radius_keys) tracks.push_back(&*w.options.radius_keys);
      if (w.options.scale_keys) tracks.push_back(&*w.options.scale_keys);
      std::mt19937 prng(17);
      std::uniform_real_distribution<double> u(R.begin(), R.end()), unit(0, 1);
      std::normal_distribution<double> g;
      int checked = 0, total = 0;
      for (int i = 0; i < 50; ++i) {
        const Vec3 dir = Vec3(g(prng), g(prng), g(prng)).normalized();
        const Vec3 p = R.point(u(prng)) + 0.35 * unit(prng) * dir;
        ++total;
        const double h = test::richardson_step(d, p);
        if (!test::stencil_break(d, p, h).empty() || !stencil_within_keys(d, p, h, tracks))
          continue;
        ++checked;
        const double e = test::jacobian_error(d, p, h);
        worst = std::max(worst, e);
        EXPECT_LE(e, test::kJacobianTolerance)
            << kinds[kind] << " variant " << variant << ": point " << i << " = " << p.transpose()
            << "\nclosed form\n"
            << d.jacobian_point(p) << "\ndifferences\n"
            << test::richardson_jacobian(d, p, h);
      }
      EXPECT_GE(checked, total / 3) << kinds[kind] << " variant " << variant;
    }
  }
  std::cout << "[ worst relative Jacobian error " << worst << " ]\n";
}

TEST(WireKeysTest, deform_time_fields_keep_the_binding_and_bind_time_fields_refuse_it) {
  Wire w = helix_wire(0.5);
  w.options.twist_keys = linear({{0, 0}, {1, 1}});
  const WireDeformer d({w});
  PointMatrix pts(50, 3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0, 2), c(-0.4, 0.4);
  for (int i = 0; i < 50; ++i) pts.row(i) = Vec3(x(rng), c(rng), c(rng)).transpose();
  const ConstPointsView view(pts.data(), 50, 3);
  const Binding b = d.bind(view);
  // Twist keys, scale keys, deformed_up: the same fingerprint, and deforming the old binding
  // gives what the new deformer gives from scratch.
  Wire changed = w;
  changed.options.twist_keys = linear({{0, 2}, {1, -3}});
  changed.options.scale_keys = linear({{0, 0.5}, {1, 2}});
  changed.options.deformed_up = Vec3(0.2, 1, 0.3);
  const WireDeformer e({changed});
  EXPECT_EQ(d.bind_fingerprint(), e.bind_fingerprint());
  PointMatrix out(50, 3), fresh(50, 3);
  e.deform(b, PointsView(out.data(), 50, 3));
  e.apply(view, PointsView(fresh.data(), 50, 3));
  for (int i = 0; i < 50; ++i) EXPECT_EQ(out.row(i), fresh.row(i)) << "point " << i;
  // set_deformed rebuilds W's frame: the old binding stays valid.
  WireDeformer moved({w});
  const Curve w2 = helix_wire(1.5).deformed;
  moved.set_deformed(0, w2);
  Wire w2wire = w;
  w2wire.deformed = w2;
  moved.deform(b, PointsView(out.data(), 50, 3));
  WireDeformer(std::vector<Wire>{w2wire}).apply(view, PointsView(fresh.data(), 50, 3));
  for (int i = 0; i < 50; ++i) EXPECT_EQ(out.row(i), fresh.row(i)) << "point " << i;
  // Radius keys, frame and up are bind-time.
  for (int field = 0; field < 3; ++field) {
    Wire other = w;
    if (field == 0) other.options.radius_keys = linear({{0, 1}, {1, 1.5}});
    if (field == 1) other.options.frame = WireFrame::tangent;
    if (field == 2) other.options.up = Vec3(0, 0, 1);
    EXPECT_NE(WireDeformer({other}).bind_fingerprint(), d.bind_fingerprint()) << "field " << field;
    EXPECT_THROW(WireDeformer({other}).deform(b, PointsView(out.data(), 50, 3)), Error)
        << "field " << field;
  }
  // Adding or removing twist keys keeps the binding: t* is cached by every binding.
  Wire bare = w;
  bare.options.twist_keys.reset();
  EXPECT_EQ(WireDeformer({bare}).bind_fingerprint(), d.bind_fingerprint());
  bare.options.frame = WireFrame::tangent;
  Wire keyed = bare;
  keyed.options.twist_keys = linear({{0, 0}, {1, 4}});
  keyed.options.scale_keys = linear({{0, 2}});
  const WireDeformer plain({bare}), twisted({keyed});
  EXPECT_EQ(plain.bind_fingerprint(), twisted.bind_fingerprint());
  twisted.deform(plain.bind(view), PointsView(out.data(), 50, 3));
  twisted.apply(view, PointsView(fresh.data(), 50, 3));
  for (int i = 0; i < 50; ++i) EXPECT_EQ(out.row(i), fresh.row(i)) << "point " << i;
}

TEST(WireKeysTest, invalid_fields_give_located_errors) {
  auto error = [](const std::function<void(WireOptions&)>& edit) {
    Wire w = straight(0.5);
    edit(w.options);
    return error_of([&] { WireDeformer d({w}); });
  };
  EXPECT_EQ(error([](WireOptions& o) { o.radius_keys = linear({{0, 1}, {1, 0}}); }),
            "<wires>: wires[0].radius_keys[1][1]: must be > 0, got 0");
  EXPECT_EQ(error([](WireOptions& o) {
              o.scale = 2;
              o.scale_keys = linear({{0, 1}});
            }),
            "<wires>: wires[0].scale_keys: cannot be given with scale (scale_keys replaces it)");
  EXPECT_EQ(error([](WireOptions& o) { o.up = Vec3(0, 1, 0); }),
            "<wires>: wires[0].up: is only used with \"frame\": \"rmf\"");
  EXPECT_EQ(error([](WireOptions& o) { o.deformed_up = Vec3(0, 1, 0); }),
            "<wires>: wires[0].deformed_up: is only used with \"frame\": \"rmf\"");
  EXPECT_EQ(error([](WireOptions& o) {
              o.frame = WireFrame::rmf;
              o.up = Vec3(1, 0.01, 0);
            }),
            "<wires>: wires[0].up: nearly parallel to the curve's start tangent (|up·T0| = "
            "0.9999500037496877 > 0.999)");
  EXPECT_EQ(error([](WireOptions& o) {
              o.frame = WireFrame::rmf;
              o.deformed_up = Vec3(0, 0, 0);
            }),
            "<wires>: wires[0].deformed_up: must not be zero");
}

}  // namespace
}  // namespace warpkit
