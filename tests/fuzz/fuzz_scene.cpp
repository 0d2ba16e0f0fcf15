// Fuzz target: implicit scene JSON. Must parse or throw InputError; a parsed field is evaluated.
#include <cstddef>
#include <cstdint>
#include <string>

#include "warpkit/core/errors.h"
#include "warpkit/implicit/field.h"
#include "warpkit/io/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const warpkit::Scene scene = warpkit::parse_scene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    const double p[6] = {0.1, 0.2, 0.3, -1.0, 2.0, 0.5};
    double v[2];
    scene.field->values(warpkit::points_view(p, 2), v);
  } catch (const warpkit::InputError&) {
  }
  return 0;
}
