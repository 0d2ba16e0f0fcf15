#pragma once
/// \file mesh.h
/// warpkit::Mesh, the lossless in-memory model of an OBJ, PLY, STL or OFF file, and what is done
/// with one: deform it by a warp (positions and normals), describe it, triangulate it.
///
/// A Mesh has two layers:
///  - the geometry every format shares, as plain arrays a warp or a test can read and change:
///    positions (3·V doubles), normals (3·M), texture coordinates (2·T), polygonal faces as
///    per-corner indices into those arrays;
///  - `source`: the file exactly as it was read, with where each record lies in it. The writer of
///    the same format copies the file and rewrites only the numbers that changed, so an unchanged
///    mesh comes back byte for byte and everything warpkit does not model (comments, groups,
///    materials, colours, extra PLY properties, free-form OBJ statements…) comes back in order.
/// See docs/mesh-formats.md for what each format keeps and which conversions are allowed.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "warpkit/core/run_options.h"
#include "warpkit/core/types.h"
#include "warpkit/mesh/triangle_mesh.h"

namespace warpkit {

class Warp;
class Rig;
struct RigBinding;
struct VertexWeights;

/// The mesh file formats warpkit reads and writes.
enum class MeshFormat { obj, ply, stl, off, gltf };  ///< gltf: .gltf and .glb

/// How an attribute (normals, texture coordinates) is attached to the mesh.
enum class AttributeBinding {
  none,        ///< the mesh has none
  per_vertex,  ///< attribute i belongs to vertex i (PLY, OFF): same count as positions
  per_corner   ///< each face corner names its own attribute index (OBJ `f v/vt/vn`)
};

/// The file a Mesh was read from (format-specific; defined in src/io, opaque to users).
struct MeshSource;

/// Index meaning "this corner has no such attribute".
inline constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

struct Mesh {
  MeshFormat format = MeshFormat::obj;  ///< the format it was read from (or is meant for)
  std::string encoding = "ascii";       ///< "ascii", "binary_little_endian", "binary_big_endian"
  std::string source_name;              ///< file name for messages ("" when built in code)

  std::vector<double>
      positions;  ///< 3·V vertex positions x0 y0 z0 x1…, model units (STL: 3 per facet)
  std::vector<double> normals;  ///< 3·M normals (OBJ vn, PLY nx ny nz, NOFF normals)
  std::vector<double> uvs;      ///< 2·T texture coordinates u v (OBJ vt, PLY u v / s t)
  /// 4·V per-vertex tangents x y z w (glTF TANGENT; w = ±1 the bitangent's sign), or empty;
  /// a vertex without one has (0, 0, 0, 0). deform_mesh maps xyz by J and renormalises.
  std::vector<double> tangents;
  AttributeBinding normal_binding = AttributeBinding::none;
  AttributeBinding uv_binding = AttributeBinding::none;

  /// Faces as polygons: face f has corners face_offsets[f] … face_offsets[f+1]−1 (F+1 entries,
  /// or empty when there are no faces).
  std::vector<std::uint32_t> face_offsets;
  std::vector<std::uint32_t> corner_positions;  ///< vertex index per corner
  std::vector<std::uint32_t>
      corner_normals;  ///< per corner (per_corner binding) or empty; kNoIndex = none
  std::vector<std::uint32_t>
      corner_uvs;  ///< per corner (per_corner binding) or empty; kNoIndex = none

  // What else the file holds; kept byte-exact in `source`, counted here for `info` and for
  // deciding which formats can hold the mesh.
  std::size_t colored_vertices = 0;  ///< vertices with a colour (OBJ v x y z r g b, PLY red…, COFF)
  std::size_t colored_faces = 0;     ///< faces with a colour (PLY face red…, OFF face colours)
  std::size_t lines = 0;             ///< OBJ `l` polylines
  std::size_t points = 0;            ///< OBJ `p` point elements
  std::vector<std::string> objects;    ///< OBJ `o` names, distinct, in first-use order
  std::vector<std::string> groups;     ///< OBJ `g` names, distinct, in first-use order
  std::vector<std::string> materials;  ///< OBJ `usemtl` names, distinct, in first-use order
  std::vector<std::string> material_libraries;  ///< OBJ `mtllib` file names
  std::size_t smoothing_statements = 0;         ///< OBJ `s` lines
  std::vector<std::string> comments;  ///< comment texts (OBJ/OFF `#`, PLY `comment`), in order
  /// Data only this format can hold, one description each (e.g. "PLY property vertex.quality",
  /// "OBJ free-form statement 'curv'", "STL attribute bytes"); converting to another format
  /// refuses to drop them (LossError).
  std::vector<std::string> extra_data;

  /// After refine_for_warp (refine.h): for each face, the index of the face it came from,
  /// non-decreasing; an original face left untouched is the only face with its index. Empty when
  /// the faces are those read, one to one. The writers use it to put a refined face's pieces
  /// where the face was in the file.
  std::vector<std::uint32_t> face_origin;

