// Rig-level bind once, deform many (issue 9 §2): which stages a deform rebinds, and that a
// binding deforms exactly as a fresh apply does.
#include <gtest/gtest.h>

#include "support/rig_checks.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

using test::same_bits;
using test::view_of;

const char* kRig = R"({"deformers": [
  {"type": "twist", "name": "spin", "axis": "z", "rate": 0.5},
  {"type": "wires", "name": "a", "wires": [{"radius": 0.8,
   "reference": {"type": "bspline", "points": [[-1, 0, 0], [-0.3, 0.2, 0], [0.3, -0.2, 0], [1, 0, 0]]},
   "deformed": {"type": "bspline", "points": [[-1, 0, 0.2], [-0.3, 0.5, 0], [0.3, -0.2, 0.3], [1, 0, 0]]}}]},
  {"type": "bend", "name": "curl", "axis": "x", "toward": "y", "rate": 0.3},
  {"type": "points", "name": "b", "reference": [[0, 0.5, 0]], "deformed": [[0, 0.8, 0.1]], "radius": 0.7}]})";

struct Fixture {
  Rig rig = parse_rig(kRig, "rig.json");
  PointMatrix rest = test::points_around(rig, 500, 11);
  RigBinding binding = bind(rig, view_of(rest));
  PointMatrix out = PointMatrix(rest.rows(), 3);

  PointsView view() { return PointsView(out.data(), out.rows(), 3); }
  /// deform through the binding equals a fresh apply of the rig, bit for bit.
  void expect_fresh() {
    PointMatrix fresh(rest.rows(), 3);
    rig.apply(view_of(rest), PointsView(fresh.data(), fresh.rows(), 3));
    EXPECT_TRUE(same_bits(out.data(), fresh.data(), static_cast<std::size_t>(3 * out.rows())));
  }
};

TEST(RigBindingTest, bind_binds_each_bound_stage_once) {
  Fixture f;
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{1, 3}));
  deform(f.rig, f.binding, f.view());
  EXPECT_TRUE(f.binding.rebound.empty());
  f.expect_fresh();
}

TEST(RigBindingTest, moving_only_w_of_the_last_wires_stage_rebinds_nothing) {
  Fixture f;
  auto& wires = dynamic_cast<WireDeformer&>(f.rig.warp(1));
  wires.set_deformed(0, wires.wire(0).deformed.with_points(
                            {{-1, 0, 0}, {-0.3, 0.9, 0.2}, {0.3, -0.6, 0.3}, {1, 0.1, 0}}));
  deform(f.rig, f.binding, f.view());
  // Stage 1 keeps its binding; stage 3's input moved with W, so it (and only it) is rebound.
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{3}));
  f.expect_fresh();
  // The same through set_parameter (a new warp object with the same bind fingerprint).
  set_parameter(f.rig, 3, "deformed[0]", "[0, 0.9, 0.2]");
  deform(f.rig, f.binding, f.view());
  EXPECT_TRUE(f.binding.rebound.empty());
  f.expect_fresh();
}

TEST(RigBindingTest, changing_a_twist_before_a_wires_stage_rebinds_that_stage_and_what_follows) {
  Fixture f;
  set_parameter(f.rig, 0, "rate", "0.9");
  deform(f.rig, f.binding, f.view());
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{1, 3}));
  f.expect_fresh();
  // The bend between the two bound stages: only the stage after it.
  set_parameter(f.rig, 2, "rate", "0.1");
  deform(f.rig, f.binding, f.view());
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{3}));
  f.expect_fresh();
  // A stage after the last bound one rebinds nothing.
  f.rig.push_back(std::make_shared<MapWarp<Twist>>(Twist({Axis::x, Vec3::Zero(), 0.2, {}})));
  deform(f.rig, f.binding, f.view());
  set_parameter(f.rig, 4, "rate", "0.4");
  deform(f.rig, f.binding, f.view());
  EXPECT_TRUE(f.binding.rebound.empty());
  f.expect_fresh();
}

