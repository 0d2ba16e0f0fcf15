// Wires bind/deform on a million-vertex sphere with 8 cubic wires of 64 spans each (radius
// covering about a third of the vertices), beside the brute-force baseline (the closest point
// by 64 samples per span and a Newton polish, for every point and wire, no pruning) and a shear
// of the same points (the memory-bound pass deform is compared with, issue 11 target 3).
// Bind and deform run on 1 and 2 threads (target 4); BM_WiresBindSpans and
// BM_WiresBindVertices measure the cost growth (bench/wires_growth.py plots them; not run by
// default: --benchmark_filter=Growth).
//   ./build/bench/warpkit_wires_bench                   run (medians of 5)
//   ./build/bench/warpkit_wires_bench --write=DIR       also write DIR/sphere_1m.obj,
//   DIR/wires_1m.json
// See docs/performance.md.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/memory_advice.h"
#include "warpkit/core/warp.h"
#include "warpkit/warps/shear.h"
#include "warpkit/warps/wires.h"

using namespace warpkit;

namespace {

constexpr int kRings = 1000, kSegments = 1000;  // 1e6 vertices
constexpr int kWires = 8, kSpans = 64;
constexpr double kRadius = 0.13;

Vec3 on_sphere(double latitude, double longitude) {
  return Vec3(std::cos(latitude) * std::cos(longitude), std::cos(latitude) * std::sin(longitude),
              std::sin(latitude));
}

struct Scene {
  PointMatrix sphere;
  std::vector<Wire> wires;
};

/// A rings × segments latitude-longitude sphere and kWires wires of `spans` cubic spans each (the
/// same curves for every span count: more spans sample the same wobble more finely).
Scene make_scene(int rings = kRings, int segments = kSegments, int spans = kSpans) {
  Scene s;
  s.sphere.resize(static_cast<Eigen::Index>(rings) * segments, 3);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j)
      s.sphere.row(static_cast<Eigen::Index>(i) * segments + j) =
          on_sphere(M_PI * ((i + 0.5) / rings - 0.5), 2 * M_PI * j / segments).transpose();
  // Meridian arcs from latitude −60° to 60°, wobbling in longitude; the deformed copy bulges out.
  const int n = spans + 3;
  for (int k = 0; k < kWires; ++k) {
    std::vector<Vec3> r, w;
    for (int m = 0; m < n; ++m) {
      const double s01 = static_cast<double>(m) / (n - 1);
      const double lat = M_PI / 3 * (2 * s01 - 1);
      const double lon = 2 * M_PI * k / kWires + 0.1 * std::sin(3 * lat);
      r.push_back(on_sphere(lat, lon));
      w.push_back((1 + 0.15 * std::sin(M_PI * s01)) *
                  on_sphere(lat, lon + 0.05 * std::sin(2 * M_PI * s01)));
    }
    const Curve reference = Curve::bspline(3, r);
    Wire wire{reference, reference.with_points(w), {}};
    wire.options.radius = kRadius;
    s.wires.push_back(std::move(wire));
  }
  return s;
}

const Scene& scene() {
  static const Scene s = make_scene();
  return s;
}

ConstPointsView sphere_view() {
  return ConstPointsView(scene().sphere.data(), scene().sphere.rows(), 3);
}

