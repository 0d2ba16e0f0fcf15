// warpkit/warpkit.h includes every public header and they compile together (issue 9 §1: the
// mesh's AttributeBinding and the deformers' Binding once clashed).
#include <gtest/gtest.h>

#include <cmath>

#include "warpkit/warpkit.h"

namespace warpkit {
namespace {

TEST(UmbrellaTest, a_mesh_a_rig_and_a_wire_deformer_together) {
  Mesh mesh;
  mesh.positions = {0, 0.05, 0, 5, 5, 5};
  Rig rig = parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0}]})", "rig.json");
  const Curve r = Curve::polyline({{-1, 0, 0}, {1, 0, 0}});
  rig.push_back(std::make_shared<WireDeformer>(std::vector<Wire>{Wire{r, r, {}}}), "wire");
  RigBinding binding = bind(rig, points_view(static_cast<const double*>(mesh.positions.data()), 2));
  auto& wire = dynamic_cast<WireDeformer&>(rig.warp(rig.index_of("wire")));
  wire.set_deformed(0, Curve::polyline({{-1, 0.5, 0}, {1, 0.5, 0}}));
  deform_mesh(mesh, rig, binding);
  EXPECT_TRUE(binding.rebound.empty());
  // F = (1 − (0.05/1)²)² at the near vertex; W moved by 0.5 along y.
  const double f = std::pow(1 - 0.05 * 0.05, 2);
  EXPECT_NEAR(mesh.positions[1], 0.05 + 0.5 * f, 1e-15);
  EXPECT_EQ(mesh.positions[4], 5.0);  // out of reach
  const Binding b{};                  // the bound deformers' Binding…
  EXPECT_EQ(b.point_count(), 0u);
  EXPECT_EQ(mesh.normal_binding, AttributeBinding::none);  // …and the mesh's AttributeBinding
}

}  // namespace
}  // namespace warpkit
