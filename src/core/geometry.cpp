#include "warpkit/core/geometry.h"

#include <Eigen/Geometry>
#include <cmath>

namespace warpkit {

Mat3 cofactor(const Mat3& j) {
  Mat3 c;
  c.col(0) = j.col(1).cross(j.col(2));
  c.col(1) = j.col(2).cross(j.col(0));
  c.col(2) = j.col(0).cross(j.col(1));
  return c;
}

Vec3 transform_normal(const Mat3& j, const Vec3& n) {
  if (j == Mat3::Identity()) return n;
  const Vec3 r = cofactor(j) * n;
  const double length = r.norm();
  // isfinite first: an ordered comparison with NaN would raise FE_INVALID.
  if (!std::isfinite(length) || !(length > 0.0)) return Vec3::Zero();
  return r / length;
}

double bounding_box_diagonal(const Eigen::Ref<const PointMatrix>& points) {
  if (points.rows() == 0) return 0.0;
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

double bounding_box_diagonal(const std::vector<Vec3>& points) {
  if (points.empty()) return 0.0;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& q : points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).norm();
}

double control_point_scale(const std::vector<Vec3>& points) {
  const double diagonal = bounding_box_diagonal(points);
  return diagonal > 0 ? diagonal : 1.0;
}

}  // namespace warpkit
