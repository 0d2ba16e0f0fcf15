#pragma once
/// \file box_tree.h
/// A bounding-volume hierarchy of axis-aligned boxes with a best-first nearest search: the
/// pruning structure of the closest-point queries on curves (over Bézier spans) and surfaces
/// (over Bézier patches). Boxes are visited in order of increasing distance while that distance
/// is within a bound the caller tightens as it finds better candidates.

#include <algorithm>
#include <utility>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

/// Squared distance from p to the box [lo, hi] (0 inside).
inline double box_distance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

class BoxTree {
 public:
  BoxTree() = default;
  /// Builds the hierarchy over boxes [lo[i], hi[i]] by median splits of the box centres
  /// along the widest axis. \pre lo.size() == hi.size() ≥ 1.
  BoxTree(const std::vector<Vec3>& lo, const std::vector<Vec3>& hi);

  /// Best-first search: calls leaf(i) for the boxes i in order of increasing distance to p,
  /// as long as their squared distance is ≤ bound2() (re-read after every leaf).
  /// Thread-safe (the heap is thread-local).
  template <class Bound, class Leaf>
  void search(const Vec3& p, Bound bound2, Leaf leaf) const {
    thread_local std::vector<std::pair<double, int>> heap;
    heap.clear();
    auto greater = [](const std::pair<double, int>& a, const std::pair<double, int>& b) {
      return a.first > b.first;
    };
    const double root = box_distance2(p, nodes_[0].lo, nodes_[0].hi);
    if (root <= bound2()) heap.emplace_back(root, 0);
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), greater);
      const auto [lb, index] = heap.back();
      heap.pop_back();
      if (lb > bound2()) break;
      const Node& node = nodes_[static_cast<std::size_t>(index)];
      if (node.item >= 0) {
        leaf(static_cast<std::size_t>(node.item));
        continue;
      }
      for (int child : {node.left, node.right}) {
        const Node& c = nodes_[static_cast<std::size_t>(child)];
        const double d2 = box_distance2(p, c.lo, c.hi);
        if (d2 <= bound2()) {
          heap.emplace_back(d2, child);
          std::push_heap(heap.begin(), heap.end(), greater);
        }
      }
    }
  }

 private:
  struct Node {
    Vec3 lo, hi;
    int left = -1, right = -1;
    int item = -1;  ///< ≥ 0 for a leaf: the box index
  };
  int build(const std::vector<Vec3>& lo, const std::vector<Vec3>& hi, std::vector<int>& order,
            int first, int last);
  std::vector<Node> nodes_;
};

}  // namespace warpkit
