#pragma once
/// \file box_tree.h
/// A bounding-volume hierarchy of axis-aligned boxes with a nearest-first search: the pruning
/// structure of the closest-point queries on curves (over Bézier spans) and surfaces (over
/// Bézier patches). Boxes are visited depth-first, the nearer child first, while their distance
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

  /// Calls leaf(i) for every box i whose squared distance to p is ≤ bound2() when the search
  /// reaches it (bound2 is re-read after every leaf and may only shrink: boxes and subtrees
  /// beyond it are skipped). Depth-first, the nearer child first, so that the nearest boxes
  /// tend to come first and tighten the bound early; an explicit stack of the farther children
  /// (no heap, no allocation). Thread-safe.
  /// Whether every point of the box [lo, hi] is farther than √bound2 from the whole hierarchy,
  /// so that search() from any of them with that bound visits nothing. The test search()
  /// starts with, for a box of points: per axis the box's gap is at most each point's (rounded
  /// subtraction is monotone), so true here means false there, bit for bit.
  bool beyond(const Vec3& lo, const Vec3& hi, double bound2) const {
    const Node& root = nodes_[0];
    return (root.lo - hi).cwiseMax(lo - root.hi).cwiseMax(0.0).squaredNorm() > bound2;
  }

  template <class Bound, class Leaf>
  void search(const Vec3& p, Bound bound2, Leaf leaf) const {
    // At most one entry per level: a median-split tree of n < 2³² boxes is ≤ 33 levels deep.
    struct Pending {
      double distance2;
      int node;
    };
    Pending stack[64];
    int top = 0;
    if (box_distance2(p, nodes_[0].lo, nodes_[0].hi) > bound2()) return;
    int index = 0;
    for (;;) {
      const Node& node = nodes_[static_cast<std::size_t>(index)];
      if (node.item >= 0) {
        leaf(static_cast<std::size_t>(node.item));
      } else {
        const Node& l = nodes_[static_cast<std::size_t>(node.left)];
        const Node& r = nodes_[static_cast<std::size_t>(node.right)];
        double near = box_distance2(p, l.lo, l.hi), far = box_distance2(p, r.lo, r.hi);
        int near_node = node.left, far_node = node.right;
        if (far < near) {
          std::swap(near, far);
          std::swap(near_node, far_node);
        }
        const double bound = bound2();
        if (near <= bound) {
          if (far <= bound) stack[top++] = {far, far_node};
          index = near_node;
          continue;
        }
      }
      // Back to the last farther child pushed that is still within the (tightened) bound.
      for (;;) {
        if (top == 0) return;
        const Pending& next = stack[--top];
        if (next.distance2 <= bound2()) {
          index = next.node;
          break;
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
