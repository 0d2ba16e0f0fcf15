#pragma once
/// \file rig_parsers.h (internal)
/// One parser per family of rig deformer, called by parse_rig (io/rig.h) with the deformer's
/// JSON object (its "type" already read). Each reads its fields, calls finish() and returns the warp.

#include <memory>
#include <string>

#include "io/json_reader.h"
#include "warpkit/core/warp.h"

namespace warpkit::rig_detail {

/// "twist", "taper", "bend", "shear" (warps/barr.h, warps/shear.h). nullptr if `type` is none of them.
std::shared_ptr<const Warp> parse_global_warp(json::Object& deformer, const std::string& type);

/// "wires", "points", "surface" (warps/wires.h, warps/points.h, warps/surface.h); nullptr if
/// `type` is none of them. Every error names the JSON path; unknown fields are errors.
std::shared_ptr<const Warp> parse_local_warp(json::Object& deformer, const std::string& type);

}  // namespace warpkit::rig_detail
