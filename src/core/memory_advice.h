#pragma once
// The core's one operating-system hint, in one place: big arrays written once (a binding's
// influences, the polygoniser's per-sample grids, a mesh file's bytes and the arrays parsed from
// it, the rest points a rig is bound to) asked to be backed by transparent huge pages before
// their first write. On Linux (THP in "madvise" mode) that turns some 20,000 4-KiB page
// faults of a million-point bind or a 256³ grid into a few dozen; anywhere else — the WebAssembly
// build, other systems — the call compiles to nothing and the results are the same, so the
// core stays portable C++17. Advice only: it never changes what is computed. Beside it, the
// allocation policy that the CLI's process (and the benchmarks measuring it) sets at start-up,
// keep_freed_memory; the library itself never sets it.

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace warpkit::memory {

/// Advises transparent huge pages over the whole 2-MiB pages inside [data, data + bytes); does
/// nothing for less than 4 MiB or without Linux's madvise. (The bind's 8,000,008-byte offsets
/// of a million points, under the 8 MiB this was, took 18 ms of 4-KiB faults to zero here.)
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
  if (bytes < 2 * huge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

/// v.reserve(n), with the advice over the new storage before anything is written to it (a
/// std::vector or std::string; capacity is not touched memory). When v holds elements they are
/// copied after the advice: reserve() would copy them into fresh 4-KiB pages first (the wires
/// bind's growing influence list spent 48 ms so, 2026-12-24).
template <class Container>
void reserve_huge(Container& v, std::size_t n) {
  if (n <= v.capacity()) return;
  if (v.empty()) {
    v.reserve(n);
    advise_huge_pages(v.data(), v.capacity() * sizeof(*v.data()));
    return;
  }
  Container grown;
  grown.reserve(n);
  advise_huge_pages(grown.data(), grown.capacity() * sizeof(*grown.data()));
  grown.insert(grown.end(), v.begin(), v.end());
  v.swap(grown);
}

/// Keeps freed memory in the process (docs/performance.md, "Allocation in the frame loop"):
/// glibc hands a freed buffer of megabytes back to the kernel when its heuristics say so, and
/// the next frame's, repeat's or file's buffer of the same size then faults every page in
/// again — on these VMs several microseconds a page, more than the warp itself. A policy for a
/// process that runs once and exits, called by the CLI's main and by the benchmarks that
/// measure it: the library never calls it, and Python, Blender and the browser keep their own
/// allocators' settings. Nothing without glibc.
inline void keep_freed_memory() {
#if defined(__GLIBC__)
  constexpr int kThreshold = 256 << 20;   // 256 MiB: larger buffers still come from mmap
  mallopt(M_MMAP_THRESHOLD, kThreshold);  // (fixes it, so glibc no longer adapts it)
  mallopt(M_TRIM_THRESHOLD, kThreshold);
#endif
}

}  // namespace warpkit::memory
