#include "warpkit/core/rig.h"

#include <gtest/gtest.h>

#include <cstring>

namespace warpkit {
namespace {

TEST(RigTest, empty_rig_is_identity_bit_for_bit) {
  const Rig rig;
  const double xyz[6] = {0.1, -2.5, 3e-300, 1e300, 0.0, -0.0};
  double out[6];
  rig.apply(points_view(xyz, 2), points_view(out, 2));
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(std::memcmp(&xyz[i], &out[i], sizeof(double)), 0) << "index " << i;
  Mat3 j[2];
  rig.jacobian(points_view(xyz, 2), j);
  EXPECT_TRUE(j[0].isIdentity(0.0));
}

}  // namespace
}  // namespace warpkit
