#pragma once
/// \file rig.h
/// Reading and writing rig files: `{"deformers": [ {"type": "twist", ...}, ... ]}`
/// (docs/rig-format.md). Every error names the file and the JSON path:
/// `rig.json: deformers[1].rate: expected a number, got "fast"`.

#include <string>
#include <string_view>

#include "warpkit/core/rig.h"

namespace warpkit {

/// Parses rig JSON text; `source_name` is the file name used in error messages.
/// \throw InputError on malformed JSON, unknown types or fields, wrong types, NaN, bad ranges,
/// a stage name used twice.
Rig parse_rig(std::string_view text, const std::string& source_name);

/// Reads and parses a rig file. \throw InputError (including when it cannot be read).
Rig read_rig(const std::string& path);

/// The rig as JSON text in canonical form (docs/rig-format.md, "Canonical form"): keys in the
/// documented order, fields at their defaults omitted, 2-space indentation, shortest
/// round-trip numbers, a final newline. read_rig of the text deforms bit for bit as `rig`
/// does, and writing that again gives the same bytes.
/// \throw Error for a stage whose type is not registered (a warp built in code), or a value
/// JSON cannot hold (a half-bounded range).
std::string serialize_rig(const Rig& rig);

/// Changes one parameter of stage `stage`: `path` is a JSON path inside the stage's object
/// (`"rate"`, `"wires[0].radius"`, `"wires[0].deformed.points[2]"`, `"name"`, `"enabled"`),
/// `value` JSON text (`"0.2"`, `"[1, 0, 0]"`, `"\"wyvill\""`). The stage is written, changed
/// and parsed again, so a bad value gets exactly the message the same value in a file gets:
/// `<rig>: deformers[0].wires[0].radius: must be > 0, got -1` (the file name is the rig's
/// `source_name`, here "<rig>"). On an error the rig is unchanged.
/// \throw InputError; std::out_of_range for a stage index ≥ rig.size().
void set_parameter(Rig& rig, std::size_t stage, std::string_view path, std::string_view value,
                   const std::string& source_name = "<rig>");

/// The canonical JSON text of one stage's object (as serialize_rig writes it in the list).
std::string serialize_stage(const Rig& rig, std::size_t stage);

}  // namespace warpkit
