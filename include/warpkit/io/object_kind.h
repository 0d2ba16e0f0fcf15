#pragma once
/// \file object_kind.h
/// Telling the three kinds of input file apart: a polygon mesh (.obj .ply .stl .off, mesh_io.h),
/// a parametric-surface file (.json, surface_file.h) and an implicit scene (.json whose
/// top-level object has a "field" key, scene_json.h).

#include <string>
#include <string_view>

namespace warpkit {

enum class ObjectKind {
  mesh,      ///< a polygon mesh file, format by extension (mesh_io.h)
  surfaces,  ///< a parametric-surface file (docs/representations.md)
  scene      ///< an implicit scene (docs/implicit.md)
};

/// Whether a path names a JSON file (surfaces or a scene): it ends in ".json", any case.
/// Every other path is read as a mesh, its format by extension.
bool is_json_path(const std::string& path);

/// Which kind of JSON file `text` is: a scene when its top-level object has a "field" key, else
/// surfaces. Decided by one streaming pass that stops at that key, without building the
/// document; malformed text (or nesting deeper than the readers accept) answers surfaces, whose
/// reader then reports the error with its line.
ObjectKind json_object_kind(std::string_view text);

}  // namespace warpkit
