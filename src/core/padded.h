#pragma once
// One thread's buffer in an array of buffers filled in parallel, alone on its cache line. A
// std::vector's or std::string's size and pointers change with every append, so two threads
// appending to neighbouring buffers of a plain array bounce one cache line between their cores
// (false sharing): in the OBJ writer that cost two threads their whole gain over one.

#include <cstddef>

namespace warpkit {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
struct alignas(kCacheLine) Padded {
  T value;
};

}  // namespace warpkit
