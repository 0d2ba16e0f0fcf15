// The vectorised batch loops of the global warps (warps/simd.h) against their scalar per-point
// formulas, the oracle: on every instruction set this CPU runs, on a million random points with
// ±0, tiny, huge, range-end and sinc-switch values, float64 and float32, apply and Jacobian;
// and the same bits for any thread count, in place or not.
#include "warpkit/warps/simd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit {
namespace {

/// Issue 11: the vector path within 1e-15 of the bounding-box diagonal of the scalar float64
/// results (SLEEF's sincos and libm's sin/cos are each within 1 ulp; the rotation adds a few).
constexpr double kVectorTolerance = 1e-15;
/// Issue 11: float32 in and out within 2⁻²² of the bounding-box diagonal of the float64 result
/// (about 2 float32 ulps of the largest coordinate).
const double kFloat32Tolerance = std::ldexp(1.0, -22);
constexpr std::size_t kPoints = 1'000'000;

/// Restores the best target when a test ends, whatever it selected.
struct TargetGuard {
  ~TargetGuard() { set_simd_target(""); }
};

/// Random points in [-2, 2]³; one point in four has one coordinate replaced by a special value:
/// ±0, tiny and subnormal, the range ends and their neighbours, and the axis values where
/// θ = k·a crosses the sinc series switch (|θ| = 1e-4, |θ/2| = 1e-4).
std::vector<double> special_points(std::size_t n, double rate, const AxisRange& range, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<double> specials = {0.0, -0.0, 1e-300, -1e-300, 5e-324, -5e-324, 1e-17, -1e-17};
  for (double end : {range.lo, range.hi}) {
    if (!std::isfinite(end)) continue;
    specials.push_back(end);
    specials.push_back(std::nextafter(end, -INFINITY));
    specials.push_back(std::nextafter(end, INFINITY));
  }
  if (rate != 0.0) {
    for (double t : {1e-4, -1e-4, 2e-4, -2e-4}) {
      specials.push_back(t / rate);
      specials.push_back(std::nextafter(t / rate, INFINITY));
    }
  }
  std::uniform_int_distribution<std::size_t> pick(0, specials.size() - 1);
  std::uniform_int_distribution<int> coordinate(0, 3 * 4 - 1);
  std::vector<double> p(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int e = 0; e < 3; ++e) p[3 * i + e] = u(rng);
    const int c = coordinate(rng);
    if (c < 3) p[3 * i + c] = specials[pick(rng)];
  }
  return p;
}

/// Coordinates of every magnitude from 1e-300 to 1e300, either sign.
std::vector<double> huge_points(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> exponent(-300, 300);
  std::bernoulli_distribution negative(0.5);
  std::vector<double> p(3 * n);
  for (double& x : p) x = (negative(rng) ? -1 : 1) * std::pow(10.0, exponent(rng));
  return p;
}

double box_diagonal(const std::vector<double>& xyz) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const Vec3 p(xyz[i], xyz[i + 1], xyz[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).stableNorm();  // no overflow of the squares at rates near 1e300
}

struct Case {
  std::string name;
  std::shared_ptr<Warp> warp;
  std::function<Vec3(const Vec3&)> apply;     // the scalar formula
  std::function<Mat3(const Vec3&)> jacobian;  // the scalar formula
  double rate;
  AxisRange range;
};

template <class Map>
Case make_case(const std::string& name, const Map& map, double rate, const AxisRange& range) {
  return {name, std::make_shared<MapWarp<Map>>(map), [map](const Vec3& p) { return map.apply(p); },
          [map](const Vec3& p) { return map.jacobian(p); }, rate, range};
}

