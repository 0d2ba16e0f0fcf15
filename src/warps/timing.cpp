#include "warpkit/warps/timing.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "warpkit/warps/binding.h"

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

DeformTiming time_deform(const Rig& rig, ConstPointsView points, int repeat) {
  if (repeat < 1) throw std::invalid_argument("time_deform: repeat must be >= 1");
  std::vector<double> binds, deforms, totals;
  PointMatrix a(points.rows(), 3), b(points.rows(), 3);
  for (int r = 0; r < repeat; ++r) {
    a = points;
    double bind_ms = 0, deform_ms = 0;
    for (const auto& stage : rig.warps()) {
      const ConstPointsView in(a.data(), a.rows(), 3);
      const PointsView out(b.data(), b.rows(), 3);
      if (const auto* bound = dynamic_cast<const BoundDeformer*>(stage.get())) {
        auto start = std::chrono::steady_clock::now();
        const Binding binding = bound->bind(in);
        bind_ms += ms_since(start);
        start = std::chrono::steady_clock::now();
        bound->deform(binding, out);
        deform_ms += ms_since(start);
      } else {
        const auto start = std::chrono::steady_clock::now();
        stage->apply(in, out);
        deform_ms += ms_since(start);
      }
      a.swap(b);
    }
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

}  // namespace warpkit
