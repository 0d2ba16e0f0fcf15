#include "warpkit/core/binding.h"


namespace warpkit {

void BoundDeformer::apply(ConstPointsView in, PointsView out) const { deform(bind(in), out); }

void BoundDeformer::jacobian(ConstPointsView in, Mat3* jacobians) const {
  const Binding b = bind(in);
  PointMatrix out(in.rows(), 3);
  deform(b, PointsView(out.data(), out.rows(), 3), jacobians);
}


}  // namespace warpkit
