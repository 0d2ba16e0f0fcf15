#pragma once
/// \file gltf_checks.h
/// Reading back what the glTF writer wrote, through tinygltf (the tests' independent reader).

#include <tiny_gltf.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace warpkit::test {

/// The floats of accessor `index` (tightly packed or strided), component by component.
inline std::vector<float> accessor_floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const int width = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  const int stride = a.ByteStride(v);
  std::vector<float> out;
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < width; ++c) {
      float f;
      std::memcpy(&f, m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset + i * stride + 4 * c, 4);
      out.push_back(f);
    }
  return out;
}

}  // namespace warpkit::test
