#include "warpkit/warps/shear.h"

#include <stdexcept>

#include "global_batch.h"

namespace warpkit {

Shear::Shear(const Options& options)
    : options_(options), ia_(static_cast<int>(options.axis)), id_(static_cast<int>(options.direction)) {
  check_axis_options(type_name, options.rate, options.range);
  if (options.direction == options.axis) throw std::invalid_argument("shear: direction must differ from axis");
}

namespace {
simd::GlobalParams params_of(const Shear::Options& o) {
  const int a = static_cast<int>(o.axis), d = static_cast<int>(o.direction);
  return simd::params(simd::Kind::shear, a, d, 3 - a - d, o.origin, o.rate, o.range);
}
}  // namespace

void Shear::apply(ConstPointsView in, PointsView out) const { simd::apply_batch(*this, params_of(options_), in, out); }
void Shear::apply(ConstPointsViewF in, PointsViewF out) const { simd::apply_batch(*this, params_of(options_), in, out); }
void Shear::jacobian(ConstPointsView in, Mat3* jacobians) const {
  simd::jacobian_batch(*this, params_of(options_), in, jacobians);
}

}  // namespace warpkit
