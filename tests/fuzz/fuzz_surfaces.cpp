// Fuzz target: surface files. Must parse or throw InputError; what parses serializes and reads
// back, and each surface is evaluated at the middle of its domain.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "warpkit/core/errors.h"
#include "warpkit/io/surface_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto surfaces =
        warpkit::parse_surfaces(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    (void)warpkit::parse_surfaces(warpkit::serialize_surfaces(surfaces), "fuzz-out.json");
    for (const warpkit::Surface& s : surfaces) {
      const auto& ku = s.knots_u();
      const auto& kv = s.knots_v();
      const double u = ku.empty() ? 0.5 : 0.5 * (ku.front() + ku.back());
      const double v = kv.empty() ? 0.5 : 0.5 * (kv.front() + kv.back());
      (void)s.point(u, v);
    }
  } catch (const warpkit::InputError&) {
  }
  return 0;
}
