#pragma once
// What warpkit.Rig holds: the rig and the name its errors give as the file.
#include <string>

#include "warpkit/core/rig.h"

namespace warpkit::python {

struct RigHandle {
  Rig rig;
  std::string source_name = "<rig>";  ///< the path given to read_rig, or from_json's name
};

}  // namespace warpkit::python
