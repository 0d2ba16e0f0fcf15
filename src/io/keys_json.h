#pragma once
/// \file keys_json.h (internal)
/// KEYS in rig files (docs/rig-format.md "KEYS"): a plain list `[[t, value], ...]` (linear) or
/// `{"keys": [[t, value], ...], "interp": "linear" | "smooth" | "step"}`. Written canonically:
/// the plain list for linear, the object otherwise.

#include "io/json_reader.h"
#include "io/json_writer.h"
#include "warpkit/core/keys.h"

namespace warpkit::rig_detail {

/// \throw InputError at the JSON path of the offending key or field.
KeyTrack parse_keys(const json::Value& value);
json::Ordered write_keys(const KeyTrack& keys);

}  // namespace warpkit::rig_detail
