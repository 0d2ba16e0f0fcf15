// The one test runner. Traps floating-point division by zero and invalid operations, so a NaN
// born anywhere in the library fails the test that caused it (as libigl's test main does).
#include <fenv.h>
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
#if defined(__GLIBC__) && !defined(WARPKIT_NO_FP_TRAPS)
  feenableexcept(FE_DIVBYZERO | FE_INVALID);
#endif
  return RUN_ALL_TESTS();
}