/// OpenMP threads for one benchmark (its argument; 0: all cores), restored afterwards.
class Threads {
 public:
  explicit Threads(int n) : saved_(omp_get_max_threads()) {
    if (n > 0) omp_set_num_threads(n);
  }
  ~Threads() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

void bind_scene(benchmark::State& state, const Scene& s) {
  const WireDeformer d(s.wires);
  const ConstPointsView points(s.sphere.data(), s.sphere.rows(), 3);
  std::size_t bound = 0;
  for (auto _ : state) {
    const WiresBinding b = d.bind(points);
    bound = 0;
    for (std::size_t i = 0; i < b.point_count(); ++i) bound += b.offsets[i + 1] > b.offsets[i];
    benchmark::DoNotOptimize(b.influences.data());
  }
  state.counters["influenced_fraction"] =
      static_cast<double>(bound) / static_cast<double>(points.rows());
}

void BM_WiresBind(benchmark::State& state) {
  const Threads threads(static_cast<int>(state.range(0)));
  bind_scene(state, scene());
}

void deform_scene(benchmark::State& state, bool jacobians) {
  const WireDeformer d(scene().wires);
  const WiresBinding b = d.bind(sphere_view());
  PointMatrix out(sphere_view().rows(), 3);
  std::vector<Mat3> j(jacobians ? b.point_count() : 0);
  for (auto _ : state) {
    d.deform(b, PointsView(out.data(), out.rows(), 3), jacobians ? j.data() : nullptr);
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(j.data());
  }
}

void BM_WiresDeform(benchmark::State& state) {
  const Threads threads(static_cast<int>(state.range(0)));
  deform_scene(state, false);
}

/// Deform with the exact Jacobian (issue 7), the normals' input.
void BM_WiresDeformJacobians(benchmark::State& state) {
  const Threads threads(static_cast<int>(state.range(0)));
  deform_scene(state, true);
}

/// The floor under any deform of this binding: the pass every deform makes, with no arithmetic.
/// Each point's rest position is read and written to the output, and every cache line of its
/// influence records is read (a record is 152 bytes; `u`, `closest`, `falloff_gradient` and
/// `normal` lie on its three lines). Same schedule as local::deform_points. Target 3's "deform
/// within 4× a shear" cannot be met below this (docs/performance.md, "The floors under two targets").
void BM_WiresDeformMemoryFloor(benchmark::State& state) {
  const WireDeformer d(scene().wires);
  const WiresBinding b = d.bind(sphere_view());
  PointMatrix out(sphere_view().rows(), 3);
  const Eigen::Index n = out.rows();
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 1024)
    for (Eigen::Index i = 0; i < n; ++i) {
      Vec3 p = b.rest.row(i).transpose();
      for (std::size_t k = b.offsets[static_cast<std::size_t>(i)];
           k < b.offsets[static_cast<std::size_t>(i) + 1]; ++k) {
        const Influence& f = b.influences[k];
        p += (f.u + f.arc) * f.closest + f.falloff_gradient + f.normal;
      }
      out.row(i) = p.transpose();
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["influence_bytes"] =
      static_cast<double>(b.influences.size() * sizeof(Influence));
}

/// The memory-bound reference pass: a shear (one add per point) of the same points into a
/// reused output, as deform writes its output.
void BM_Shear(benchmark::State& state) {
  const Threads threads(static_cast<int>(state.range(0)));
  Shear::Options o;
  o.rate = 0.5;
  o.range = {-1, 1};
  const MapWarp<Shear> shear{Shear(o)};
  PointMatrix out(sphere_view().rows(), 3);
  for (auto _ : state) {
    shear.apply(sphere_view(), PointsView(out.data(), out.rows(), 3));
    benchmark::DoNotOptimize(out.data());
  }
}

/// Growth against the spans per wire (1M vertices).
void BM_GrowthBindSpans(benchmark::State& state) {
  const Scene s = make_scene(kRings, kSegments, static_cast<int>(state.range(0)));
  bind_scene(state, s);
}

/// Growth against the vertices (64 spans per wire): a square latitude-longitude grid.
void BM_GrowthBindVertices(benchmark::State& state) {
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(state.range(0)))));
  const Scene s = make_scene(side, side, kSpans);
  bind_scene(state, s);
}

// Baseline: closest parameter by dense sampling (64 samples per span) + 8 Newton steps.
void BM_BruteForceClosestPoints(benchmark::State& state) {
  const int samples = 64;
  struct Sampled {
    std::vector<Vec3> points;
    std::vector<double> parameters;
  };
  std::vector<Sampled> sampled(kWires);
  for (int k = 0; k < kWires; ++k) {
    const Curve& c = scene().wires[static_cast<std::size_t>(k)].reference;
    for (std::size_t s = 0; s < c.spans().size(); ++s)
      for (int i = 0; i < samples; ++i) {
        const BezierSpan& span = c.spans()[s];
        const double u = span.begin + (span.end - span.begin) * i / samples;
        sampled[static_cast<std::size_t>(k)].points.push_back(c.point(u));
        sampled[static_cast<std::size_t>(k)].parameters.push_back(u);
      }
  }
  const ConstPointsView pts = sphere_view();
  std::size_t bound = 0;
  for (auto _ : state) {
    bound = 0;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : bound)
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      const Vec3 p = pts.row(i).transpose();
      bool any = false;
      for (int k = 0; k < kWires; ++k) {
        const Sampled& sm = sampled[static_cast<std::size_t>(k)];
        std::size_t best = 0;
        double best_d2 = INFINITY;
        for (std::size_t s = 0; s < sm.points.size(); ++s) {
          const double d2 = (sm.points[s] - p).squaredNorm();
          if (d2 < best_d2) {
            best_d2 = d2;
            best = s;
          }
        }
        const Curve& c = scene().wires[static_cast<std::size_t>(k)].reference;
        double u = sm.parameters[best];
        for (int it = 0; it < 8; ++it) {
          Vec3 d[3];
          c.derivatives(u, 2, d);
          const double f = (d[0] - p).dot(d[1]), df = d[1].squaredNorm() + (d[0] - p).dot(d[2]);
          if (!(df > 0)) break;
          u = std::clamp(u - f / df, c.begin(), c.end());
        }
        any = any || (c.point(u) - p).norm() < kRadius;
      }
      bound += any;
    }
    benchmark::DoNotOptimize(bound);
  }
  state.counters["influenced_fraction"] =
      static_cast<double>(bound) / static_cast<double>(pts.rows());
}

