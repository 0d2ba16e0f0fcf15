#pragma once
/// \file weights.h
/// Per-vertex weights of rig stages (core/weight.h, docs/rig-format.md "Weights and masks"):
/// read from a PLY vertex property of the input mesh or from a weights file, one value per
/// vertex, for bind(rig, rest, weights).

#include <string>
#include <string_view>
#include <vector>

#include "warpkit/core/rig.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {

/// The values of PLY vertex property `name` of `mesh`, one per vertex of the file.
/// \throw InputError naming the mesh file: not a PLY file read from a file (OBJ, OFF and STL
/// cannot hold vertex properties), no such vertex property (the message lists those there
/// are), or a list property.
std::vector<double> vertex_property(const Mesh& mesh, const std::string& name);

/// A weights file: numbers separated by whitespace (spaces, tabs, line breaks), one per
/// vertex. \throw InputError `FILE:LINE: ...` for a token that is not a number or a number
/// outside [0, 1].
std::vector<double> parse_weights(std::string_view text, const std::string& source_name);

/// The per-vertex weights of every enabled stage of `rig` with a vertex_property or file
/// weight, for the vertices of `mesh` (entry s for stage s, empty for the other stages).
/// \throw InputError at `rig_file: deformers[s].weight.<source>` when the mesh cannot hold the
/// property or lacks it, a value lies outside [0, 1], the file cannot be read, or the count
/// differs from the mesh's vertices (the message names both counts).
VertexWeights read_vertex_weights(const Rig& rig, const Mesh& mesh, const std::string& rig_file);

/// \throw InputError at `rig_file: deformers[s].weight` for the first enabled stage with
/// per-vertex weights: `what` (a surface file, an implicit scene) has no vertices to hold them.
void refuse_vertex_weights(const Rig& rig, const std::string& rig_file, const std::string& what);

/// Rewrites the relative weight-file paths of `rig` so that they resolve from the directory of
/// `rig_path` (the file the rig is about to be written to, `warpkit rig format RIG OUT`).
void relocate_weight_files(Rig& rig, const std::string& rig_path);

}  // namespace warpkit
