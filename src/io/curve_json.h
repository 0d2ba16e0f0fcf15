#pragma once
/// \file curve_json.h (internal)
/// The CURVE and SURFACE objects of rig files (docs/rig-format.md) and surface files
/// (io/surface_file.h), read and written in canonical form, and the helpers the local
/// deformers' entries share.
///   CURVE   {"type": "polyline"|"bezier"|"bspline", "points", "degree", "knots", "weights",
///   "closed"} SURFACE {"type": "bspline_surface"|"bezier_surface", "size": [nu, nv], "degree":
///   [pu, pv],
///            "points", "knots_u", "knots_v", "weights"}

#include <string>

#include "io/json_reader.h"
#include "io/json_writer.h"
#include "warpkit/core/falloff.h"
#include "warpkit/curves/curve.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit::rig_detail {

/// \throw InputError at the JSON path of the offending field (errors of Curve's constructors
/// re-attributed to `value`'s file and path).
Curve parse_curve(const json::Value& value);
json::Ordered write_curve(const Curve& curve);

/// \throw InputError as parse_curve.
Surface parse_surface(const json::Value& value);
json::Ordered write_surface(const Surface& surface);

/// A library error (file "<curve>", "<wires>", …, location relative to the object it was
/// given) re-attributed to the rig file under the JSON path `base`.
[[noreturn]] void rethrow_at(const InputError& e, const std::string& file, const std::string& base);

/// An axis field: "x", "y" or "z". \throw InputError `expected "x", "y" or "z", got …`.
Axis parse_axis(const json::Value& v);

/// Optional `falloff` (default smooth), `rotation` (default 1, in [0, 1]) and `localization`
/// (default 1, > 0) fields, with the constructors' messages.
Falloff parse_falloff(json::Object& o);
double parse_rotation(json::Object& o);
double parse_localization(json::Object& o);

}  // namespace warpkit::rig_detail
