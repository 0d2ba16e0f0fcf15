#include "warpkit/mesh/primitives.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace warpkit {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Exact closed forms of the polyhedra are sums of a few hundred terms: rounding only.
constexpr double kExactTolerance = 1e-12;
// Unit normals and exact positions are evaluated from sin/cos: rounding only.
constexpr double kUnitTolerance = 1e-12;

/// Checks that every directed edge occurs once and its reverse once (closed, manifold at edges,
/// consistently oriented), that every vertex is used, and that V − E + F = 2.
void expect_closed_oriented_sphere_topology(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> used(mesh.vertex_count(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c) {
      ASSERT_LT(tri[c], mesh.vertex_count()) << "triangle " << t;
      ++used[tri[c]];
      ++directed[{tri[c], tri[(c + 1) % 3]}];
    }
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "directed edge " << edge.first << "->" << edge.second
                        << " repeated (orientation flip)";
    const auto reverse = directed.find({edge.second, edge.first});
    EXPECT_TRUE(reverse != directed.end())
        << "edge " << edge.first << "-" << edge.second << " is a boundary edge";
  }
  for (std::size_t v = 0; v < used.size(); ++v)
    EXPECT_GT(used[v], 0) << "vertex " << v << " unused";
  const long long vertices = static_cast<long long>(mesh.vertex_count());
  const long long edges = static_cast<long long>(directed.size()) / 2;
  const long long faces = static_cast<long long>(mesh.triangles.size());
  EXPECT_EQ(vertices - edges + faces, 2) << "V=" << vertices << " E=" << edges << " F=" << faces;
}

double signed_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions.row(t[0]), b = mesh.positions.row(t[1]),
               c = mesh.positions.row(t[2]);
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

void expect_unit_normals(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.normals.rows(), mesh.positions.rows());
  for (Eigen::Index v = 0; v < mesh.normals.rows(); ++v)
    EXPECT_NEAR(mesh.normals.row(v).norm(), 1.0, kUnitTolerance) << "vertex " << v;
}

/// Volume of the UV-sphere polyhedron in closed form: its quads are planar isosceles trapezoids,
/// so it is a stack of frustums of regular n-gon pyramids, V = Σ h/3 (A₁ + A₂ + √(A₁A₂)) with
/// A = (n/2) ρ² sin(2π/n) for a parallel of radius ρ = r sin θ.
double uv_sphere_polyhedron_volume(double r, int rings, int n) {
  const double k = 0.5 * n * std::sin(2.0 * kPi / n);
  double volume = 0.0;
  for (int i = 0; i < rings; ++i) {
    const double t0 = kPi * i / rings, t1 = kPi * (i + 1) / rings;
    const double rho0 = r * std::sin(t0), rho1 = r * std::sin(t1),
                 h = r * (std::cos(t0) - std::cos(t1));
    volume += h / 3.0 * k * (rho0 * rho0 + rho0 * rho1 + rho1 * rho1);
  }
  return volume;
}

TEST(PrimitivesTest, sphere_is_closed_and_oriented) {
  for (Axis axis : {Axis::x, Axis::y, Axis::z}) {
    SphereOptions options;
    options.rings = 7;
    options.segments = 11;
    options.axis = axis;
    expect_closed_oriented_sphere_topology(uv_sphere(options));
  }
}

TEST(PrimitivesTest, sphere_volume_matches_polyhedron_closed_form) {
  SphereOptions options;
  options.center = Vec3(0.3, -1.0, 2.0);  // the signed volume does not depend on the origin
  options.radius = 1.7;
  options.rings = 12;
  options.segments = 20;
  const TriangleMesh mesh = uv_sphere(options);
  const double expected =
      uv_sphere_polyhedron_volume(options.radius, options.rings, options.segments);
  EXPECT_NEAR(signed_volume(mesh), expected, kExactTolerance * expected);
}

TEST(PrimitivesTest, sphere_volume_converges_to_ball_volume) {
  // The inscribed polyhedron misses O(h²) of the ball; at the default 32×64 that is under 1 %.
  constexpr double kDefaultResolutionTolerance = 0.01;
  SphereOptions options;
  options.radius = 2.0;
  const double ball = 4.0 / 3.0 * kPi * std::pow(options.radius, 3);
  const double volume = signed_volume(uv_sphere(options));
  EXPECT_LT(volume, ball);  // inscribed
  EXPECT_NEAR(volume, ball, kDefaultResolutionTolerance * ball);
}

TEST(PrimitivesTest, sphere_normals_are_exact_radial_units) {
  SphereOptions options;
  options.center = Vec3(1.0, 2.0, 3.0);
  options.radius = 0.25;
  options.axis = Axis::y;
  const TriangleMesh mesh = uv_sphere(options);
  expect_unit_normals(mesh);
  ASSERT_EQ(mesh.uvs.rows(), mesh.positions.rows());
  for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) {
    const Vec3 radial = (mesh.positions.row(v).transpose() - options.center) / options.radius;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(mesh.normals(v, k), radial[k], kUnitTolerance) << "vertex " << v;
    EXPECT_GE(mesh.uvs(v, 0), 0.0) << "vertex " << v;
    EXPECT_LT(mesh.uvs(v, 0), 1.0) << "vertex " << v;
  }
  EXPECT_NEAR(mesh.positions(0, 1), options.center.y() + options.radius, kUnitTolerance)
      << "north pole on +y";
}

