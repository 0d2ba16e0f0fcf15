#pragma once
/// \file number_text.h (internal)
/// Numbers in error messages: the shortest text that reads back to the same double
/// ("0.5", "-1", "0.1", "1e-300").

#include <cstdio>
#include <cstdlib>
#include <string>

namespace warpkit {

inline std::string number_text(double v) {
  char buffer[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

}  // namespace warpkit