/// The global warps with their axes permuted, bounded and unbounded, at ordinary, tiny and
/// enormous rates (|θ| past SLEEF's 1e299 takes libm's path).
std::vector<Case> cases() {
  std::vector<Case> out;
  const Vec3 origin(0.3, -0.2, 0.1);
  const AxisRange bounded{-1.0, 1.25};
  for (double rate : {0.8, -3.7, 1e-9, 1e300}) {
    for (const AxisRange& range : {AxisRange{}, bounded}) {
      std::ostringstream tag_text;
      tag_text << " rate " << rate << (std::isfinite(range.lo) ? " bounded" : "");
      const std::string tag = tag_text.str();
      out.push_back(make_case("twist z" + tag, Twist({Axis::z, origin, rate, range}), rate, range));
      out.push_back(make_case("twist x" + tag, Twist({Axis::x, origin, rate, range}), rate, range));
      out.push_back(make_case("taper y" + tag, Taper({Axis::y, origin, rate, range}), rate, range));
      out.push_back(make_case("bend z->x" + tag, Bend({Axis::z, Axis::x, origin, rate, range}), rate, range));
      out.push_back(make_case("bend y->z" + tag, Bend({Axis::y, Axis::z, origin, rate, range}), rate, range));
      out.push_back(make_case("shear z->x" + tag, Shear({Axis::z, Axis::x, origin, rate, range}), rate, range));
    }
  }
  return out;
}

/// Every point of the vector path within kVectorTolerance of the box of the scalar results,
/// and every float32 coordinate within kFloat32Tolerance of it.
void expect_apply_matches_scalar(const Case& c, const std::vector<double>& in, const std::string& where) {
  const std::size_t n = in.size() / 3;
  std::vector<double> scalar(in.size()), vector(in.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = c.apply(Vec3(in[3 * i], in[3 * i + 1], in[3 * i + 2]));
    for (int e = 0; e < 3; ++e) scalar[3 * i + e] = q[e];
  }
  c.warp->apply(points_view(in.data(), n), points_view(vector.data(), n));
  const double diagonal = box_diagonal(scalar);
  ASSERT_TRUE(std::isfinite(diagonal)) << where;
  std::size_t failures = 0;
  for (std::size_t i = 0; i < in.size() && failures < 5; ++i) {
    if (std::fabs(vector[i] - scalar[i]) <= kVectorTolerance * diagonal) continue;
    ++failures;
    ADD_FAILURE() << where << ": point " << i / 3 << " coordinate " << i % 3 << " input "
                  << in[i - i % 3] << ' ' << in[i - i % 3 + 1] << ' ' << in[i - i % 3 + 2] << " vector "
                  << vector[i] << " scalar " << scalar[i] << " box diagonal " << diagonal;
  }

  // float32: the float64 result of the same (float) inputs is the reference.
  std::vector<float> in32(in.size()), out32(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) in32[i] = static_cast<float>(in[i]);
  std::vector<double> reference(in.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = c.apply(Vec3(in32[3 * i], in32[3 * i + 1], in32[3 * i + 2]));
    for (int e = 0; e < 3; ++e) reference[3 * i + e] = q[e];
  }
  const double diagonal32 = box_diagonal(reference);
  for (double r : reference)
    if (!(std::fabs(r) <= std::numeric_limits<float>::max())) return;  // beyond float range
  c.warp->apply(points_view(static_cast<const float*>(in32.data()), n), points_view(out32.data(), n));
  failures = 0;
  for (std::size_t i = 0; i < in.size() && failures < 5; ++i) {
    if (std::fabs(out32[i] - reference[i]) <= kFloat32Tolerance * diagonal32) continue;
    ++failures;
    ADD_FAILURE() << where << " float32: point " << i / 3 << " coordinate " << i % 3 << " got " << out32[i]
                  << " float64 " << reference[i] << " box diagonal " << diagonal32;
  }
}

