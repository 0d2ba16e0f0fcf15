// Fuzz target: rig JSON. Any input must either parse or throw warpkit::InputError - never crash,
// hang, leak or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "warpkit/core/errors.h"
#include "warpkit/io/rig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const warpkit::Rig rig = warpkit::parse_rig(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    const double p[6] = {0.1, 0.2, 0.3, -1.0, 2.0, 0.5};
    double q[6];
    // Bare points have no per-vertex weights: such a rig is refused there (a warpkit::Error).
    if (!rig.first_per_vertex_stage())
      rig.apply(warpkit::points_view(p, 2), warpkit::points_view(q, 2));
  } catch (const warpkit::InputError&) {
  }
  return 0;
}
