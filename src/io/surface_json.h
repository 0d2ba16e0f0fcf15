#pragma once
/// \file surface_json.h (internal)
/// The SURFACE JSON object shared by rig files (the `surface` deformer's reference/deformed) and
/// surface files (io/surface_file.h):
///   {"type": "bspline_surface"|"bezier_surface", "size": [nu, nv], "degree": [pu, pv],
///    "points": [...], "knots_u", "knots_v", "weights"}
/// Defined in rig_local.cpp.

#include "io/json_reader.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit::rig_detail {

/// Parses one SURFACE object. \throw InputError at the JSON path of the offending field
/// (errors of Surface::bspline/bezier re-attributed to `value`'s file and path).
Surface parse_surface(const json::Value& value);

}  // namespace warpkit::rig_detail