/// Each Jacobian entry within kVectorTolerance of the largest magnitude that entry takes.
void expect_jacobian_matches_scalar(const Case& c, const std::vector<double>& in, const std::string& where) {
  const std::size_t n = in.size() / 3;
  std::vector<Mat3> scalar(n), vector(n);
  Eigen::Array<double, 3, 3> extent = Eigen::Array<double, 3, 3>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    scalar[i] = c.jacobian(Vec3(in[3 * i], in[3 * i + 1], in[3 * i + 2]));
    extent = extent.max(scalar[i].array().abs());
  }
  c.warp->jacobian(points_view(in.data(), n), vector.data());
  std::size_t failures = 0;
  for (std::size_t i = 0; i < n && failures < 5; ++i) {
    const Eigen::Array<double, 3, 3> error = (vector[i] - scalar[i]).array().abs();
    if ((error <= kVectorTolerance * extent).all()) continue;
    ++failures;
    ADD_FAILURE() << where << ": Jacobian at point " << i << "\nvector\n" << vector[i] << "\nscalar\n" << scalar[i];
  }
}

TEST(SimdTest, targets_end_with_scalar_and_reject_unknown_names) {
  const TargetGuard guard;
  const std::vector<std::string> targets = simd_targets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.back(), "scalar");
  for (const std::string& t : targets) {
    set_simd_target(t);
    EXPECT_EQ(simd_target(), t);
  }
  EXPECT_THROW(set_simd_target("AVX9000"), std::invalid_argument);
  set_simd_target("");
  EXPECT_EQ(simd_target(), targets.front());
}

TEST(SimdTest, vector_matches_scalar_on_every_target) {
  const TargetGuard guard;
  for (const std::string& target : simd_targets()) {
    set_simd_target(target);
    unsigned seed = 1;
    for (const Case& c : cases()) {
      // 2e4 points for the first target (the one users get), 5e3 for the others (48 cases;
      // the million points are in the next test).
      const std::size_t n = target == simd_targets().front() ? kPoints / 50 : kPoints / 200;
      const std::vector<double> in = special_points(n, c.rate, c.range, seed++);
      expect_apply_matches_scalar(c, in, target + " " + c.name);
      expect_jacobian_matches_scalar(c, in, target + " " + c.name);
    }
  }
}

TEST(SimdTest, vector_matches_scalar_on_a_million_points) {
  const TargetGuard guard;
  set_simd_target("");
  const Vec3 origin(0.3, -0.2, 0.1);
  const AxisRange range{-1.0, 1.25};
  // The million points for the two warps with sin/cos; 1e5 for the two without.
  for (const Case& c : {make_case("twist", Twist({Axis::z, origin, 0.8, range}), 0.8, range),
                        make_case("taper", Taper({Axis::x, origin, 0.4, range}), 0.4, range),
                        make_case("bend", Bend({Axis::z, Axis::x, origin, 0.5, range}), 0.5, range),
                        make_case("shear", Shear({Axis::y, Axis::z, origin, 0.7, range}), 0.7, range)}) {
    const bool trig = c.name == "twist" || c.name == "bend";
    const std::vector<double> in = special_points(trig ? kPoints : kPoints / 10, c.rate, c.range, 7);
    expect_apply_matches_scalar(c, in, c.name);
    expect_jacobian_matches_scalar(c, in, c.name);
  }
}

TEST(SimdTest, vector_matches_scalar_for_every_axis_order) {
  // The loops are compiled once per kind and axis order (global_simd.cpp): each of the 18 on
  // the target users get. 4103 points: a partial last vector of every width, and whole 256-bit
  // vectors ending half-way through a 512-bit one (the padded end of a sincos run).
  const TargetGuard guard;
  set_simd_target("");
  const Vec3 origin(0.3, -0.2, 0.1);
  const AxisRange range{-1.0, 1.25};
  const std::size_t n = 4103;
  std::vector<Case> orders;
  const Axis axes[] = {Axis::x, Axis::y, Axis::z};
  for (Axis a : axes) {
    const std::string name(1, "xyz"[static_cast<int>(a)]);
    orders.push_back(make_case("twist " + name, Twist({a, origin, 0.8, range}), 0.8, range));
    orders.push_back(make_case("taper " + name, Taper({a, origin, 0.4, range}), 0.4, range));
    for (Axis b : axes) {
      if (b == a) continue;
      const std::string pair = name + "->" + std::string(1, "xyz"[static_cast<int>(b)]);
      orders.push_back(make_case("bend " + pair, Bend({a, b, origin, 0.5, range}), 0.5, range));
      orders.push_back(make_case("shear " + pair, Shear({a, b, origin, 0.7, range}), 0.7, range));
    }
  }
  ASSERT_EQ(orders.size(), 18u);
  unsigned seed = 100;
  for (const Case& c : orders) {
    const std::vector<double> in = special_points(n, c.rate, c.range, seed++);
    expect_apply_matches_scalar(c, in, c.name);
    expect_jacobian_matches_scalar(c, in, c.name);
  }
}

