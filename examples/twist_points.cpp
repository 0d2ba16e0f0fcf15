// The README's library example: a rig built in code, applied to points, with Jacobians for normals.
// Exits non-zero if the result disagrees with the closed form (it runs as a test).
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/LU>  // determinant
#include <warpkit/core/rig.h>
#include <warpkit/warps/barr.h>

int main() {
  warpkit::Rig rig;
  rig.push_back(std::make_shared<warpkit::MapWarp<warpkit::Twist>>(
      warpkit::Twist({warpkit::Axis::z, {0, 0, 0}, /*rate=*/0.8, {-1, 1}})));

  const std::vector<double> in = {1, 0, 0.5, 0, 1, 2.0};  // two points, N×3 contiguous (const: read-only view)
  std::vector<double> out(in.size());
  rig.apply(warpkit::points_view(in.data(), 2), warpkit::points_view(out.data(), 2));
  std::vector<warpkit::Mat3> jacobians(2);
  rig.jacobian(warpkit::points_view(in.data(), 2), jacobians.data());

  std::printf("(%g, %g, %g) -> (%g, %g, %g)\n", in[0], in[1], in[2], out[0], out[1], out[2]);
  // θ = 0.8·0.5 for the first point; the second is beyond the range: θ = 0.8·1.
  const bool ok = std::fabs(out[0] - std::cos(0.4)) < 1e-15 && std::fabs(out[1] - std::sin(0.4)) < 1e-15 &&
                  std::fabs(out[3] + std::sin(0.8)) < 1e-15 && std::fabs(jacobians[0].determinant() - 1) < 1e-15;
  return ok ? 0 : 1;
}
