// A new user's first program, through the one umbrella header: a mesh, a rig read from JSON and
// a wire deformer built in code, bound once and deformed twice. Exit 0 when the wire moved the
// vertex near it and nothing else.
#include <warpkit/warpkit.h>

#include <cmath>
#include <cstdio>
#include <memory>

int main() {
  using namespace warpkit;
  Mesh mesh;
  mesh.positions = {0, 0.05, 0, 5, 5, 5};
  mesh.normal_binding = AttributeBinding::none;
  Rig rig = parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0}]})", "rig.json");
  const Curve r = Curve::polyline({{-1, 0, 0}, {1, 0, 0}});
  rig.push_back(std::make_shared<WireDeformer>(std::vector<Wire>{Wire{r, r, {}}}), "wire");
  RigBinding binding = bind(rig, points_view(static_cast<const double*>(mesh.positions.data()), 2));
  auto& wire = dynamic_cast<WireDeformer&>(rig.warp(rig.index_of("wire")));
  wire.set_deformed(0, Curve::polyline({{-1, 0.5, 0}, {1, 0.5, 0}}));
  Mesh moved = mesh;
  deform_mesh(moved, rig, binding);
  const bool ok =
      binding.rebound.empty() &&
      std::abs(moved.positions[1] - (0.05 + 0.5 * std::pow(1 - 0.05 * 0.05, 2))) < 1e-15 &&
      moved.positions[3] == 5 && moved.positions[4] == 5;
  std::printf("%s\n", ok ? "ok" : "wrong");
  return ok ? 0 : 1;
}
