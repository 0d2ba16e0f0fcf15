// Fuzz target: binding files (docs/binding-format.md). Input starting with the magic is read as a
// whole file; any other input is taken as a payload and given a valid header and checksum, so
// the fuzzer reaches the payload's structure checks too (a checksum it cannot guess would stop
// it at byte 24). A binding that parses is reused with kRig on its own positions and deformed:
// the seeds are `warpkit bind` files of kRig (corpus/binding), so forged influences reach
// reuse_binding's checks and deform. Any input must either work or throw warpkit::InputError.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "warpkit/core/errors.h"
#include "warpkit/io/binding_file.h"
#include "warpkit/io/rig.h"
#include "warps/fingerprint.h"

namespace {

const char* kRig = R"({"deformers": [
  {"type": "twist", "axis": "x", "rate": 0.3},
  {"type": "wires", "wires": [{"radius": 0.8,
    "reference": {"type": "polyline", "points": [[-1, 0, 0], [0, 0.1, 0], [1, 0, 0]]},
    "deformed": {"type": "polyline", "points": [[-1, 0, 0], [0, 0.4, 0.2], [1, 0, 0.5]]}}]},
  {"type": "points", "reference": [[0, 0, 0]], "deformed": [[0, 0, 0.3]], "radius": 0.7}]})";

std::string with_header(std::string_view payload) {
  std::string file("WKBIND\r\n", 8);
  auto put = [&file](std::uint64_t v, int bytes) {
    for (int k = 0; k < bytes; ++k) file.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  warpkit::local::Fingerprint checksum;
  checksum.bytes(payload.data(), payload.size());
  put(1, 4);  // version
  put(0, 4);  // flags
  put(payload.size(), 8);
  put(checksum.value(), 8);
  return file.append(payload);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const warpkit::Rig rig = warpkit::parse_rig(kRig, "fuzz.json");
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::string file = input.substr(0, 6) == "WKBIND" ? std::string(input) : with_header(input);
  try {
    const warpkit::StoredBinding stored = warpkit::parse_binding(file, "fuzz.wkb");
    const warpkit::PointMatrix& rest = stored.binding.rest;
    warpkit::RigBinding b =
        warpkit::reuse_binding(stored, rig, warpkit::ConstPointsView(rest.data(), rest.rows(), 3));
    warpkit::PointMatrix out(rest.rows(), 3);
    std::vector<warpkit::Mat3> jacobians(static_cast<std::size_t>(rest.rows()));
    warpkit::deform(rig, b, warpkit::PointsView(out.data(), out.rows(), 3), jacobians.data());
  } catch (const warpkit::InputError&) {
  }
  return 0;
}