TEST(PrimitivesTest, box_is_closed_oriented_with_exact_volume) {
  BoxGridOptions options;
  options.center = Vec3(-1.0, 0.5, 4.0);
  options.size = Vec3(0.5, 0.75, 3.0);
  options.cells_x = 2;
  options.cells_y = 3;
  options.cells_z = 12;
  const TriangleMesh mesh = box_grid(options);
  expect_closed_oriented_sphere_topology(mesh);
  const double expected = options.size.prod();
  EXPECT_NEAR(signed_volume(mesh), expected, kExactTolerance * expected);
  expect_unit_normals(mesh);
  // Surface lattice nodes: all (cx+1)(cy+1)(cz+1) minus the interior ones.
  EXPECT_EQ(mesh.vertex_count(), std::size_t(3 * 4 * 13 - 1 * 2 * 11));
  for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) {
    // Normals point away from the centre (the box is convex).
    const Vec3 outward = mesh.positions.row(v).transpose() - options.center;
    EXPECT_GT(outward.dot(mesh.normals.row(v).transpose()), 0.0) << "vertex " << v;
  }
}

TEST(PrimitivesTest, cylinder_is_closed_oriented_with_prism_volume) {
  for (Axis axis : {Axis::x, Axis::y, Axis::z}) {
    CylinderOptions options;
    options.center = Vec3(0.5, -0.5, 1.0);
    options.radius = 0.8;
    options.height = 2.5;
    options.axis = axis;
    options.segments = 9;
    options.stacks = 5;
    options.cap_rings = 3;
    const TriangleMesh mesh = cylinder(options);
    expect_closed_oriented_sphere_topology(mesh);
    // The side vertices lie on the circle and the caps are planar: a regular n-gon prism.
    const double expected = options.height * 0.5 * options.segments * options.radius *
                            options.radius * std::sin(2.0 * kPi / options.segments);
    EXPECT_NEAR(signed_volume(mesh), expected, kExactTolerance * expected) << "axis " << int(axis);
    expect_unit_normals(mesh);
  }
}

TEST(PrimitivesTest, cylinder_side_normals_are_radial) {
  CylinderOptions options;
  options.stacks = 4;
  const TriangleMesh mesh = cylinder(options);
  // Side vertices strictly between the rims are the rows segments .. (stacks)·segments − 1.
  for (Eigen::Index v = options.segments; v < options.stacks * options.segments; ++v) {
    const Vec3 p = mesh.positions.row(v);
    const Vec3 radial = Vec3(p.x(), p.y(), 0.0) / options.radius;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(mesh.normals(v, k), radial[k], kUnitTolerance) << "vertex " << v;
  }
}

TEST(PrimitivesTest, vertex_normals_of_a_tetrahedron_point_outwards) {
  TriangleMesh mesh;
  mesh.positions.resize(4, 3);
  mesh.positions << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;  // regular, centred at the origin
  mesh.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  expect_closed_oriented_sphere_topology(mesh);
  const PointMatrix normals = vertex_normals(mesh);
  // By symmetry each vertex normal is the vertex direction.
  for (Eigen::Index v = 0; v < 4; ++v) {
    const Vec3 expected = mesh.positions.row(v).normalized();
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(normals(v, k), expected[k], kUnitTolerance) << "vertex " << v;
  }
}

TEST(PrimitivesTest, bad_options_are_rejected) {
  SphereOptions sphere;
  sphere.radius = 0.0;
  EXPECT_THROW(uv_sphere(sphere), std::invalid_argument);
  sphere.radius = 1.0;
  sphere.segments = 2;
  EXPECT_THROW(uv_sphere(sphere), std::invalid_argument);
  BoxGridOptions box;
  box.cells_y = 0;
  EXPECT_THROW(box_grid(box), std::invalid_argument);
  CylinderOptions tube;
  tube.height = -1.0;
  EXPECT_THROW(cylinder(tube), std::invalid_argument);
}

TEST(PrimitivesTest, face_normals_give_unit_normals_and_corner_angles) {
  TriangleMesh mesh;
  mesh.positions.resize(5, 3);
  mesh.positions << 0, 0, 0, 2, 0, 0, 0, 2, 0, 1, 0, 0, 3, 0, 0;
  mesh.triangles = {{0, 1, 2}, {0, 3, 1}};  // a right isosceles triangle and a degenerate one
  const FaceNormals faces = face_normals(mesh);
  ASSERT_EQ(faces.normals.size(), 2u);
  EXPECT_EQ(faces.normals[0], Vec3::UnitZ());
  EXPECT_NEAR(faces.angles[0][0], kPi / 2, kUnitTolerance);
  EXPECT_NEAR(faces.angles[0][1], kPi / 4, kUnitTolerance);
  EXPECT_NEAR(faces.angles[0][2], kPi / 4, kUnitTolerance);
  EXPECT_EQ(faces.normals[1], Vec3::Zero());
  // The angle-weighted sum: the degenerate triangle contributes nothing, vertex 3 has no normal.
  const PointMatrix normals = vertex_normals(mesh);
  for (Eigen::Index v : {0, 1, 2})
    EXPECT_EQ(Vec3(normals.row(v).transpose()), Vec3::UnitZ()) << "vertex " << v;
  EXPECT_EQ(Vec3(normals.row(3).transpose()), Vec3::Zero());
}

}  // namespace
}  // namespace warpkit
