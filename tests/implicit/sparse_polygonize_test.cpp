// The sparse polygoniser against its oracle, the dense path (PolygonizeOptions::dense): the same
// vertices in the same order to 1e-12 and the same triangles, on the demo scene and on scenes
// with every primitive, CSG operation and warp; and its bounds (Field::lipschitz,
// inverse_bound) against brute force on random point pairs.
#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "implicit/test_warps.h"
#include "warpkit/core/rig.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/implicit/warp_bounds.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit::implicit {
namespace {

// The issue's contract: sparse vertices equal the dense ones to 1e-12 (model units). Both
// evaluate each sample by the same per-point code, so they agree bit for bit in practice.
constexpr double same_vertex_tolerance = 1e-12;
// Lipschitz checks: |f(x) − f(y)| ≤ L·|x − y| up to the rounding of f (unit-scale scenes).
constexpr double lipschitz_rounding = 1e-12;
// Random point pairs per bound check, at distances from 1e-3 to 1 (the slopes at all scales).
constexpr int pairs_per_check = 4000;

void expect_same_mesh(const PolygonizeResult& sparse, const PolygonizeResult& dense, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(dense.stats.sparse);
  ASSERT_EQ(sparse.mesh.positions.rows(), dense.mesh.positions.rows());
  ASSERT_EQ(sparse.mesh.triangles.size(), dense.mesh.triangles.size());
  for (Eigen::Index i = 0; i < dense.mesh.positions.rows(); ++i)
    for (int a = 0; a < 3; ++a)
      ASSERT_NEAR(sparse.mesh.positions(i, a), dense.mesh.positions(i, a), same_vertex_tolerance)
          << "vertex " << i << " coordinate " << a;
  for (std::size_t t = 0; t < dense.mesh.triangles.size(); ++t)
    ASSERT_EQ(sparse.mesh.triangles[t], dense.mesh.triangles[t]) << "triangle " << t;
  for (Eigen::Index i = 0; i < dense.mesh.normals.rows(); ++i)
    ASSERT_NEAR((sparse.mesh.normals.row(i) - dense.mesh.normals.row(i)).norm(), 0.0, same_vertex_tolerance)
        << "normal " << i;
  EXPECT_EQ(sparse.stats.no_preimage, dense.stats.no_preimage);
  EXPECT_EQ(sparse.stats.unconverged, dense.stats.unconverged);
  EXPECT_EQ(sparse.stats.boundary_edges, dense.stats.boundary_edges);
  EXPECT_EQ(dense.stats.evaluated_samples,
            static_cast<std::size_t>(dense.stats.cells[0] + 1) * (dense.stats.cells[1] + 1) * (dense.stats.cells[2] + 1));
}

// The many small comparisons run on one thread: under `ctest -j2` two OpenMP teams of two
// spin-wait at every region's barrier on two cores (a fivefold wall time). The demo scene and
// the thread test below run on all threads.
class OneThread {
 public:
#ifdef _OPENMP
  OneThread() : before_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(before_); }

 private:
  int before_;
#endif
};

PolygonizeOptions options_at(int resolution, bool dense) {
  PolygonizeOptions o;
  o.resolution = resolution;
  o.dense = dense;
  o.measure_deviation = false;
  return o;
}

// Sparse and dense, plain (warp null) or warped in `mode`; returns the sparse result.
PolygonizeResult compare(const FieldPtr& f, const std::shared_ptr<const Warp>& warp, const std::string& what,
                         int resolution = 32, PolygonizeMode mode = PolygonizeMode::field,
                         std::optional<Bounds> bounds = std::nullopt) {
  PolygonizeOptions sparse = options_at(resolution, false), dense = options_at(resolution, true);
  sparse.mode = dense.mode = mode;
  sparse.bounds = dense.bounds = bounds;
  const PolygonizeResult s = warp ? polygonize(f, warp, sparse) : polygonize(*f, sparse);
  const PolygonizeResult d = warp ? polygonize(f, warp, dense) : polygonize(*f, dense);
  expect_same_mesh(s, d, what);
  EXPECT_GT(d.mesh.triangles.size(), 0u) << what;
  return s;
}

