#include "warpkit/warps/binding.h"

namespace warpkit {

void BoundDeformer::apply(ConstPointsView in, PointsView out) const { deform(bind(in), out); }

void BoundDeformer::jacobian(ConstPointsView in, Mat3* jacobians) const {
  // Unbound points have F = 0 on a neighbourhood (or on the influence boundary, where f and
  // f' vanish): J = I exactly. The others by central differences.
  const Binding b = bind(in);
  std::vector<Eigen::Index> bound;
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    if (b.offsets[static_cast<std::size_t>(i) + 1] > b.offsets[static_cast<std::size_t>(i)])
      bound.push_back(i);
    else
      jacobians[i] = Mat3::Identity();
  }
  if (bound.empty()) return;
  PointMatrix sub(static_cast<Eigen::Index>(bound.size()), 3);
  for (std::size_t k = 0; k < bound.size(); ++k) sub.row(static_cast<Eigen::Index>(k)) = in.row(bound[k]);
  std::vector<Mat3> j(bound.size());
  jacobian_by_differences(*this, ConstPointsView(sub.data(), sub.rows(), 3), j.data(), 1e-6);
  for (std::size_t k = 0; k < bound.size(); ++k) jacobians[bound[k]] = j[k];
}

}  // namespace warpkit
