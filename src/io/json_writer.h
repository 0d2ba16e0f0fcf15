#pragma once
/// \file json_writer.h (internal)
/// warpkit's canonical JSON text (the rig writer's, docs/rig-format.md "Canonical form"): keys
/// in the order they were inserted, 2-space indentation, an array of scalars on one line
/// (`[0, 0.5, 1]`), other arrays and objects one element per line, numbers in the shortest
/// form that reads back to the same double (number_text), a final newline.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit::json {

using Ordered = nlohmann::ordered_json;

Ordered vec3(const Vec3& v);
Ordered points(const std::vector<Vec3>& points);
Ordered numbers(const std::vector<double>& values);

/// The canonical text of `value`, ending in '\n'.
/// \throw Error on a non-finite number (JSON cannot hold it).
std::string canonical_text(const Ordered& value);

}  // namespace warpkit::json