// One of every primitive and composite, each crossing the others' neighbourhood.
std::vector<std::pair<std::string, FieldPtr>> scenes() {
  auto sphere = std::make_shared<Sphere>(Vec3(0.1, -0.2, 0.3), 0.9);
  auto ellipsoid = std::make_shared<Ellipsoid>(Vec3(0, 0.1, 0), Vec3(1.1, 0.6, 0.4));
  auto box = std::make_shared<Box>(Vec3(0, 0, 0), Vec3(1, 1.6, 0.8), 0.12);
  auto torus = std::make_shared<Torus>(Vec3(0, 0, 0.1), Vec3(0.2, 1, 0.3), 0.8, 0.25);
  auto cylinder = std::make_shared<Cylinder>(Vec3(0, 0, 0), Vec3(1, 0, 0.2), 0.3, 2.0);
  auto capsule = std::make_shared<Capsule>(Vec3(-0.7, -0.4, 0), Vec3(0.6, 0.5, 0.2), 0.3);
  auto blob = std::make_shared<Blob>(std::vector<Vec3>{Vec3(-0.4, 0, 0), Vec3(0.4, 0.1, 0), Vec3(0, 0.5, 0.3)},
                                     std::vector<double>{0.8, 0.7, 0.5}, 0.5);
  auto plane = std::make_shared<Plane>(Vec3(0.3, 1, 0.2), 0.1);
  auto transform = std::make_shared<Transform>(box, Vec3(0.1, 0.2, -0.1), Vec3(1, 1, 0), 0.6, 0.8);
  return {
      {"sphere", sphere},
      {"ellipsoid", ellipsoid},
      {"box", box},
      {"torus", torus},
      {"cylinder", cylinder},
      {"capsule", capsule},
      {"blob", blob},
      {"transform", transform},
      {"union", std::make_shared<Csg>(CsgOperation::union_, std::vector<FieldPtr>{sphere, cylinder})},
      {"smooth union", std::make_shared<Csg>(CsgOperation::union_, std::vector<FieldPtr>{box, torus, capsule}, 0.2)},
      {"intersection", std::make_shared<Csg>(CsgOperation::intersection, std::vector<FieldPtr>{sphere, plane})},
      {"smooth intersection",
       std::make_shared<Csg>(CsgOperation::intersection, std::vector<FieldPtr>{ellipsoid, box}, 0.15)},
      {"difference", std::make_shared<Csg>(CsgOperation::difference, std::vector<FieldPtr>{box, cylinder, sphere})},
      {"smooth difference", std::make_shared<Csg>(CsgOperation::difference, std::vector<FieldPtr>{blob, capsule}, 0.1)},
  };
}

std::shared_ptr<const Warp> twist_y(double rate, AxisRange range = {}) {
  Twist::Options o;
  o.axis = Axis::y;
  o.rate = rate;
  o.range = range;
  o.origin = Vec3(0.05, 0, -0.1);
  return std::make_shared<MapWarp<Twist>>(Twist(o));
}

std::shared_ptr<const Warp> taper_z(double rate, AxisRange range = {}) {
  Taper::Options o;
  o.axis = Axis::z;
  o.rate = rate;
  o.range = range;
  return std::make_shared<MapWarp<Taper>>(Taper(o));
}

std::shared_ptr<const Warp> shear_x_by_z(double rate, AxisRange range = {}) {
  Shear::Options o;
  o.axis = Axis::z;
  o.direction = Axis::x;
  o.rate = rate;
  o.range = range;
  return std::make_shared<MapWarp<Shear>>(Shear(o));
}

std::shared_ptr<const Warp> bend_z(double rate) {
  Bend::Options o;
  o.axis = Axis::z;
  o.toward = Axis::x;
  o.rate = rate;
  o.range = {-0.8, 0.8};
  return std::make_shared<MapWarp<Bend>>(Bend(o));
}

