#pragma once
// A sphere as a rational biquadratic B-spline surface (The NURBS Book §8.5: a semicircle of 5
// points revolved by a full circle of 9 points, weights √½ at the arcs' middle points): 4 × 4
// patches, u from the south pole to the north pole, v around the polar axis z. Exact up to
// rounding, so closest points have a closed form, c + ρ·(p − c)/|p − c|.

#include <cmath>
#include <vector>

#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit::test {

inline Surface nurbs_sphere(const Vec3& center, double radius) {
  const double w = std::sqrt(0.5);
  const double profile[5][2] = {{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}};  // (ρ, z)
  const double profile_w[5] = {1, w, 1, w, 1};
  const double circle[9][2] = {{1, 0},   {1, 1},  {0, 1},  {-1, 1}, {-1, 0},
                               {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  const double circle_w[9] = {1, w, 1, w, 1, w, 1, w, 1};
  std::vector<Vec3> points;
  std::vector<double> weights;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 9; ++j) {
      points.push_back(center + radius * Vec3(profile[i][0] * circle[j][0],
                                              profile[i][0] * circle[j][1], profile[i][1]));
      weights.push_back(profile_w[i] * circle_w[j]);
    }
  return Surface::bspline(2, 2, 5, 9, points, {0, 0, 0, 0.5, 0.5, 1, 1, 1},
                          {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1}, weights);
}

}  // namespace warpkit::test
