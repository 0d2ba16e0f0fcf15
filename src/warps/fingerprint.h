#pragma once
/// \file fingerprint.h (internal)
/// BoundDeformer::bind_fingerprint(): a 64-bit FNV-1a hash over the exact bits of what a
/// deformer's bind() depends on. Equal inputs give equal hashes; a collision between two
/// different bind-time states needs ~2^32 states, far beyond any edit session.

#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "warpkit/curves/curve.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit::local {

class Fingerprint {
 public:
  explicit Fingerprint(std::string_view type) { add(type); }
  /// No type in front: the plain FNV-1a 64 of the bytes given (binding files' hashes).
  Fingerprint() = default;

  Fingerprint& bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ p[i]) * 0x100000001b3ull;
    return *this;
  }
  Fingerprint& add(std::string_view s) {
    return add(static_cast<std::uint64_t>(s.size())).bytes(s.data(), s.size());
  }
  Fingerprint& add(double v) { return bytes(&v, sizeof v); }
  Fingerprint& add(std::uint64_t v) { return bytes(&v, sizeof v); }
  Fingerprint& add(int v) { return add(static_cast<std::uint64_t>(v)); }
  Fingerprint& add(const Vec3& v) { return bytes(v.data(), 3 * sizeof(double)); }
  Fingerprint& add(const std::vector<double>& v) {
    add(static_cast<std::uint64_t>(v.size()));
    return v.empty() ? *this : bytes(v.data(), v.size() * sizeof(double));
  }
  Fingerprint& add(const std::vector<Vec3>& v) {
    add(static_cast<std::uint64_t>(v.size()));
    for (const Vec3& p : v) add(p);
    return *this;
  }
  /// Type, closedness and the whole B-spline (degree, knots, points, weights).
  Fingerprint& add(const Curve& c) {
    add(static_cast<int>(c.type())).add(static_cast<int>(c.closed())).add(c.degree());
    return add(c.spline().knots).add(c.spline().points).add(c.spline().weights);
  }
  Fingerprint& add(const Surface& s) {
    add(static_cast<int>(s.type())).add(s.degree_u()).add(s.degree_v());
    add(static_cast<std::uint64_t>(s.count_u())).add(static_cast<std::uint64_t>(s.count_v()));
    return add(s.knots_u()).add(s.knots_v()).add(s.points()).add(s.weights());
  }

  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace warpkit::local
