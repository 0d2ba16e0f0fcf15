#include "warpkit/warps/axis_frame.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace warpkit {

void check_axis_options(const char* type, double rate, const AxisRange& range) {
  if (!std::isfinite(rate)) throw std::invalid_argument(std::string(type) + ": rate must be finite");
  if (std::isnan(range.lo) || std::isnan(range.hi) || range.lo > range.hi)
    throw std::invalid_argument(std::string(type) + ": range needs lo <= hi");
}

}  // namespace warpkit
