// Implicit surfaces: batch field evaluation and polygonisation, plain and warped (field vs mesh
// mode), then the demo's implicit scene (bench/data/implicit_scene.json, twisted by
// bench/data/implicit_twist.json: what `warpkit demo` writes) at resolution 256, dense against
// sparse and 1 against 2 threads in interleaved rounds (docs/performance.md, issue 11 targets 4
// and 6). Run from the repository root: build/release/bench/warpkit_implicit_bench
// [--demo-rounds=N] [--demo-resolution=N] [--demo-data=DIR] [--demo-json=PATH]
// (--demo-rounds=0 skips the demo table; DIR holds the two JSON files, default bench/data).
#include <benchmark/benchmark.h>
#include <omp.h>

#include "warpkit/warps/barr.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "warpkit/core/rig.h"
#include "warpkit/implicit/field.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/scene_json.h"

namespace {

using namespace warpkit;
using namespace warpkit::implicit;

FieldPtr scene() {
  auto box = std::make_shared<Box>(Vec3::Zero(), Vec3(2, 0.6, 2), 0.1);
  auto hole = std::make_shared<Cylinder>(Vec3(0.4, 0, 0), Vec3(0, 1, 0), 0.2, 2.0);
  auto blob = std::make_shared<Blob>(std::vector<Vec3>{Vec3(-0.5, 0, 1), Vec3(0, 0, 1.2)},
                                     std::vector<double>{0.8, 0.6}, 0.5);
  auto drilled = std::make_shared<Csg>(CsgOperation::difference, std::vector<FieldPtr>{box, hole});
  return std::make_shared<Csg>(CsgOperation::union_, std::vector<FieldPtr>{drilled, blob}, 0.1);
}

void BM_field_values(benchmark::State& state) {
  const FieldPtr f = scene();
  const Eigen::Index n = state.range(0);
  PointMatrix points = PointMatrix::Random(n, 3) * 2.0;
  std::vector<double> values(static_cast<std::size_t>(n));
  for (auto _ : state) {
    f->values(ConstPointsView(points.data(), n, 3), values.data());
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_field_values)->Arg(1 << 20)->Unit(benchmark::kMillisecond);

void BM_polygonize_plain(benchmark::State& state) {
  const FieldPtr f = scene();
  PolygonizeOptions o;
  o.resolution = static_cast<int>(state.range(0));
  std::size_t triangles = 0;
  for (auto _ : state) triangles = polygonize(*f, o).mesh.triangles.size();
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_polygonize_plain)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_polygonize_twisted(benchmark::State& state) {
  const FieldPtr f = scene();
  Twist::Options twist;
  twist.rate = 1.2;  // about z, unbounded
  auto warp = std::make_shared<MapWarp<Twist>>(Twist(twist));
  PolygonizeOptions o;
  o.resolution = static_cast<int>(state.range(0));
  o.mode = state.range(1) ? PolygonizeMode::mesh : PolygonizeMode::field;
  PolygonizeStats stats;
  for (auto _ : state) stats = polygonize(f, warp, o).stats;
  state.counters["centroid_dev_cells"] = stats.max_centroid_deviation / stats.cell;
}
// Args: resolution, mode (0 field, 1 mesh).
BENCHMARK(BM_polygonize_twisted)->Args({96, 0})->Args({96, 1})->Unit(benchmark::kMillisecond);

// --- the demo scene: dense vs sparse, 1 vs 2 threads ------------------------------------------

struct DemoConfig {
  const char* name;
  bool dense;
  int threads;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Wall time of polygonize() alone (no file I/O), the median of `rounds` interleaved rounds.
void demo_table(int rounds, int resolution, const std::string& data, const std::string& json_path) {
  const FieldPtr field = read_scene(data + "/implicit_scene.json").field;
  const auto rig = std::make_shared<const Rig>(read_rig(data + "/implicit_twist.json"));
  const DemoConfig configs[] = {{"dense_1t", true, 1}, {"dense_2t", true, 2}, {"sparse_1t", false, 1}, {"sparse_2t", false, 2}};
  std::vector<std::vector<double>> seconds(std::size(configs)), cpu(std::size(configs));
  PolygonizeStats stats[std::size(configs)];
  const int threads_before = omp_get_max_threads();
  for (int round = 0; round < rounds; ++round)
    for (std::size_t c = 0; c < std::size(configs); ++c) {
      PolygonizeOptions o;
      o.resolution = resolution;
      o.dense = configs[c].dense;
      o.measure_deviation = false;  // what `warpkit polygonize` does without --stats
      omp_set_num_threads(configs[c].threads);
      const auto start = std::chrono::steady_clock::now();
      const std::clock_t cpu_start = std::clock();
      const PolygonizeResult r = polygonize(field, rig, o);
      cpu[c].push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
      seconds[c].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      stats[c] = r.stats;
      benchmark::DoNotOptimize(r.mesh.positions.data());
    }
  omp_set_num_threads(threads_before);
  std::printf("\npolygonize, demo implicit scene at resolution %d (%d x %d x %d cells), median of %d rounds:\n",
              resolution, stats[0].cells[0], stats[0].cells[1], stats[0].cells[2], rounds);
  double m[std::size(configs)];
  for (std::size_t c = 0; c < std::size(configs); ++c) {
    m[c] = median(seconds[c]);
    std::printf("  %-10s %8.3f s wall %8.3f s cpu  (%zu samples evaluated, %zu blocks tested)\n", configs[c].name,
                m[c], median(cpu[c]), stats[c].evaluated_samples, stats[c].tested_blocks);
  }
  const double sparse_speedup = m[1] / m[3], threads_dense = m[0] / m[1], threads_sparse = m[2] / m[3];
  std::printf("  sparse speed-up (2 threads): %.2fx; 2 threads vs 1: dense %.2fx, sparse %.2fx (target >= 1.8x)\n",
              sparse_speedup, threads_dense, threads_sparse);
  std::printf("  target 6: sparse_2t %.3f s plus reading and writing the mesh <= 1.2 s (see docs/performance.md)\n",
              m[3]);
  if (json_path.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(json_path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream out(json_path);
  out << "{\"resolution\": " << resolution << ", \"rounds\": " << rounds;
  for (std::size_t c = 0; c < std::size(configs); ++c) out << ", \"" << configs[c].name << "_s\": " << m[c];
  out << ", \"sparse_speedup\": " << sparse_speedup << ", \"threads_speedup_dense\": " << threads_dense
      << ", \"threads_speedup_sparse\": " << threads_sparse << "}\n";
  if (!out) std::fprintf(stderr, "cannot write %s\n", json_path.c_str());
}

// Consumes --demo-* from argv (Google Benchmark refuses flags it does not know).
std::string take_flag(int& argc, char** argv, const char* name, const std::string& fallback) {
  const std::string prefix = std::string("--") + name + "=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0) {
      const std::string value = argv[i] + prefix.size();
      std::copy(argv + i + 1, argv + argc, argv + i);
      --argc;
      return value;
    }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = std::stoi(take_flag(argc, argv, "demo-rounds", "3"));
  const int resolution = std::stoi(take_flag(argc, argv, "demo-resolution", "256"));
  const std::string json = take_flag(argc, argv, "demo-json", "");
  const std::string data = take_flag(argc, argv, "demo-data", "bench/data");  // run from the repository root
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (rounds > 0) demo_table(rounds, resolution, data, json);
  return 0;
}
