#include "warpkit/core/weight.h"

namespace warpkit {

std::string StageWeight::file_path() const {
  if (directory.empty() || (!name.empty() && name.front() == '/')) return name;
  return directory.back() == '/' ? directory + name : directory + "/" + name;
}

void apply_weights(ConstPointsView in, const double* weights, PointsView out) {
  const Eigen::Index n = in.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weights[i];
    if (w == 1.0) continue;  // D(p) itself, not p + 1·(D(p) − p)
    if (w == 0.0)
      out.row(i) = in.row(i);
    else
      out.row(i) = in.row(i) + w * (out.row(i) - in.row(i));
  }
}

void apply_weight_jacobians(ConstPointsView in, ConstPointsView deformed, const double* weights,
                            const Vec3* gradients, Mat3* jacobians) {
  const Eigen::Index n = in.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weights[i];
    Mat3& j = jacobians[i];
    // J' = I + w(J − I) + (D − p)∇wᵀ (the product rule on p + w(p)(D(p) − p)).
    if (w == 0.0)
      j.setIdentity();
    else if (w != 1.0)
      j = Mat3::Identity() + w * (j - Mat3::Identity());
    if (gradients && !gradients[i].isZero())
      j += (deformed.row(i) - in.row(i)).transpose() * gradients[i].transpose();
  }
}

}  // namespace warpkit
