#pragma once
/// \file mesh_io.h
/// Reading and writing OBJ, PLY (ascii, binary little/big endian), STL (ascii, binary) and OFF
/// files into warpkit::Mesh without losing anything (docs/mesh-formats.md).
///
/// Writing a mesh in the format it was read from copies the file and rewrites only the numbers
/// that changed (positions, normals, STL facet normals, OBJ face corners re-pointed to split
/// normals). Writing it in another format builds a fresh file from the shared geometry and
/// refuses (LossError) when the target cannot hold something the mesh has.

#include <string>
#include <string_view>

#include "warpkit/core/run_options.h"
#include "warpkit/io/atomic_file.h"  // ByteSink
#include "warpkit/mesh/mesh.h"  // MeshFormat, Mesh

namespace warpkit {

/// Largest polygon warpkit reads (corners per face); a bigger one is reported as an error.
inline constexpr std::size_t kMaxFaceCorners = 1'000'000;

/// The format named by the file's extension (.obj .ply .stl .off, case-insensitive).
/// \throw InputError naming the file when the extension is none of these.
MeshFormat format_from_path(const std::string& path);

/// Lower-case extension name of a format ("obj", "ply", "stl", "off").
const char* format_name(MeshFormat format);

/// Reads the whole file into memory and parses it in the format of its extension.
/// \throw InputError (`FILE:LINE: what` or `FILE: byte N: what`) for a malformed file, one that
///        cannot be opened, or one with an unknown extension.
Mesh read_mesh(const std::string& path);

/// Parses a file held in memory. `source_name` is the name used in messages and Mesh::source_name.
/// \throw InputError as read_mesh.
Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& source_name);

/// The bytes of `mesh` written as `format`: the lossless rewrite of the source when the format
/// is the one it was read from and its faces are as read (or refined by refine_for_warp: OBJ,
/// OFF and PLY put each face's pieces where it was, docs/refinement.md), else a fresh file of the shared
/// geometry (OBJ/PLY/OFF as text with shortest round-trip numbers, STL as ascii).
/// \throw LossError naming what `format` cannot hold, e.g.
///        "STL cannot hold texture coordinates (vt) of mesh.obj; write .obj or .ply";
///        Error when a position, normal or uv is NaN or infinite (nothing is written).
std::string serialize_mesh(const Mesh& mesh, MeshFormat format);

/// serialize_mesh handing the bytes to `sink` piece by piece, in order, instead of building one
/// string: the lossless OBJ and PLY rewrites pass unchanged spans of the source straight through
/// and their edited records in pieces of about 1 MiB (what write_mesh streams into the file).
/// \throw as serialize_mesh; a LossError may come after some pieces were handed on.
void serialize_mesh(const Mesh& mesh, MeshFormat format, const ByteSink& sink);

/// Writes `mesh` to `path` in the format of its extension, atomically (write_file_atomically):
/// on any failure the previous file at `path` is left as it was and no partial file remains.
/// `path` may be the file the mesh was read from (read_mesh holds the whole file in memory).
/// \throw InputError for an unknown extension; LossError as serialize_mesh, prefixed with
///        `path: `; Error when the file cannot be written.
void write_mesh(const Mesh& mesh, const std::string& path, const RunOptions& run = {});

}  // namespace warpkit
