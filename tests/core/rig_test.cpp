#include "warpkit/core/rig.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "support/jacobian_checks.h"
#include "support/warp_checks.h"
#include "warpkit/warps/barr.h"

namespace warpkit {
namespace {

TEST(RigTest, empty_rig_is_identity_bit_for_bit) {
  const Rig rig;
  const double xyz[6] = {0.1, -2.5, 3e-300, 1e300, 0.0, -0.0};
  double out[6];
  rig.apply(points_view(xyz, 2), points_view(out, 2));
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(std::memcmp(&xyz[i], &out[i], sizeof(double)), 0) << "index " << i;
  Mat3 j[2];
  rig.jacobian(points_view(xyz, 2), j);
  EXPECT_TRUE(j[0].isIdentity(0.0));
}

/// A twist about z and a bend along z toward x, which do not commute.
struct TwistAndBend {
  std::shared_ptr<MapWarp<Twist>> twist;
  std::shared_ptr<MapWarp<Bend>> bend;
  TwistAndBend() {
    Twist::Options t;
    t.rate = 1.3;
    Bend::Options b;
    b.rate = 0.6;
    b.toward = Axis::x;
    twist = std::make_shared<MapWarp<Twist>>(Twist(t));
    bend = std::make_shared<MapWarp<Bend>>(Bend(b));
  }
};

TEST(RigTest, jacobian_is_the_chain_rule_in_stage_order) {
  // Twist then bend: J = J_bend(twist(p))·J_twist(p) differs from J_twist(bend(p))·J_bend(p) and
  // from J_twist(p)·J_bend(twist(p)). Compared with Richardson differences of the composed map
  // (independent of every stage's Jacobian).
  const TwistAndBend warps;
  const auto& twist = warps.twist;
  const auto& bend = warps.bend;
  const Rig rig({twist, bend});
  const PointMatrix pts = test::random_points(40, -0.8, 0.8, 3);
  std::vector<Mat3> j(static_cast<std::size_t>(pts.rows()));
  rig.jacobian(test::view(pts), j.data());
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    const Vec3 p = pts.row(i).transpose();
    const Mat3 oracle = test::richardson_jacobian(rig, p);
    const Mat3& ji = j[static_cast<std::size_t>(i)];
    EXPECT_LE((ji - oracle).norm() / std::max(1.0, ji.norm()), test::kJacobianTolerance)
        << "point " << i;
    // The other order is measurably wrong: the test can tell them apart.
    const Mat3 swapped = twist->jacobian_point(bend->apply_point(p)) * bend->jacobian_point(p);
    EXPECT_GT((swapped - oracle).norm(), 1e-3) << "point " << i;
  }
}

TEST(RigTest, jacobians_of_muted_stages_are_those_of_the_stages_that_run) {
  // The first stage that runs writes its Jacobians in place and later ones are chained (in
  // parallel blocks); with none running every point's Jacobian is I. Against each warp's own
  // jacobian_point (not the rig's passes), over more points than one pass block (65,536).
  const TwistAndBend warps;  // named members: clang 14 cannot capture structured bindings
  const auto& twist = warps.twist;
  const auto& bend = warps.bend;
  const PointMatrix pts = test::random_points(70'001, -0.8, 0.8, 5);
  const std::size_t n = static_cast<std::size_t>(pts.rows());
  std::vector<Mat3> j(n, Mat3::Constant(7.0));  // garbage the rig must overwrite
  Rig rig({twist, bend});
  const auto expect = [&](const auto& oracle) {
    for (std::size_t i = 0; i < n; i += 97) {
      const Vec3 p = pts.row(static_cast<Eigen::Index>(i)).transpose();
      const Mat3 o = oracle(p);
      ASSERT_LE((j[i] - o).norm(), 1e-14 * (1 + o.norm())) << "point " << i;
    }
  };
  rig.jacobian(test::view(pts), j.data());  // both run: the chain
  expect([&](const Vec3& p) {
    return Mat3(bend->jacobian_point(twist->apply_point(p)) * twist->jacobian_point(p));
  });
  rig.set_enabled(1, false);  // the first alone: its own Jacobian, nothing chained
  std::fill(j.begin(), j.end(), Mat3::Constant(7.0));
  rig.jacobian(test::view(pts), j.data());
  expect([&](const Vec3& p) { return twist->jacobian_point(p); });
  rig.set_enabled(1, true);  // the second alone, written in place though it is stage 1
  rig.set_enabled(0, false);
  std::fill(j.begin(), j.end(), Mat3::Constant(7.0));
  rig.jacobian(test::view(pts), j.data());
  expect([&](const Vec3& p) { return bend->jacobian_point(p); });
  rig.set_enabled(1, false);
  std::fill(j.begin(), j.end(), Mat3::Constant(7.0));
  rig.jacobian(test::view(pts), j.data());
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(j[i].isIdentity(0.0)) << "point " << i;
}

}  // namespace
}  // namespace warpkit
