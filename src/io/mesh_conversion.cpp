#include "warpkit/io/mesh_conversion.h"

namespace warpkit {

void drop_unsupported_attributes(TriangleMesh& mesh, MeshFormat format) {
  if (format == MeshFormat::off || format == MeshFormat::stl) mesh.uvs.resize(0, 2);
  if (format == MeshFormat::stl) mesh.normals.resize(0, 3);
}

}  // namespace warpkit
