#include "warpkit/warps/timing.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace warpkit {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

DeformTiming time_deform(const Rig& rig, ConstPointsView points, int repeat,
                         const RunOptions& run) {
  if (repeat < 1) throw std::invalid_argument("time_deform: repeat must be >= 1");
  std::vector<double> binds, deforms, totals;
  PointMatrix out(points.rows(), 3);
  // Each repeat binds afresh; every deform re-deforms through the first binding, as a frame
  // loop or an editor drag does (the same binding, its scratch buffers kept: RigBinding::Scratch).
  RigBinding binding = bind(rig, points, run);
  for (int r = 0; r < repeat; ++r) {
    auto start = std::chrono::steady_clock::now();
    RigBinding fresh = bind(rig, points, run);
    const double bind_ms = ms_since(start);
    start = std::chrono::steady_clock::now();
    deform(rig, binding, PointsView(out.data(), out.rows(), 3), nullptr, run);
    const double deform_ms = ms_since(start);
    if (!binding.rebound.empty()) throw Error("time_deform: deform rebound a stage");
    binds.push_back(bind_ms);
    deforms.push_back(deform_ms);
    totals.push_back(bind_ms + deform_ms);
  }
  DeformTiming t;
  t.bind_ms = median(binds);
  t.deform_ms = median(deforms);
  t.total_ms = median(totals);
  t.vertices = static_cast<std::size_t>(points.rows());
  t.repeat = repeat;
  return t;
}

DeformTiming time_apply_float32(const Rig& rig, ConstPointsViewF points, int repeat) {
  if (repeat < 1) throw std::invalid_argument("time_apply_float32: repeat must be >= 1");
  std::vector<double> applies;
  PointMatrixF out(points.rows(), 3);
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    rig.apply(points, PointsViewF(out.data(), out.rows(), 3));
    applies.push_back(ms_since(start));
  }
  DeformTiming t;
  t.deform_ms = median(applies);
  t.total_ms = t.deform_ms;
  t.vertices = static_cast<std::size_t>(points.rows());
  t.repeat = repeat;
  return t;
}

}  // namespace warpkit
