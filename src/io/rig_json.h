#pragma once
/// \file rig_json.h (internal)
/// The rig parser on a parsed JSON tree, for parse_rig/read_rig and the animated rig (tracks
/// read at a time through `tracks`; null: a track is an error).

#include <nlohmann/json.hpp>
#include <string>

#include "io/json_reader.h"
#include "warpkit/core/rig.h"

namespace warpkit::rig_detail {

/// \throw InputError as parse_rig.
Rig rig_from_json(const nlohmann::json& root, const std::string& file,
                  const json::TrackContext* tracks);

}  // namespace warpkit::rig_detail
