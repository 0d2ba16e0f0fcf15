#include "warps/local_math.h"

namespace warpkit {

namespace local {

void jacobians_by_differences(const BoundDeformer& deformer, const Binding& b, Mat3* jacobians) {
  // Unbound points have F = 0 on a neighbourhood (or on the influence boundary, where f and
  // f' vanish): J = I exactly. The others by central differences of apply (relative step
  // 1e-6: ~1e-9 relative accuracy).
  std::vector<Eigen::Index> bound;
  for (Eigen::Index i = 0; i < b.rest.rows(); ++i) {
    if (b.offsets[static_cast<std::size_t>(i) + 1] > b.offsets[static_cast<std::size_t>(i)])
      bound.push_back(i);
    else
      jacobians[i] = Mat3::Identity();
  }
  if (bound.empty()) return;
  PointMatrix sub(static_cast<Eigen::Index>(bound.size()), 3);
  for (std::size_t k = 0; k < bound.size(); ++k)
    sub.row(static_cast<Eigen::Index>(k)) = b.rest.row(bound[k]);
  std::vector<Mat3> j(bound.size());
  jacobian_by_differences(deformer, ConstPointsView(sub.data(), sub.rows(), 3), j.data(), 1e-6);
  for (std::size_t k = 0; k < bound.size(); ++k) jacobians[bound[k]] = j[k];
}

}  // namespace local

}  // namespace warpkit
