#pragma once
/// \file types.h
/// The point and matrix types of warpkit, and the contiguous N×3 point views every warp reads.

#include <Eigen/Core>
#include <cstddef>

namespace warpkit {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;

/// N points stored contiguously as x0 y0 z0 x1 y1 z1 … (row-major N×3).
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// A mutable view of N contiguous points; build one over any buffer with points_view().
using PointsView = Eigen::Map<PointMatrix>;
/// A read-only view of N contiguous points.
using ConstPointsView = Eigen::Map<const PointMatrix>;

/// View `count` points stored as 3·count contiguous doubles.
inline PointsView points_view(double* xyz, std::size_t count) {
  return PointsView(xyz, static_cast<Eigen::Index>(count), 3);
}
/// Read-only view of `count` points stored as 3·count contiguous doubles.
inline ConstPointsView points_view(const double* xyz, std::size_t count) {
  return ConstPointsView(xyz, static_cast<Eigen::Index>(count), 3);
}

/// Read-only view of the same points (Eigen does not convert Map<T> to Map<const T> itself).
inline ConstPointsView as_const(const PointsView& v) { return ConstPointsView(v.data(), v.rows(), 3); }

/// float32 points, x0 y0 z0 x1 … as Blender, three.js and glTF hold them (Warp::apply's float
/// overload reads and writes them in place, without a float64 copy).
using PointMatrixF = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// A mutable view of N contiguous float32 points.
using PointsViewF = Eigen::Map<PointMatrixF>;
/// A read-only view of N contiguous float32 points.
using ConstPointsViewF = Eigen::Map<const PointMatrixF>;

/// View `count` float32 points stored as 3·count contiguous floats.
inline PointsViewF points_view(float* xyz, std::size_t count) {
  return PointsViewF(xyz, static_cast<Eigen::Index>(count), 3);
}
/// Read-only view of `count` float32 points stored as 3·count contiguous floats.
inline ConstPointsViewF points_view(const float* xyz, std::size_t count) {
  return ConstPointsViewF(xyz, static_cast<Eigen::Index>(count), 3);
}
/// Read-only view of the same float32 points.
inline ConstPointsViewF as_const(const PointsViewF& v) { return ConstPointsViewF(v.data(), v.rows(), 3); }

/// Coordinate axis, used by the global warps' `axis`, `toward` and `direction` fields.
enum class Axis { x = 0, y = 1, z = 2 };

}  // namespace warpkit