void write_files(const std::string& dir) {
  const Scene& s = scene();
  std::ofstream obj(dir + "/sphere_1m.obj");
  obj.precision(17);
  obj << "# warpkit wires benchmark: " << kRings << " x " << kSegments
      << " latitude-longitude sphere\n";
  for (Eigen::Index i = 0; i < s.sphere.rows(); ++i)
    obj << "v " << s.sphere(i, 0) << ' ' << s.sphere(i, 1) << ' ' << s.sphere(i, 2) << '\n';
  for (int i = 0; i + 1 < kRings; ++i)
    for (int j = 0; j < kSegments; ++j) {
      const int a = i * kSegments + j + 1, b = i * kSegments + (j + 1) % kSegments + 1;
      obj << "f " << a << ' ' << b << ' ' << b + kSegments << ' ' << a + kSegments << '\n';
    }
  std::ofstream rig(dir + "/wires_1m.json");
  rig.precision(17);
  auto curve = [&rig](const Curve& c) {
    rig << "{\"type\": \"bspline\", \"degree\": 3, \"points\": [";
    for (std::size_t i = 0; i < c.points().size(); ++i)
      rig << (i ? ", " : "") << '[' << c.points()[i].x() << ", " << c.points()[i].y() << ", "
          << c.points()[i].z() << ']';
    rig << "]}";
  };
  rig << "{\"deformers\": [{\"type\": \"wires\", \"wires\": [\n";
  for (std::size_t k = 0; k < s.wires.size(); ++k) {
    rig << "  {\"radius\": " << kRadius << ", \"reference\": ";
    curve(s.wires[k].reference);
    rig << ",\n   \"deformed\": ";
    curve(s.wires[k].deformed);
    rig << '}' << (k + 1 < s.wires.size() ? "," : "") << '\n';
  }
  rig << "]}]}\n";
}

}  // namespace

// Argument: OpenMP threads (0: all cores).
BENCHMARK(BM_WiresBind)
    ->ArgName("threads")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_WiresDeform)
    ->ArgName("threads")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_WiresDeformJacobians)
    ->ArgName("threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_WiresDeformMemoryFloor)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_Shear)
    ->ArgName("threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_GrowthBindSpans)
    ->ArgName("spans")
    ->RangeMultiplier(4)
    ->Range(16, 4096)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_GrowthBindVertices)
    ->ArgName("vertices")
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Arg(10000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();
BENCHMARK(BM_BruteForceClosestPoints)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();

int main(int argc, char** argv) {
  // The CLI's allocation policy: freed memory stays in the process, so every benchmark finds
  // the same warm heap whatever ran before it. Without it the one-thread bind read 221–267 ms,
  // depending on how many threads the benchmark before it had used (docs/performance.md). A
  // fresh process's first touch is not in these figures.
  memory::keep_freed_memory();
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--write=", 8) == 0) {
      write_files(argv[i] + 8);
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      --i;
    }
  // The growth families are run on request only (bench/wires_growth.py): they take minutes.
  bool filtered = false;
  for (int i = 1; i < argc; ++i)
    filtered = filtered || std::strncmp(argv[i], "--benchmark_filter", 18) == 0;
  std::string default_filter = "--benchmark_filter=-Growth";
  std::vector<char*> args(argv, argv + argc);
  if (!filtered) args.push_back(default_filter.data());
  argc = static_cast<int>(args.size());
  argv = args.data();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