std::shared_ptr<const Rig> stack() {
  auto rig = std::make_shared<Rig>();
  rig->push_back(std::const_pointer_cast<Warp>(taper_z(0.3, {-1, 1})));
  rig->push_back(std::const_pointer_cast<Warp>(shear_x_by_z(0.4, {-0.5, 0.5})));
  rig->push_back(std::const_pointer_cast<Warp>(twist_y(1.1, {-0.6, 0.6})));
  return rig;
}

// The demo's implicit scene and rig (apps/warpkit/cmd_demo.cpp, kImplicitScene/kImplicitTwist).
constexpr const char* demo_scene = R"({"field": {"type": "difference", "blend": 0.06, "children": [
  {"type": "box", "center": [0, 0, 0], "size": [1, 3, 1], "rounding": 0.12},
  {"type": "cylinder", "center": [0, 0.9, 0], "axis": [1, 0, 0], "radius": 0.28, "height": 2},
  {"type": "cylinder", "center": [0, 0, 0], "axis": [0, 0, 1], "radius": 0.28, "height": 2},
  {"type": "cylinder", "center": [0, -0.9, 0], "axis": [1, 0, 0], "radius": 0.28, "height": 2}]}})";

std::shared_ptr<const Warp> demo_twist() {
  Twist::Options o;
  o.axis = Axis::y;
  o.rate = 0.9;
  o.range = {-1.5, 1.5};
  auto rig = std::make_shared<Rig>();
  rig->push_back(std::make_shared<MapWarp<Twist>>(Twist(o)));
  return rig;
}

TEST(SparsePolygonizeTest, demo_scene_is_the_dense_mesh_from_a_fraction_of_the_samples) {
  const FieldPtr f = parse_scene(demo_scene, "demo").field;
  const PolygonizeResult s = compare(f, demo_twist(), "demo", 96);
  EXPECT_TRUE(s.stats.sparse);
  const double total = (s.stats.cells[0] + 1.0) * (s.stats.cells[1] + 1.0) * (s.stats.cells[2] + 1.0);
  // A narrow band: at 96 cells the band of leaf blocks is well under half the grid.
  EXPECT_LT(static_cast<double>(s.stats.evaluated_samples), 0.5 * total);
  EXPECT_GT(s.stats.tested_blocks, 0u);
  EXPECT_EQ(s.stats.boundary_edges, 0u);
}

TEST(SparsePolygonizeTest, every_primitive_and_csg_operation_plain_and_twisted) {
  const OneThread one_thread;
  for (const auto& [name, f] : scenes()) {
    // The plane-cut intersection is bounded; every scene is gridded over its own padded box.
    const PolygonizeResult plain = compare(f, nullptr, name, 24);
    EXPECT_TRUE(plain.stats.sparse) << name;
    EXPECT_LT(plain.stats.evaluated_samples, 27u * 27 * 27) << name;
    compare(f, twist_y(1.3), name + " twisted", 24);
  }
}

TEST(SparsePolygonizeTest, every_bounded_warp_and_a_rig_of_them) {
  const OneThread one_thread;
  const FieldPtr f = scenes()[9].second;  // smooth union of box, torus, capsule
  struct Case {
    std::string name;
    std::shared_ptr<const Warp> warp;
  };
  const std::vector<Case> cases = {
      {"twist", twist_y(2.0)},
      {"twist in a range", twist_y(2.5, {-0.3, 0.4})},
      {"taper", taper_z(0.4)},
      {"taper in a range", taper_z(-0.6, {-0.5, 0.5})},
      {"shear", shear_x_by_z(0.8)},
      {"shear in a range", shear_x_by_z(-1.2, {-0.2, 0.3})},
      {"rig", stack()},
  };
  for (const Case& c : cases) {
    const PolygonizeResult s = compare(f, c.warp, c.name, 36);
    EXPECT_TRUE(s.stats.sparse) << c.name;
    compare(f, c.warp, c.name + " (mesh mode)", 28, PolygonizeMode::mesh);
  }
}