TEST(SimdTest, float32_twist_and_bend_of_many_turns) {
  // The float32 loops take the angle in float64 and reduce it by multiples of π before rounding
  // it (global_simd.cpp): at 40 rad a unit the float32 rounding of the unreduced angle is off by
  // 4e-6 of the box (this test fails so). 6e5: reductions by n up to 2e5, every vector in the
  // loops' range; 1e6: vectors past it (the float64-arithmetic loop) among ones within; 1e20:
  // every vector past it, where a float64 reduction would have no digit left (this test fails
  // when the loops reduce every vector).
  const TargetGuard guard;
  for (const std::string& target : simd_targets()) {
    set_simd_target(target);
    const Vec3 origin(0.3, -0.2, 0.1);
    unsigned seed = 40;
    for (double rate : {40.0, 6e5, 1e6, 1e20}) {
      for (const AxisRange& range : {AxisRange{}, AxisRange{-1.0, 1.25}}) {
        for (const Case& c : {make_case("twist", Twist({Axis::z, origin, rate, range}), rate, range),
                              make_case("bend", Bend({Axis::y, Axis::z, origin, rate, range}), rate, range)}) {
          const std::vector<double> in = special_points(4099, c.rate, c.range, seed++);
          std::ostringstream where;
          where << target << " float32 " << c.name << " rate " << rate;
          expect_apply_matches_scalar(c, in, where.str());
        }
      }
    }
  }
}

TEST(SimdTest, vector_matches_scalar_on_coordinates_of_every_magnitude) {
  const TargetGuard guard;
  for (const std::string& target : simd_targets()) {
    set_simd_target(target);
    const Vec3 origin(0.3, -0.2, 0.1);
    for (const Case& c : {make_case("twist", Twist({Axis::z, origin, 0.8, {}}), 0.8, {}),
                          make_case("taper", Taper({Axis::x, origin, 0.8, {}}), 0.8, {}),
                          make_case("bend", Bend({Axis::y, Axis::x, origin, 1e-3, {}}), 1e-3, {}),
                          make_case("shear", Shear({Axis::z, Axis::y, origin, 0.8, {}}), 0.8, {})}) {
      // Huge points: the box is huge too, so also compare with a box of the ordinary ones,
      // each point's error measured against its own scale (a box of one point's results).
      const std::vector<double> in = huge_points(kPoints / 200, 3);
      expect_jacobian_matches_scalar(c, in, target + " huge " + c.name);
      std::vector<double> out(in.size());
      c.warp->apply(points_view(in.data(), in.size() / 3), points_view(out.data(), in.size() / 3));
      for (std::size_t i = 0; i < in.size(); i += 3) {
        const Vec3 p(in[i], in[i + 1], in[i + 2]);
        const Vec3 q = c.apply(p);
        // The warp works on p − origin: its scale bounds the rounding.
        const double scale = std::max(p.norm(), q.norm()) + origin.norm();
        if (!std::isfinite(scale)) continue;
        ASSERT_LE((Vec3(out[i], out[i + 1], out[i + 2]) - q).norm(), 2 * kVectorTolerance * scale)
            << target << " huge " << c.name << " point " << i / 3 << ": " << p.transpose();
      }
    }
  }
}

