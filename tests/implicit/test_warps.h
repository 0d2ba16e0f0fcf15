#pragma once
// Test-local pure maps with closed-form inverses and Jacobians, wrapped by MapWarp, so the
// implicit tests do not depend on the deformer families (warps/barr.h arrives separately).

#include <cmath>
#include <memory>
#include <optional>

#include "warpkit/core/warp.h"

namespace warpkit::test {

/// D(p) = p + offset.
struct Translation {
  static constexpr const char* type_name = "test_translation";
  Vec3 offset = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return p + offset; }
  Mat3 jacobian(const Vec3&) const { return Mat3::Identity(); }
  std::optional<Vec3> inverse(const Vec3& p) const { return p - offset; }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

/// Twist about the z axis by θ = rate·z (Barr 1984): X = x cos θ − y sin θ, Y = x sin θ + y cos θ.
struct TwistZ {
  static constexpr const char* type_name = "test_twist";
  double rate = 1.0;  ///< radians per unit of z
  Vec3 apply(const Vec3& p) const {
    const double t = rate * p.z(), c = std::cos(t), s = std::sin(t);
    return {c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z()};
  }
  Mat3 jacobian(const Vec3& p) const {
    const Vec3 q = apply(p);
    const double t = rate * p.z(), c = std::cos(t), s = std::sin(t);
    Mat3 j;
    j << c, -s, -rate * q.y(),  //
        s, c, rate * q.x(),     //
        0, 0, 1;
    return j;
  }
  std::optional<Vec3> inverse(const Vec3& p) const {
    const double t = -rate * p.z(), c = std::cos(t), s = std::sin(t);
    return Vec3(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
  }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

/// Identity where x ≤ limit; no preimage beyond (a stand-in for a warp whose inverse fails).
struct ClipX {
  static constexpr const char* type_name = "test_clip";
  double limit = 0.0;
  Vec3 apply(const Vec3& p) const { return p; }
  Mat3 jacobian(const Vec3&) const { return Mat3::Identity(); }
  std::optional<Vec3> inverse(const Vec3& p) const {
    if (p.x() > limit) return std::nullopt;
    return p;
  }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

template <class T>
std::shared_ptr<Warp> make_warp(T map) {
  return std::make_shared<MapWarp<T>>(std::move(map));
}

}  // namespace warpkit::test
