#pragma once
/// \file gltf.h
/// glTF 2.0 (docs/mesh-formats.md "glTF"): `.gltf` (JSON, buffers embedded or beside it) and
/// `.glb` (binary) are read and written through mesh_io.h like the other formats; this header
/// adds what only glTF holds: a deformation as morph targets with keyframed weights, the
/// output of `warpkit animate … OUT.glb` (docs/animation.md).

#include <string>
#include <vector>

#include "warpkit/core/run_options.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {

/// True when `path` ends in .gltf or .glb (case-insensitive).
bool is_gltf_path(const std::string& path);

/// One frame of an animation: its time and the deformed mesh's positions and normals (the
/// arrays of Mesh, same sizes as the rest mesh's).
struct MorphFrame {
  double time = 0;                ///< seconds
  std::vector<double> positions;  ///< 3·V, model (world) units
  std::vector<double> normals;    ///< 3·M, as Mesh::normals
};

/// The rest mesh with one morph target per frame and one animation whose weights are 1 for
/// frame k's target at frame k's time, 0 for the others, linearly interpolated (a viewer plays
/// each frame exactly, to float rounding, and blends neighbouring frames linearly between).
/// A glTF rest mesh keeps everything it holds (as write_mesh); another format is written as a
/// fresh glTF (positions, normals, uvs, triangles). `binary`: .glb, else .gltf with the buffers
/// embedded. \pre frames non-empty, times strictly increasing.
/// \throw LossError as serialize_mesh for what glTF cannot hold; Error for a frame of another size.
std::string serialize_gltf_animation(const Mesh& rest, const std::vector<MorphFrame>& frames,
                                     bool binary);
/// serialize_gltf_animation written atomically to `path` (.glb binary, .gltf text).
void write_gltf_animation(const Mesh& rest, const std::vector<MorphFrame>& frames,
                          const std::string& path, const RunOptions& run = {});

}  // namespace warpkit