#ifdef _OPENMP
TEST(SimdTest, same_bits_for_any_thread_count_and_in_place) {
  const TargetGuard guard;
  set_simd_target("");
  const int threads = omp_get_max_threads();
  const Twist twist({Axis::y, Vec3(0.3, -0.2, 0.1), 1e290, {}});  // lanes past SLEEF's range too
  const Bend bend({Axis::z, Axis::x, Vec3(0.3, -0.2, 0.1), 0.5, {-1.0, 1.25}});
  const Twist turns({Axis::x, Vec3(0.3, -0.2, 0.1), 1e6, {}});  // float32: both loops, mixed
  for (const Case& c : {make_case("twist", twist, 1e290, {}), make_case("bend", bend, 0.5, bend.options().range),
                        make_case("twist of many turns", turns, 1e6, {})}) {
    const std::size_t n = 100'003;  // not a multiple of any block or vector width
    const std::vector<double> in = special_points(n, c.rate, c.range, 11);
    std::vector<double> one(in.size()), many(in.size()), in_place = in;
    std::vector<Mat3> j_one(n), j_many(n);
    omp_set_num_threads(1);
    c.warp->apply(points_view(in.data(), n), points_view(one.data(), n));
    c.warp->jacobian(points_view(in.data(), n), j_one.data());
    for (int t : {2, 3, 7}) {
      omp_set_num_threads(t);
      c.warp->apply(points_view(in.data(), n), points_view(many.data(), n));
      c.warp->jacobian(points_view(in.data(), n), j_many.data());
      EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(double)), 0) << c.name << " threads " << t;
      EXPECT_EQ(std::memcmp(j_one.data(), j_many.data(), n * sizeof(Mat3)), 0) << c.name << " threads " << t;
    }
    c.warp->apply(as_const(points_view(in_place.data(), n)), points_view(in_place.data(), n));
    EXPECT_EQ(std::memcmp(one.data(), in_place.data(), one.size() * sizeof(double)), 0) << c.name << " in place";
    // float32: the twist at 1e290 is past float32's range (all the float64-arithmetic loop), the
    // bend all float32 arithmetic, the twist of many turns both, vector by vector.
    const std::vector<float> in32(in.begin(), in.end());
    std::vector<float> one32(in32.size()), many32(in32.size()), in_place32 = in32;
    omp_set_num_threads(1);
    c.warp->apply(points_view(in32.data(), n), points_view(one32.data(), n));
    for (int t : {2, 3, 7}) {
      omp_set_num_threads(t);
      c.warp->apply(points_view(in32.data(), n), points_view(many32.data(), n));
      EXPECT_EQ(std::memcmp(one32.data(), many32.data(), one32.size() * sizeof(float)), 0)
          << c.name << " float32, threads " << t;
    }
    c.warp->apply(as_const(points_view(in_place32.data(), n)), points_view(in_place32.data(), n));
    EXPECT_EQ(std::memcmp(one32.data(), in_place32.data(), one32.size() * sizeof(float)), 0)
        << c.name << " float32 in place";
    omp_set_num_threads(threads);
  }
}
#endif

TEST(SimdTest, float32_default_of_other_warps_matches_float64) {
  // Warp's own float overload (the one bound deformers and rigs inherit): blocks through float64.
  const Twist twist({Axis::z, Vec3(0.3, -0.2, 0.1), 0.8, {}});
  const MapWarp<Twist> map(twist);
  const std::size_t n = 70'001;  // more than one block of the default
  const std::vector<double> in = special_points(n, 0.8, {}, 5);
  std::vector<float> in32(in.begin(), in.end()), via_default(in.size());
  std::vector<double> reference(in.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = twist.apply(Vec3(in32[3 * i], in32[3 * i + 1], in32[3 * i + 2]));
    for (int e = 0; e < 3; ++e) reference[3 * i + e] = q[e];
  }
  map.Warp::apply(points_view(static_cast<const float*>(in32.data()), n), points_view(via_default.data(), n));
  const double diagonal = box_diagonal(reference);
  for (std::size_t i = 0; i < in.size(); ++i)
    ASSERT_LE(std::fabs(via_default[i] - reference[i]), kFloat32Tolerance * diagonal) << "coordinate " << i;
}

}  // namespace
}  // namespace warpkit
