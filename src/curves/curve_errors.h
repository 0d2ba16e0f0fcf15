#pragma once
/// \file curve_errors.h (internal)
/// Errors about a curve's definition, thrown by the constructors in bspline.cpp and curve.cpp.
/// The rig parser re-attributes them to the file and JSON path of the curve.

#include <string>

#include "warpkit/core/errors.h"

namespace warpkit::curve_detail {

[[noreturn]] inline void fail(const std::string& message) { throw InputError::at_path("<curve>", "", message); }
/// An error about one field of the curve: `<curve>: knots[3]: message`.
[[noreturn]] inline void fail_at(const std::string& field, const std::string& message) {
  throw InputError::at_path("<curve>", field, message);
}

}  // namespace warpkit::curve_detail
