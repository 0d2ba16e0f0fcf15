// Parametric surfaces under a bend: the three modes of deform_surface on the 6×6 bicubic patch of
// docs/representations.md (examples/surfaces/patch.json). Run: build/bench/warpkit_surfaces_bench
#include <benchmark/benchmark.h>

#include <cmath>

#include "warpkit/surfaces/deform_surface.h"
#include "warpkit/warps/barr.h"

namespace {

using namespace warpkit;

Surface patch() {
  std::vector<Vec3> points;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double x = -1 + 0.4 * i, z = -1 + 0.4 * j;
      points.emplace_back(x, 0.1 * std::sin(3 * x) * std::cos(2 * z), z);
    }
  return Surface::bspline(3, 3, 6, 6, points);
}

MapWarp<Bend> bend() {
  Bend::Options o;
  o.axis = Axis::z;
  o.toward = Axis::x;
  o.rate = 0.8;
  return MapWarp<Bend>(Bend(o));
}

void run(benchmark::State& state, SurfaceMode mode) {
  const Surface s = patch();
  const MapWarp<Bend> warp = bend();
  SurfaceDeformOptions o;
  o.mode = mode;
  o.tessellation = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(deform_surface(s, warp, o));
}

void BM_surface_control(benchmark::State& state) { run(state, SurfaceMode::control); }
void BM_surface_exact(benchmark::State& state) { run(state, SurfaceMode::exact); }
void BM_surface_refit(benchmark::State& state) { run(state, SurfaceMode::refit); }

BENCHMARK(BM_surface_control)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_surface_exact)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_surface_refit)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