TEST(SparsePolygonizeTest, taper_through_zero_counts_the_same_samples_without_preimage) {
  const OneThread one_thread;
  // s = 1 + 1.2·z reaches 0 at z = −0.83, inside the box: no preimage below it, where the
  // blocks cannot be bounded and are evaluated.
  const FieldPtr f = std::make_shared<Box>(Vec3::Zero(), Vec3(1, 1, 2.4), 0.1);
  const Bounds box{Vec3(-1, -1, -1.4), Vec3(1, 1, 1.4)};
  const PolygonizeResult s = compare(f, taper_z(1.2), "taper through 0", 32, PolygonizeMode::field, box);
  EXPECT_TRUE(s.stats.sparse);
  EXPECT_GT(s.stats.no_preimage, 0u);
}

TEST(SparsePolygonizeTest, falls_back_to_dense_where_no_bound_is_known) {
  const OneThread one_thread;
  const FieldPtr f = scenes()[2].second;
  // Bend: no inverse bound; a test-local warp; a weighted rig stage (inverted by Newton).
  auto weighted = std::make_shared<Rig>();
  weighted->push_back(std::const_pointer_cast<Warp>(twist_y(1.0)));
  StageWeight half;
  half.value = 0.5;
  weighted->set_weight(0, half);
  const std::vector<std::pair<std::string, std::shared_ptr<const Warp>>> warps = {
      {"bend", bend_z(0.6)}, {"test twist", test::make_warp(test::TwistZ{1.0})}, {"weighted", weighted}};
  for (const auto& [name, warp] : warps) {
    const PolygonizeResult s = compare(f, warp, name, 12);
    EXPECT_FALSE(s.stats.sparse) << name;
  }
}

TEST(SparsePolygonizeTest, output_is_the_same_on_one_and_two_threads) {
#ifdef _OPENMP
  const FieldPtr f = parse_scene(demo_scene, "demo").field;
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const PolygonizeResult one = polygonize(f, demo_twist(), options_at(64, false));
  omp_set_num_threads(2);
  const PolygonizeResult two = polygonize(f, demo_twist(), options_at(64, false));
  omp_set_num_threads(before);
  ASSERT_EQ(one.mesh.positions.rows(), two.mesh.positions.rows());
  ASSERT_EQ(one.mesh.triangles, two.mesh.triangles);
  for (Eigen::Index i = 0; i < one.mesh.positions.rows(); ++i) {
    ASSERT_EQ(one.mesh.positions.row(i), two.mesh.positions.row(i)) << "vertex " << i;
    ASSERT_EQ(one.mesh.normals.row(i), two.mesh.normals.row(i)) << "normal " << i;
  }
  EXPECT_EQ(one.stats.evaluated_samples, two.stats.evaluated_samples);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

// Random pairs x, y in [−2, 2]³ with y − x of length 10^U(−3, 0).
std::vector<std::pair<Vec3, Vec3>> random_pairs(unsigned seed, const Bounds& box) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), exponent(-3.0, 0.0), normal(-1.0, 1.0);
  std::vector<std::pair<Vec3, Vec3>> pairs;
  while (pairs.size() < static_cast<std::size_t>(pairs_per_check)) {
    const Vec3 x = box.min + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(box.max - box.min);
    const Vec3 d = Vec3(normal(rng), normal(rng), normal(rng));
    if (d.norm() < 1e-3) continue;
    const Vec3 y = x + d.normalized() * std::pow(10.0, exponent(rng));
    if ((y.array() < box.min.array()).any() || (y.array() > box.max.array()).any()) continue;
    pairs.push_back({x, y});
  }
  return pairs;
}

