#pragma once
// Test helper: the full message (what()) of the InputError a call throws, or "no error".
#include <functional>
#include <string>

#include "warpkit/core/errors.h"

namespace warpkit::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace warpkit::test
