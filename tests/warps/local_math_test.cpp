// The blend of local displacements (warps/local_math.h) for one displacement: its shortcut
// against the general loops of the same blend.
#include "warps/local_math.h"

#include <gtest/gtest.h>

#include <cstring>

namespace warpkit {
namespace {

TEST(LocalMathTest, biased_blend_of_one_displacement_is_the_general_blend_bit_for_bit) {
  // One displacement and a zero one, which the biased rule skips (|0| < skip), go through the
  // general loops: the shortcut for one displacement must give their bits, signed zeros
  // included, and 0 where the displacement itself is skipped.
  const double skip = 1e-12;
  // (Finite only: the tests trap floating-point exceptions, and a bind refuses non-finite points.)
  for (const Vec3& d : {Vec3(0.3, -0.0, 2.5), Vec3(-0.0, -0.0, 1e-3), Vec3(1e-13, 0, 0),
                        Vec3(0, 0, 0), Vec3(1e150, -1e150, 3)}) {
    const Vec3 pair[2] = {d, Vec3::Zero()};
    const Vec3 one = local::blend(&d, 1, Blend::biased, 1.7, skip);
    const Vec3 general = local::blend(pair, 2, Blend::biased, 1.7, skip);
    EXPECT_EQ(std::memcmp(one.data(), general.data(), sizeof(Vec3)), 0) << d.transpose();
    if (!(d.norm() >= skip))
      EXPECT_TRUE(one.isZero(0.0)) << d.transpose();
    else
      EXPECT_EQ(std::memcmp(one.data(), Vec3(Vec3::Zero() + d).data(), sizeof(Vec3)), 0);
  }
}

}  // namespace
}  // namespace warpkit
