// Fuzz target: STL reader and writer (see fuzz_mesh.h).
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_mesh(data, size, warpkit::MeshFormat::stl);
}
