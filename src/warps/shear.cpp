#include "warpkit/warps/shear.h"

#include <stdexcept>

namespace warpkit {

Shear::Shear(const Options& options)
    : options_(options), ia_(static_cast<int>(options.axis)), id_(static_cast<int>(options.direction)) {
  check_axis_options(type_name, options.rate, options.range);
  if (options.direction == options.axis) throw std::invalid_argument("shear: direction must differ from axis");
}

}  // namespace warpkit
