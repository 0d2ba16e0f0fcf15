// Mesh I/O throughput (issue 11 target 5: OBJ parse ≥ 1 GB/s on both cores, OBJ write ≥ 600 MB/s,
// binary PLY parse and write ≥ 3 GB/s, a quarter of memcpy). Files are generated in memory: a
// 1000 × 1000 vertex grid with slightly irregular coordinates and 2 million triangles. Reported
// as bytes/second of file (bytes_per_second), beside a memcpy of the same bytes in the same run
// (BM_CopyObjBytes, BM_CopyPlyBytes: into a buffer already touched, as the parsers' output
// arrays are reused from one iteration to the next). bench/io_end_to_end.py turns these into
// MB/s and ratios in build/bench/results.json.
#include <benchmark/benchmark.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <charconv>
#include <cstring>
#include <string>

#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/mesh.h"

namespace {

constexpr int kSide = 1000;  // kSide² vertices

double height(int i, int j) { return 0.001 * ((i * 7919 + j * 104729) % 1000) / 3.0; }

void append(std::string& s, double v) {
  char buf[32];
  s.append(buf, std::to_chars(buf, buf + 32, v).ptr);
}

const std::string& grid_obj() {
  static const std::string text = [] {
    std::string s = "# generated grid\n";
    s.reserve(100u << 20);
    for (int i = 0; i < kSide; ++i)
      for (int j = 0; j < kSide; ++j) {
        s += "v ";
        append(s, i / 999.0);
        s += ' ';
        append(s, j / 999.0);
        s += ' ';
        append(s, height(i, j));
        s += '\n';
      }
    for (int i = 0; i + 1 < kSide; ++i)
      for (int j = 0; j + 1 < kSide; ++j) {
        const int a = i * kSide + j + 1, b = a + 1, c = a + kSide, d = c + 1;
        s += "f " + std::to_string(a) + ' ' + std::to_string(b) + ' ' + std::to_string(d) + '\n';
        s += "f " + std::to_string(a) + ' ' + std::to_string(d) + ' ' + std::to_string(c) + '\n';
      }
    return s;
  }();
  return text;
}

const std::string& grid_ply() {
  static const std::string bytes = [] {
    const int faces = 2 * (kSide - 1) * (kSide - 1);
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(kSide * kSide) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
    const auto put = [&](const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); };
    for (int i = 0; i < kSide; ++i)
      for (int j = 0; j < kSide; ++j) {
        const float v[3] = {static_cast<float>(i / 999.0), static_cast<float>(j / 999.0), static_cast<float>(height(i, j))};
        put(v, sizeof v);
      }
    for (int i = 0; i + 1 < kSide; ++i)
      for (int j = 0; j + 1 < kSide; ++j) {
        const int a = i * kSide + j, b = a + 1, c = a + kSide, d = c + 1;
        const unsigned char three = 3;
        const int t1[3] = {a, b, d}, t2[3] = {a, d, c};
        put(&three, 1);
        put(t1, sizeof t1);
        put(&three, 1);
        put(t2, sizeof t2);
      }
    return s;
  }();
  return bytes;
}

/// Moves every vertex a little (a translation), so every position is rewritten.
void shift_all(warpkit::Mesh& m) {
  for (std::size_t k = 0; k < m.positions.size(); ++k) m.positions[k] += 0.125;
}

void BM_ParseObj(benchmark::State& state) {
  const std::string& text = grid_obj();
  for (auto _ : state) {
    warpkit::Mesh m = warpkit::parse_mesh(text, warpkit::MeshFormat::obj, "grid.obj");
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
}

/// Writes `m` as `format` through the streaming serialize_mesh into a buffer reused from one
/// iteration to the next (what write_mesh hands to the file), so the figure is the writer's and
/// not the allocator's; compare with BM_Copy*Bytes.
void serialize_into_buffer(benchmark::State& state, const warpkit::Mesh& m, warpkit::MeshFormat format,
                           std::size_t size_hint) {
  std::string buffer(2 * size_hint, '\0');
  std::size_t used = 0;
  const warpkit::ByteSink sink = [&](std::string_view piece) {
    if (used + piece.size() > buffer.size()) buffer.resize(2 * (used + piece.size()));
    std::memcpy(&buffer[used], piece.data(), piece.size());
    used += piece.size();
  };
  std::size_t bytes = 0;
  for (auto _ : state) {
    used = 0;
    warpkit::serialize_mesh(m, format, sink);
    bytes = used;
    benchmark::DoNotOptimize(buffer.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
}

void BM_SerializeObjDeformed(benchmark::State& state) {
  warpkit::Mesh m = warpkit::parse_mesh(grid_obj(), warpkit::MeshFormat::obj, "grid.obj");
  shift_all(m);
  serialize_into_buffer(state, m, warpkit::MeshFormat::obj, grid_obj().size());
}

void BM_ParsePlyBinary(benchmark::State& state) {
  const std::string& bytes = grid_ply();
  for (auto _ : state) {
    warpkit::Mesh m = warpkit::parse_mesh(bytes, warpkit::MeshFormat::ply, "grid.ply");
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes.size()));
}

void BM_SerializePlyBinaryDeformed(benchmark::State& state) {
  warpkit::Mesh m = warpkit::parse_mesh(grid_ply(), warpkit::MeshFormat::ply, "grid.ply");
  shift_all(m);
  serialize_into_buffer(state, m, warpkit::MeshFormat::ply, grid_ply().size());
}

/// memcpy of `bytes` into a buffer touched once before the loop: the memory speed of this machine.
void copy_bytes(benchmark::State& state, const std::string& bytes) {
  std::string copy(bytes.size(), '\0');
  for (auto _ : state) {
    std::memcpy(copy.data(), bytes.data(), bytes.size());
    benchmark::DoNotOptimize(copy.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes.size()));
}
void BM_CopyObjBytes(benchmark::State& state) { copy_bytes(state, grid_obj()); }
void BM_CopyPlyBytes(benchmark::State& state) { copy_bytes(state, grid_ply()); }

BENCHMARK(BM_ParseObj)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SerializeObjDeformed)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParsePlyBinary)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SerializePlyBinaryDeformed)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CopyObjBytes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CopyPlyBytes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Freed arrays are reused by the next iteration instead of being returned to the kernel and
  // faulted in again (a page fault costs ~10 µs on these VMs): the figures are the parsers' and
  // writers' on warm memory, as the memcpy they are compared with. The first-touch cost of a
  // fresh process is in the end-to-end figures (bench/io_end_to_end.py).
  mallopt(M_MMAP_MAX, 0);  // every block from the heap, even those over 32 MiB
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
