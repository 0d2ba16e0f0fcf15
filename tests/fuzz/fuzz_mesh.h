#pragma once
// Shared body of the mesh fuzz targets: any bytes must parse or throw InputError; what parses
// must serialize back in its own format (LossError/Error allowed only for documented value-range
// losses) and, once serialized, parse again.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/mesh.h"

inline int fuzz_mesh(const std::uint8_t* data, std::size_t size, warpkit::MeshFormat format) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  warpkit::Mesh mesh;
  try {
    mesh = warpkit::parse_mesh(bytes, format, "fuzz");
  } catch (const warpkit::InputError&) {
    return 0;
  }
  std::string out;
  try {
    out = warpkit::serialize_mesh(mesh, format);
  } catch (const warpkit::Error&) {
    return 0;
  }
  // A file warpkit wrote must read back.
  (void)warpkit::parse_mesh(out, format, "fuzz-out");
  return 0;
}
