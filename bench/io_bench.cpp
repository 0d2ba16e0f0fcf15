// Mesh I/O throughput (issue 2: a million-vertex OBJ parses ≥ 3× tinyobjloader's ~60 MB/s;
// binary PLY near memory speed). Files are generated in memory: a 1000 × 1000 vertex grid with
// slightly irregular coordinates and 2 million triangles. Reported as bytes/second of file.
#include <benchmark/benchmark.h>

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

void BM_SerializeObjDeformed(benchmark::State& state) {
  warpkit::Mesh m = warpkit::parse_mesh(grid_obj(), warpkit::MeshFormat::obj, "grid.obj");
  shift_all(m);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string out = warpkit::serialize_mesh(m, warpkit::MeshFormat::obj);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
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
  for (auto _ : state) {
    const std::string out = warpkit::serialize_mesh(m, warpkit::MeshFormat::ply);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(grid_ply().size()));
}

/// memcpy of the same bytes: the "memory speed" binary PLY is compared with.
void BM_CopyPlyBytes(benchmark::State& state) {
  const std::string& bytes = grid_ply();
  for (auto _ : state) {
    std::string copy = bytes;
    benchmark::DoNotOptimize(copy.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes.size()));
}

BENCHMARK(BM_ParseObj)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SerializeObjDeformed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParsePlyBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SerializePlyBinaryDeformed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CopyPlyBytes)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