TEST(RigBindingTest, a_bind_time_change_rebinds) {
  Fixture f;
  set_parameter(f.rig, 1, "wires[0].radius", "0.5");
  deform(f.rig, f.binding, f.view());
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{1, 3}));
  f.expect_fresh();
  set_parameter(f.rig, 3, "falloff", "\"wyvill\"");
  deform(f.rig, f.binding, f.view());
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{3}));
  f.expect_fresh();
}

TEST(RigBindingTest, muting_and_adding_stages) {
  Fixture f;
  f.rig.set_enabled(0, false);
  deform(f.rig, f.binding, f.view());
  EXPECT_EQ(f.binding.rebound, (std::vector<std::size_t>{1, 3}));
  f.expect_fresh();
  f.rig.push_back(std::make_shared<MapWarp<Twist>>(Twist({Axis::x, Vec3::Zero(), 0.2, {}})));
  deform(f.rig, f.binding, f.view());
  EXPECT_TRUE(f.binding.rebound.empty());
  f.expect_fresh();
}

// The rig's Jacobian through the binding equals the chain rule done by hand: each stage's own
// Warp::jacobian at the points that stage receives, multiplied in stage order.
TEST(RigBindingTest, jacobians_through_the_binding_are_the_chain_of_the_stages) {
  Fixture f;
  const std::size_t n = static_cast<std::size_t>(f.rest.rows());
  std::vector<Mat3> through(n), chained(n, Mat3::Identity()), stage(n);
  deform(f.rig, f.binding, f.view(), through.data());
  PointMatrix p = f.rest;
  for (std::size_t s = 0; s < f.rig.size(); ++s) {
    const Warp& w = f.rig.warp(s);
    w.jacobian(view_of(p), stage.data());
    for (std::size_t i = 0; i < n; ++i) chained[i] = stage[i] * chained[i];
    PointMatrix next(p.rows(), 3);
    w.apply(view_of(p), PointsView(next.data(), next.rows(), 3));
    p = next;
  }
  // Same products in the same order: equal up to the rounding of one fused product.
  constexpr double kRounding = 1e-13;
  for (std::size_t i = 0; i < n; ++i)
    ASSERT_LE((through[i] - chained[i]).norm(), kRounding * (1 + chained[i].norm()))
        << "point " << i;
}

TEST(RigBindingTest, wrong_output_size_and_aliasing_are_errors) {
  Fixture f;
  PointMatrix small(3, 3);
  EXPECT_THROW(deform(f.rig, f.binding, PointsView(small.data(), 3, 3)), Error);
  EXPECT_THROW(
      deform(f.rig, f.binding, PointsView(f.binding.rest.data(), f.binding.rest.rows(), 3)), Error);
}

// A binding made by another deformer with as many wires but fewer spans is refused before any
// read (issue 9: it was read out of bounds), in every build type.
TEST(RigBindingTest, a_foreign_binding_is_a_clear_error) {
  const Curve r4 = Curve::polyline({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
  const Curve r2 = Curve::polyline({{0, 0, 0}, {3, 0, 0}});
  const WireDeformer many({Wire{r4, r4, {}}}), few({Wire{r2, r2, {}}});
  const Vec3 p(2.8, 0.3, 0);
  const Binding b = many.bind(ConstPointsView(p.data(), 1, 3));
  Vec3 q;
  try {
    few.deform(b, PointsView(q.data(), 1, 3));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "deform: the binding was made by another deformer, or before a change of this "
              "one's reference set, radius, falloff or mode: bind again");
  }
  EXPECT_NE(many.bind_fingerprint(), few.bind_fingerprint());
  // Equal bind-time state (another W), equal fingerprints: the binding is valid for it.
  const WireDeformer same(
      {Wire{r4, r4.with_points({{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 0, 1}}), {}}});
  EXPECT_EQ(many.bind_fingerprint(), same.bind_fingerprint());
  EXPECT_NO_THROW(same.deform(b, PointsView(q.data(), 1, 3)));
}

}  // namespace
}  // namespace warpkit
