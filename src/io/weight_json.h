#pragma once
/// \file weight_json.h (internal)
/// A stage's `weight` field (core/weight.h, docs/rig-format.md "Weights and masks"), read and
/// written in canonical form:
///   w                                  a number in [0, 1] (1 is the default and omitted)
///   {"vertex_property": NAME}          a PLY vertex property of the input mesh
///   {"file": PATH}                     one number per vertex, relative to the rig file
///   {"mask": "sphere", "center", "radius", "falloff", "invert"}
///   {"mask": "box", "min", "max", "margin", "falloff", "invert"}
///   {"mask": "gradient", "axis", "range", "falloff", "invert"}
///   {"mask": "curve", "curve", "radius", "falloff", "invert"}

#include <optional>
#include <string>

#include "io/json_reader.h"
#include "io/json_writer.h"
#include "warpkit/core/weight.h"

namespace warpkit::rig_detail {

/// \throw InputError at the JSON path of the offending field. `directory`: the rig file's
/// directory, kept with a file source (StageWeight::directory).
StageWeight parse_weight(const json::Value& value, const std::string& directory);

/// The canonical JSON of `weight`; nullopt for the default (the constant 1), which is omitted.
std::optional<json::Ordered> write_weight(const StageWeight& weight);

}  // namespace warpkit::rig_detail
