// Global warps over a million points: apply and Jacobian, with a plain copy of the same buffer as
// the baseline measured in the same run (memory bandwidth floor). Each warp runs on the vector
// path (the best instruction set, warps/simd.h) and on the scalar per-point loops ("_scalar"),
// in float64 and float32 ("_f32"), so the ratios of issue 11 come from one run: twist and bend
// against the shear, vector against scalar, float32 against float64.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"
#include "warpkit/warps/simd.h"
#if WARPKIT_HAVE_SIMD && defined(__x86_64__)
#include "warps/sleef_wide.h"
#endif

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

const std::vector<float>& points_f32() {
  static const std::vector<float> p(points().begin(), points().end());
  return p;
}

void BM_copy_baseline_f32(benchmark::State& state) {
  std::vector<float> out(points_f32().size());
  for (auto _ : state) {
    std::copy(points_f32().begin(), points_f32().end(), out.begin());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * kPoints));
}

template <class W>
void run_apply_f32(benchmark::State& state, const W& warp) {
  std::vector<float> out(points_f32().size());
  for (auto _ : state) {
    warp.apply(warpkit::points_view(points_f32().data(), kPoints), warpkit::points_view(out.data(), kPoints));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * kPoints));
}

/// Runs `f` with the scalar per-point loops selected, then restores the best target.
template <class F>
void scalar(benchmark::State& state, F&& f) {
  warpkit::set_simd_target("scalar");
  f(state);
  warpkit::set_simd_target("");
}

template <class W>
void run_jacobian(benchmark::State& state, const W& warp) {
  // Zero-filled, so its pages are touched before the timing (Mat3's default constructor leaves
  // the storage untouched, and a first touch inside the loop timed page faults, not the warp).
  std::vector<warpkit::Mat3> out(kPoints, warpkit::Mat3::Zero());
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

warpkit::MapWarp<warpkit::Taper> taper() {
  return warpkit::MapWarp<warpkit::Taper>(warpkit::Taper({warpkit::Axis::z, {0, 0, 0}, 0.4, {-1, 1}}));
}
warpkit::MapWarp<warpkit::Shear> shear() {
  warpkit::Shear::Options o;
  o.rate = 0.5;
  o.range = {-1, 1};
  return warpkit::MapWarp<warpkit::Shear>(warpkit::Shear(o));
}

#if WARPKIT_HAVE_SIMD && defined(__x86_64__)
/// The floor under the vectorised twist: SLEEF's 1-ulp sincos alone (what the twist calls, at
/// the widest width the CPU has) of a million angles in (−0.4, 0.4) (the twist's half-angles
/// 0.4·z), in the twist's runs of 64 and blocks of 4096 over the threads. Nothing is read from
/// memory or written to it: the angles are made in L1 from their index. Target 1's "twist within 2× a shear" needs sincos + the warp's loads, arithmetic and
/// stores within two shears (docs/performance.md, "The floors under two targets").
void BM_sincos_floor(benchmark::State& state) {
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (!avx512 && !(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))) {
    state.SkipWithError("SLEEF's wide sincos needs AVX2 and FMA or AVX-512");
    return;
  }
  constexpr std::size_t kRun = 64, kBlock = 4096;
  double checksum = 0;
  for (auto _ : state) {
#pragma omp parallel for schedule(static) reduction(+ : checksum)
    for (std::size_t b = 0; b < kPoints / kBlock; ++b) {
      alignas(64) double t[kRun], sn[kRun], cs[kRun];
      double sum = 0;
      for (std::size_t r = b * kBlock; r < (b + 1) * kBlock; r += kRun) {
        const double first = 0.8 / kPoints * static_cast<double>(r) - 0.4;
        for (int j = 0; j < static_cast<int>(kRun); ++j) t[j] = first + 0.8 / kPoints * j;
        if (avx512)
          warpkit::simd::sincos_avx512(t, sn, cs, kRun);
        else
          warpkit::simd::sincos_avx2(t, sn, cs, kRun);
        sum += sn[0] + cs[kRun - 1];
      }
      checksum += sum;
    }
    benchmark::DoNotOptimize(checksum);
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * (kPoints / kBlock) * kBlock));
}
#endif

void BM_twist_apply(benchmark::State& s) { run_apply(s, twist()); }
void BM_twist_jacobian(benchmark::State& s) { run_jacobian(s, twist()); }
void BM_bend_apply(benchmark::State& s) { run_apply(s, bend()); }
void BM_bend_jacobian(benchmark::State& s) { run_jacobian(s, bend()); }
void BM_taper_apply(benchmark::State& s) { run_apply(s, taper()); }
void BM_taper_jacobian(benchmark::State& s) { run_jacobian(s, taper()); }
void BM_shear_apply(benchmark::State& s) { run_apply(s, shear()); }
void BM_shear_jacobian(benchmark::State& s) { run_jacobian(s, shear()); }
void BM_shear_apply_in_place(benchmark::State& state) {
  std::vector<double> p = points();
  const auto w = shear();
  for (auto _ : state) {
    w.apply(warpkit::as_const(warpkit::points_view(p.data(), kPoints)), warpkit::points_view(p.data(), kPoints));
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * kPoints));
}

void BM_twist_apply_f32(benchmark::State& s) { run_apply_f32(s, twist()); }
void BM_bend_apply_f32(benchmark::State& s) { run_apply_f32(s, bend()); }
void BM_taper_apply_f32(benchmark::State& s) { run_apply_f32(s, taper()); }
void BM_shear_apply_f32(benchmark::State& s) { run_apply_f32(s, shear()); }

void BM_twist_apply_scalar(benchmark::State& s) { scalar(s, [](auto& st) { run_apply(st, twist()); }); }
void BM_twist_jacobian_scalar(benchmark::State& s) { scalar(s, [](auto& st) { run_jacobian(st, twist()); }); }
void BM_bend_apply_scalar(benchmark::State& s) { scalar(s, [](auto& st) { run_apply(st, bend()); }); }
void BM_bend_jacobian_scalar(benchmark::State& s) { scalar(s, [](auto& st) { run_jacobian(st, bend()); }); }
void BM_taper_apply_scalar(benchmark::State& s) { scalar(s, [](auto& st) { run_apply(st, taper()); }); }
void BM_shear_apply_scalar(benchmark::State& s) { scalar(s, [](auto& st) { run_apply(st, shear()); }); }

}  // namespace

BENCHMARK(BM_copy_baseline)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_copy_baseline_f32)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_shear_apply)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_shear_apply_in_place)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_shear_jacobian)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
#if WARPKIT_HAVE_SIMD && defined(__x86_64__)
BENCHMARK(BM_sincos_floor)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
#endif
BENCHMARK(BM_twist_apply)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_twist_jacobian)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_apply)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_jacobian)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_taper_apply)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_taper_jacobian)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_shear_apply_f32)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_twist_apply_f32)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_apply_f32)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_taper_apply_f32)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_shear_apply_scalar)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_twist_apply_scalar)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_twist_jacobian_scalar)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_apply_scalar)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_bend_jacobian_scalar)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_taper_apply_scalar)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK_MAIN();
