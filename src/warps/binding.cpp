#include "warpkit/warps/binding.h"

namespace warpkit {

void BoundDeformer::apply(ConstPointsView in, PointsView out) const { deform(bind(in), out); }

void BoundDeformer::jacobian(ConstPointsView in, Mat3* jacobians) const {
  jacobian_by_differences(*this, in, jacobians, 1e-6);
}

}  // namespace warpkit
