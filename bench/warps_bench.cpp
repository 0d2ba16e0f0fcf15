// Global warps over a million points: apply and Jacobian, with a plain copy of the same buffer as
// the baseline measured in the same run (memory bandwidth floor).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace {

constexpr std::size_t kPoints = 1'000'000;

const std::vector<double>& points() {
  static const std::vector<double> p = [] {
    std::vector<double> v(3 * kPoints);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    for (double& x : v) x = u(rng);
    return v;
  }();
  return p;
}

void BM_copy_baseline(benchmark::State& state) {
  std::vector<double> out(points().size());
  for (auto _ : state) {
    std::copy(points().begin(), points().end(), out.begin());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * kPoints));
}

template <class W>
void run_apply(benchmark::State& state, const W& warp) {
  std::vector<double> out(points().size());
  for (auto _ : state) {
    warp.apply(warpkit::points_view(points().data(), kPoints), warpkit::points_view(out.data(), kPoints));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * kPoints));
}

template <class W>
void run_jacobian(benchmark::State& state, const W& warp) {
  std::vector<warpkit::Mat3> out(kPoints);
  for (auto _ : state) {
    warp.jacobian(warpkit::points_view(points().data(), kPoints), out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * kPoints));
}

warpkit::MapWarp<warpkit::Twist> twist() { return warpkit::MapWarp<warpkit::Twist>(warpkit::Twist({warpkit::Axis::z, {0, 0, 0}, 0.8, {-1, 1}})); }
warpkit::MapWarp<warpkit::Bend> bend() {
  warpkit::Bend::Options o;
  o.rate = 0.5;
  o.range = {-1, 1};
  return warpkit::MapWarp<warpkit::Bend>(warpkit::Bend(o));
}

void BM_twist_apply(benchmark::State& s) { run_apply(s, twist()); }
void BM_twist_jacobian(benchmark::State& s) { run_jacobian(s, twist()); }
void BM_bend_apply(benchmark::State& s) { run_apply(s, bend()); }
void BM_bend_jacobian(benchmark::State& s) { run_jacobian(s, bend()); }

}  // namespace

BENCHMARK(BM_copy_baseline)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_twist_apply)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_twist_jacobian)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_apply)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_jacobian)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK_MAIN();
