#include "warpkit/warps/barr.h"

#include <stdexcept>

#include "global_batch.h"

namespace warpkit {

namespace {
int third_axis(int a, int b) { return 3 - a - b; }

simd::GlobalParams params_of(simd::Kind kind, const AxisIndices& ix, const Vec3& origin, double rate,
                             const AxisRange& range) {
  return simd::params(kind, ix.a, ix.b, ix.c, origin, rate, range);
}
}  // namespace

Twist::Twist(const Options& options) : options_(options), ix_(options.axis) {
  check_axis_options(type_name, options.rate, options.range);
}

void Twist::apply(ConstPointsView in, PointsView out) const {
  simd::apply_batch(*this, params_of(simd::Kind::twist, ix_, options_.origin, options_.rate, options_.range), in, out);
}
void Twist::apply(ConstPointsViewF in, PointsViewF out) const {
  simd::apply_batch(*this, params_of(simd::Kind::twist, ix_, options_.origin, options_.rate, options_.range), in, out);
}
void Twist::jacobian(ConstPointsView in, Mat3* jacobians) const {
  simd::jacobian_batch(*this, params_of(simd::Kind::twist, ix_, options_.origin, options_.rate, options_.range), in,
                       jacobians);
}

Taper::Taper(const Options& options) : options_(options), ix_(options.axis) {
  check_axis_options(type_name, options.rate, options.range);
}

void Taper::apply(ConstPointsView in, PointsView out) const {
  simd::apply_batch(*this, params_of(simd::Kind::taper, ix_, options_.origin, options_.rate, options_.range), in, out);
}
void Taper::apply(ConstPointsViewF in, PointsViewF out) const {
  simd::apply_batch(*this, params_of(simd::Kind::taper, ix_, options_.origin, options_.rate, options_.range), in, out);
}
void Taper::jacobian(ConstPointsView in, Mat3* jacobians) const {
  simd::jacobian_batch(*this, params_of(simd::Kind::taper, ix_, options_.origin, options_.rate, options_.range), in,
                       jacobians);
}

DomainReport Taper::check_domain(ConstPointsView in) const {
  DomainReport report;
  const int a = static_cast<int>(options_.axis);
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    if (scale_at(in(i, a) - options_.origin[a]) < 0.0) {
      if (report.invalid++ == 0) report.first = static_cast<std::size_t>(i);
    }
  }
  if (report.invalid)
    report.what = "taper scale 1 + k*a is negative (the taper would turn the object inside out)";
  return report;
}

Bend::Bend(const Options& options)
    : options_(options),
      iy_(static_cast<int>(options.axis)),
      iz_(static_cast<int>(options.toward)),
      ix_(third_axis(static_cast<int>(options.axis), static_cast<int>(options.toward))) {
  check_axis_options(type_name, options.rate, options.range);
  if (options.toward == options.axis) throw std::invalid_argument("bend: toward must differ from axis");
}

void Bend::apply(ConstPointsView in, PointsView out) const {
  if (options_.rate == 0.0) {  // the k → 0 limit, exactly (as the per-point apply)
    if (in.data() != out.data()) out = in;
    return;
  }
  simd::apply_batch(*this, simd::params(simd::Kind::bend, iy_, iz_, ix_, options_.origin, options_.rate, options_.range),
                    in, out);
}
void Bend::apply(ConstPointsViewF in, PointsViewF out) const {
  if (options_.rate == 0.0) {
    if (in.data() != out.data()) out = in;
    return;
  }
  simd::apply_batch(*this, simd::params(simd::Kind::bend, iy_, iz_, ix_, options_.origin, options_.rate, options_.range),
                    in, out);
}
void Bend::jacobian(ConstPointsView in, Mat3* jacobians) const {
  simd::jacobian_batch(
      *this, simd::params(simd::Kind::bend, iy_, iz_, ix_, options_.origin, options_.rate, options_.range), in,
      jacobians);
}

std::optional<Vec3> Bend::inverse(const Vec3& p) const {
  const double k = options_.rate;
  if (k == 0.0) return p;
  const Vec3 q = p - options_.origin;
  const double Y = q[iy_], Z = q[iz_];
  // Angle of the point about the centre of curvature, clamped to the angles the range spans.
  const double theta_lo = std::min(k * options_.range.lo, k * options_.range.hi);
  const double theta_hi = std::max(k * options_.range.lo, k * options_.range.hi);
  const double theta = std::min(std::max(std::atan2(k * Y, 1.0 - k * Z), theta_lo), theta_hi);
  const double yh = options_.range.clamp(theta / k);
  const double cs = std::cos(theta), sn = std::sin(theta);
  // Undo the rotation by θ about the centre: [y − ŷ, z − 1/k] = Rᵀ(θ)·[Y, Z − 1/k].
  Vec3 r = q;
  const double z = -sn * Y + cs * Z + yh * std::sin(0.5 * theta) * sinc(0.5 * theta);
  const double y = yh + cs * Y + sn * Z - yh * sinc(theta);
  r[iy_] = y;
  r[iz_] = z;
  r += options_.origin;
  if (!r.allFinite()) return std::nullopt;
  // Where the bend is not invertible (fold, more than a half turn) the candidate does not map back.
  if (options_.range.contains(y) && !(1.0 - k * z > 0.0)) return std::nullopt;
  if (std::fabs(k * options_.range.clamp(y)) >= M_PI) return std::nullopt;
  const Vec3 back = apply(r);
  constexpr double kRoundTrip = 1e-9;  // relative; the closed form is exact to ~1e-15
  if ((back - p).norm() > kRoundTrip * (1.0 + p.norm() + r.norm())) return std::nullopt;
  return r;
}

DomainReport Bend::check_domain(ConstPointsView in) const {
  DomainReport report;
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    const double y = in(i, iy_) - options_.origin[iy_];
    const double z = in(i, iz_) - options_.origin[iz_];
    if (options_.range.contains(y) && options_.rate * z >= 1.0) {
      if (report.folded++ == 0) report.first = static_cast<std::size_t>(i);
    }
  }
  if (report.folded)
    report.what = "bend folds the object where k*z >= 1 (points beyond the centre of curvature)";
  return report;
}

}  // namespace warpkit
