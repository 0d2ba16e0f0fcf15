#pragma once
// Shared by the mesh I/O and mesh tests: small warps with known Jacobians, a scratch directory,
// and helpers to read back what was written.

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "warpkit/core/warp.h"

namespace warpkit::testing {

/// x → A x + b: J = A everywhere, so normals go by cof(A) = det(A)·A⁻ᵀ.
struct AffineMap {
  static constexpr const char* type_name = "affine";
  Mat3 a = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return a * p + b; }
  Mat3 jacobian(const Vec3&) const { return a; }
  std::optional<Vec3> inverse(const Vec3& q) const { return Vec3(a.inverse() * (q - b)); }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

/// (x, y, z) → (x, y, z + c·x²): J = I + 2c·x·e_z e_xᵀ varies with x, so a normal shared by
/// corners at different x takes different values (the split case).
struct ParabolicMap {
  static constexpr const char* type_name = "parabolic";
  double c = 0.5;
  Vec3 apply(const Vec3& p) const { return Vec3(p.x(), p.y(), p.z() + c * p.x() * p.x()); }
  Mat3 jacobian(const Vec3& p) const {
    Mat3 j = Mat3::Identity();
    j(2, 0) = 2 * c * p.x();
    return j;
  }
  std::optional<Vec3> inverse(const Vec3& q) const { return Vec3(q.x(), q.y(), q.z() - c * q.x() * q.x()); }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

/// A generic non-trivial affine map (det > 0, not orthogonal, translation with long digits).
inline AffineMap sample_affine() {
  AffineMap m;
  m.a << 1.25, 0.3, -0.1, 0.05, 0.9, 0.2, -0.15, 0.4, 1.7;
  m.b << 0.125, -3.3, 2.0 / 3.0;
  return m;
}

/// cof(A) n / |cof(A) n| by the inverse transpose: independent of the library's cross products.
inline Vec3 cofactor_normal(const Mat3& a, const Vec3& n) {
  const Vec3 r = a.determinant() * a.inverse().transpose() * n;
  return r / r.norm();
}

/// A fresh empty directory under /tmp, removed (with its files) when this goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    char name[] = "/tmp/warpkit-test-XXXXXX";
    path_ = ::mkdtemp(name) ? name : "/tmp";
  }
  ~ScratchDir() {
    for (const std::string& f : files()) ::unlink((path_ + "/" + f).c_str());
    ::rmdir(path_.c_str());
  }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  /// Names of the entries in the directory (no . and ..).
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(path_.c_str())) {
      while (dirent* e = ::readdir(d)) {
        const std::string n = e->d_name;
        if (n != "." && n != "..") names.push_back(n);
      }
      ::closedir(d);
    }
    return names;
  }

 private:
  std::string path_;
};

inline bool file_exists(const std::string& path) {
  struct stat s {};
  return ::stat(path.c_str(), &s) == 0;
}

}  // namespace warpkit::testing
