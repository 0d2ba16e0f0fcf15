#pragma once
/// \file mesh_conversion.h
/// Preparing a generated triangle mesh (a tessellation, a polygonisation) for a mesh format.

#include "warpkit/mesh/mesh.h"  // MeshFormat
#include "warpkit/mesh/triangle_mesh.h"

namespace warpkit {

/// Drops the per-vertex attributes `format` cannot hold, so that writing the mesh (through
/// mesh_from_triangles and write_mesh) refuses nothing: OBJ and PLY hold normals and texture
/// coordinates, OFF normals only, STL neither (its facet normals come from the triangles).
void drop_unsupported_attributes(TriangleMesh& mesh, MeshFormat format);

}  // namespace warpkit