  /// The file as read (nullptr for a mesh built in code). Shared by copies, never modified.
  std::shared_ptr<const MeshSource> source;

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t normal_count() const { return normals.size() / 3; }
  std::size_t uv_count() const { return uvs.size() / 2; }
  std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
  std::size_t corner_count() const { return corner_positions.size(); }
};

/// Deforms a mesh by a warp: positions p ← D(p); normals n ← cof(J)·n / |cof(J)·n| with
/// cof(J) = det(J)·J⁻ᵀ and J = ∂D/∂p at the ORIGINAL position of the vertex that uses the normal
/// (Barr 1984, eq. for normal vectors; \cite barr1984global). An OBJ normal shared by corners at
/// different positions whose transformed values differ is split: a new normal is appended and
/// those corners are re-pointed to it (only where the results differ). Per-vertex normals
/// (PLY, NOFF) are transformed at their vertex. Normals no corner uses are left unchanged. Where
/// J is exactly the identity the normal keeps its bits (so the empty rig changes nothing); a
/// zero result stays zero (never NaN). STL facet normals are recomputed from the deformed
/// triangles when the mesh is written.
/// \pre mesh indices valid (as read_mesh leaves them).
/// A Rig binds once for positions and Jacobians (deform below); a bound deformer alone binds
/// once too.
void deform_mesh(Mesh& mesh, const Warp& warp);

/// As deform_mesh, through a binding of `rig` to the mesh's current positions (core/rig.h):
/// bind once, then deform the mesh (or copies of it) after each edit of the rig; only stages
/// whose bind-time parameters or input changed are rebound.
/// The positions are deformed in place (no second copy of them is made); a deform that fails
/// or is cancelled half-way is undone from binding.rest, which the precondition makes equal to
/// them, so the mesh is then unchanged.
/// \pre binding = bind(rig, the mesh's positions). \throw Error when the binding is for
/// another number of points, or from a stage; Cancelled through `run`.
void deform_mesh(Mesh& mesh, const Rig& rig, RigBinding& binding, const RunOptions& run = {});

/// As deform_mesh once, with the per-vertex weights of the mesh's vertices, without a binding
/// to keep: deform_in_place (core/rig.h), so a rig that binds nothing copies no positions (the
/// one-shot `warpkit deform`). A deform that fails or is cancelled half-way leaves the mesh
/// partly deformed (the command then writes nothing). \throw as bind and deform.
void deform_mesh_once(Mesh& mesh, const Rig& rig, VertexWeights weights, const RunOptions& run = {});

/// Counts and bounding box of a mesh, for `warpkit info`.
struct MeshInfo {
  MeshFormat format = MeshFormat::obj;
  std::string encoding;  ///< "ascii", "binary_little_endian", "binary_big_endian"
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t corners = 0;    ///< sum of face sizes
  std::size_t triangles = 0;  ///< after fan triangulation: Σ (face size − 2)
  std::size_t normals = 0;
  std::size_t uvs = 0;
  std::size_t colors = 0;       ///< coloured vertices
  std::size_t face_colors = 0;  ///< coloured faces
  std::size_t lines = 0;
  std::size_t points = 0;
  std::size_t objects = 0;
  std::size_t groups = 0;
  std::size_t materials = 0;
  std::size_t comments = 0;
  std::vector<std::string> extra_data;  ///< Mesh::extra_data
  Vec3 bbox_min = Vec3::Zero();  ///< smallest x, y, z over all vertices (0 when there are none)
  Vec3 bbox_max = Vec3::Zero();  ///< largest x, y, z over all vertices (0 when there are none)
};

/// Counts and bounding box of `mesh`.
MeshInfo mesh_info(const Mesh& mesh);

/// Human-readable lines ("vertices: 8", "bounding box: [-1, -1, -1] .. [1, 1, 1]"), each ending
/// in '\n', for `warpkit info`. Numbers in shortest round-trip form.
std::string describe(const MeshInfo& info);

/// A plain triangle mesh for rendering and surface algorithms: polygons fan-triangulated
/// (corner 0, k, k+1), one TriangleMesh vertex per distinct (position, uv, normal) combination.
/// Normals: the file's where every corner has one, else area-weighted face normals per position
/// (a vertex of zero-area faces only gets the zero vector). UVs where every corner has one.
TriangleMesh triangulate(const Mesh& mesh);
/// As triangulate, and position_of[v] = the Mesh vertex (index into positions / 3) of
/// TriangleMesh vertex v, to carry per-vertex values (weights) over.
TriangleMesh triangulate(const Mesh& mesh, std::vector<std::uint32_t>* position_of);

/// An OBJ-able Mesh (format obj, no source) with v, vn (if the TriangleMesh has normals),
/// vt (if it has uvs) and one triangle face per triangle; corners share the vertex index for all
/// three attributes. \throw InputError if a triangle index is out of range.
Mesh mesh_from_triangles(const TriangleMesh& triangles);

}  // namespace warpkit
