#pragma once
/// \file scene_json.h
/// Reading implicit-surface scenes: `{"field": NODE}` where NODE is one of the field nodes of
/// implicit/field.h written as JSON (docs/implicit.md has the full format and an example):
///   {"type": "sphere", "center": [x,y,z], "radius": r}
///   {"type": "ellipsoid", "center": [..], "radii": [a,b,c]}
///   {"type": "box", "center": [..], "size": [sx,sy,sz], "rounding": 0}
///   {"type": "torus", "center": [..], "axis": [0,0,1], "major": R, "minor": r}
///   {"type": "cylinder", "center": [..], "axis": [0,0,1], "radius": r, "height": h}
///   {"type": "capsule", "a": [..], "b": [..], "radius": r}
///   {"type": "plane", "normal": [..], "offset": d}
///   {"type": "blob", "centers": [[..], ...], "radii": [...], "iso": 0.5}
///   {"type": "union" | "intersection" | "difference", "children": [NODE, ...], "blend": 0}
///   {"type": "transform", "translate": [..], "rotate": {"axis": [..], "angle": radians},
///    "scale": s, "child": NODE}
/// Fields shown with a value (rounding, torus/cylinder axis, iso, blend, translate, rotate,
/// scale) are optional with that default; all others are required. Same error rules as rigs:
/// every error names the file and the JSON path, unknown fields are errors, nesting deeper than
/// json::max_depth (64) is refused.

#include <string>

#include "warpkit/core/errors.h"
#include "warpkit/implicit/field.h"

namespace warpkit {

/// A parsed scene: the root field node.
struct Scene {
  implicit::FieldPtr field;
};

/// Parses scene JSON text; `source_name` is the file name used in error messages.
/// \throw InputError `SOURCE: PATH: message` for bad JSON or a bad node.
Scene parse_scene(const std::string& text, const std::string& source_name = "<input>");

/// Reads and parses a scene file. \throw InputError when it cannot be read or is invalid.
Scene read_scene(const std::string& path);

}  // namespace warpkit
