#include "warpkit/core/box_tree.h"

namespace warpkit {

BoxTree::BoxTree(const std::vector<Vec3>& lo, const std::vector<Vec3>& hi) {
  std::vector<int> order(lo.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  nodes_.reserve(2 * lo.size());
  build(lo, hi, order, 0, static_cast<int>(order.size()));
}

int BoxTree::build(const std::vector<Vec3>& lo, const std::vector<Vec3>& hi,
                   std::vector<int>& order, int first, int last) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  auto at = [&](int i) { return static_cast<std::size_t>(order[static_cast<std::size_t>(i)]); };
  Vec3 box_lo = lo[at(first)], box_hi = hi[at(first)];
  for (int i = first + 1; i < last; ++i) {
    box_lo = box_lo.cwiseMin(lo[at(i)]);
    box_hi = box_hi.cwiseMax(hi[at(i)]);
  }
  nodes_[static_cast<std::size_t>(index)].lo = box_lo;
  nodes_[static_cast<std::size_t>(index)].hi = box_hi;
  if (last - first == 1) {
    nodes_[static_cast<std::size_t>(index)].item = order[static_cast<std::size_t>(first)];
    return index;
  }
  int axis = 0;
  (box_hi - box_lo).maxCoeff(&axis);
  const int mid = (first + last) / 2;
  std::nth_element(
      order.begin() + first, order.begin() + mid, order.begin() + last, [&](int a, int b) {
        const std::size_t i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b);
        return lo[i][axis] + hi[i][axis] < lo[j][axis] + hi[j][axis];
      });
  const int left = build(lo, hi, order, first, mid);
  const int right = build(lo, hi, order, mid, last);
  nodes_[static_cast<std::size_t>(index)].left = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

}  // namespace warpkit
