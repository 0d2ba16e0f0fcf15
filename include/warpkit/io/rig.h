#pragma once
/// \file rig.h
/// Reading rig files: `{"deformers": [ {"type": "twist", ...}, ... ]}` (docs/rig-format.md).
/// Every error names the file and the JSON path: `rig.json: deformers[1].rate: expected a number, got "fast"`.

#include <string>
#include <string_view>

#include "warpkit/core/rig.h"

namespace warpkit {

/// Parses rig JSON text; `source_name` is the file name used in error messages.
/// \throw InputError on malformed JSON, unknown types or fields, wrong types, NaN, bad ranges.
Rig parse_rig(std::string_view text, const std::string& source_name);

/// Reads and parses a rig file. \throw InputError (including when it cannot be read).
Rig read_rig(const std::string& path);

}  // namespace warpkit
