// Implicit surfaces: batch field evaluation and polygonisation, plain and warped (field vs mesh
// mode). Run: build/bench/warpkit_implicit_bench
#include <benchmark/benchmark.h>

#include "warpkit/warps/barr.h"

#include <cmath>
#include <optional>
#include <random>

#include "warpkit/implicit/field.h"
#include "warpkit/implicit/polygonize.h"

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

}  // namespace

BENCHMARK_MAIN();
