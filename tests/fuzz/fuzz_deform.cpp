// Fuzz target: a whole deform in memory. The input is split at the first NUL byte into a rig
// (JSON) and an OBJ mesh; both are parsed, the mesh deformed by the rig and written to memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t split = all.find('\0');
  if (split == std::string_view::npos) return 0;
  try {
    const warpkit::Rig rig = warpkit::parse_rig(all.substr(0, split), "fuzz.json");
    warpkit::Mesh mesh = warpkit::parse_mesh(all.substr(split + 1), warpkit::MeshFormat::obj, "fuzz.obj");
    const warpkit::ConstPointsView points = warpkit::as_const(warpkit::points_view(mesh.positions.data(), mesh.vertex_count()));
    for (const warpkit::StageReport& s : rig.check_domain_stages(points))
      if (s.report.invalid) return 0;
    warpkit::deform_mesh(mesh, rig);
    (void)warpkit::serialize_mesh(mesh, warpkit::MeshFormat::obj);
  } catch (const warpkit::InputError&) {
  } catch (const warpkit::Error&) {
    // documented failed operations (e.g. a value that cannot be written)
  }
  return 0;
}