TEST(SparsePolygonizeTest, lipschitz_bounds_hold_on_random_pairs) {
  const Bounds box{Vec3::Constant(-2), Vec3::Constant(2)};
  const auto pairs = random_pairs(11, box);
  for (const auto& [name, f] : scenes()) {
    const std::optional<double> l = f->lipschitz();
    ASSERT_TRUE(l.has_value()) << name;
    double steepest = 0;
    for (const auto& [x, y] : pairs) {
      const double slope = (std::abs(f->value(x) - f->value(y)) - lipschitz_rounding) / (x - y).norm();
      steepest = std::max(steepest, slope);
    }
    EXPECT_LE(steepest, *l) << name;
  }
  // The Blob's constant is its kernel's steepest slope, reached at r = 0.50347·R (one centre):
  // central differences there come within 1e-4 of it (not a loose overestimate).
  const Blob one({Vec3::Zero()}, {0.8}, 0.5);
  const double r = 0.503470284850613 * 0.8, h = 1e-6;
  const double slope = (one.value(Vec3(r + h, 0, 0)) - one.value(Vec3(r - h, 0, 0))) / (2 * h);
  EXPECT_NEAR(slope, *one.lipschitz(), 1e-4);
  EXPECT_LE(slope, *one.lipschitz());
  // A warped field has no global constant.
  EXPECT_FALSE(WarpedField(scenes()[0].second, twist_y(1.0)).lipschitz().has_value());
}

TEST(SparsePolygonizeTest, inverse_bounds_hold_on_random_pairs_in_boxes) {
  const std::vector<std::pair<std::string, std::shared_ptr<const Warp>>> warps = {
      {"twist", twist_y(1.7)},       {"twist in a range", twist_y(2.5, {-0.3, 0.4})},
      {"taper", taper_z(0.3)},       {"taper in a range", taper_z(-0.6, {-0.5, 0.5})},
      {"shear", shear_x_by_z(0.8)},  {"shear in a range", shear_x_by_z(-1.2, {-0.2, 0.3})},
      {"rig", stack()}};
  const std::vector<Bounds> boxes = {{Vec3::Constant(-1.5), Vec3::Constant(1.5)},
                                     {Vec3(0.2, -0.4, -0.1), Vec3(0.5, 0.1, 0.3)},
                                     {Vec3(-1.2, 0.3, 0.6), Vec3(-1.0, 0.5, 0.7)}};
  unsigned seed = 3;
  for (const auto& [name, warp] : warps)
    for (const Bounds& box : boxes) {
      const std::optional<InverseBound> b = inverse_bound(*warp, box);
      ASSERT_TRUE(b.has_value()) << name;
      double steepest = 0, outside = 0;
      for (const auto& [x, y] : random_pairs(seed++, box)) {
        const std::optional<Vec3> qx = warp->inverse_point(x), qy = warp->inverse_point(y);
        ASSERT_TRUE(qx && qy) << name;
        steepest = std::max(steepest, ((*qx - *qy).norm() - lipschitz_rounding) / (x - y).norm());
        for (const Vec3& q : {*qx, *qy})
          outside = std::max({outside, (b->image.min - q).maxCoeff(), (q - b->image.max).maxCoeff()});
      }
      EXPECT_LE(steepest, b->lipschitz) << name;
      EXPECT_LE(outside, lipschitz_rounding) << name << ": a preimage outside the image box";
    }
  // A shear's bound is its exact norm: pairs along the worst direction reach it.
  const double k = 0.8, t = 0.5 * k, exact = t + std::sqrt(1 + t * t);
  EXPECT_NEAR(inverse_bound(*shear_x_by_z(k), boxes[0])->lipschitz, exact, 1e-15);
  // No bound where none can hold: a taper whose scale reaches 0, a bend, a test-local warp.
  EXPECT_FALSE(inverse_bound(*taper_z(1.0), Bounds{Vec3::Constant(-1.5), Vec3::Constant(1.5)}));
  EXPECT_FALSE(inverse_bound(*bend_z(0.5), boxes[0]));
  EXPECT_FALSE(inverse_bound_known(*bend_z(0.5)));
  EXPECT_FALSE(inverse_bound_known(*test::make_warp(test::Translation{})));
  EXPECT_TRUE(inverse_bound_known(*stack()));
}

}  // namespace
}  // namespace warpkit::implicit
