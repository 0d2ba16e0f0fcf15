// glTF in a build without tinygltf (WARPKIT_GLTF=OFF: the editor's WebAssembly core, where
// Debian's tinygltf, a shared library, cannot be linked). Every glTF entry point says so with a
// clear error naming the file; gltf_format.cpp is the real implementation.
#include "io/mesh_source.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/gltf.h"

namespace warpkit {
namespace {
const char* const kAbsent = "glTF is not available in this build of warpkit (built without tinygltf)";
}  // namespace

namespace mesh_io_detail {

void parse_gltf(warpkit::Mesh& mesh, MeshSource&) {
  throw InputError::in_file(mesh.source_name, kAbsent);
}
std::string write_gltf_lossless(const warpkit::Mesh& mesh, bool) {
  throw InputError::in_file(mesh.source_name, kAbsent);
}
std::string write_gltf_fresh(const warpkit::Mesh& mesh, bool) {
  throw InputError::in_file(mesh.source_name, kAbsent);
}

}  // namespace mesh_io_detail

std::string serialize_gltf_animation(const warpkit::Mesh& rest, const std::vector<MorphFrame>&,
                                     bool) {
  throw InputError::in_file(rest.source_name, kAbsent);
}
void write_gltf_animation(const warpkit::Mesh&, const std::vector<MorphFrame>&,
                          const std::string& path, const RunOptions&) {
  throw InputError::in_file(path, kAbsent);
}

}  // namespace warpkit
