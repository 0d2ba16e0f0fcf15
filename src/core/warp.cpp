#include "warpkit/core/warp.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace warpkit {

void Warp::inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const {
  invert_numerically(*this, in, out, has_preimage);
}

DomainReport Warp::check_domain(ConstPointsView) const { return {}; }

void Warp::apply(ConstPointsViewF in, PointsViewF out) const {
  // Blocks through one bounded float64 buffer, not a copy of the whole array; each block large
  // enough for the float64 apply's own parallel loop and any per-call set-up (a bound
  // deformer binds each block).
  constexpr Eigen::Index kBlock = 65536;
  const Eigen::Index n = in.rows();
  std::vector<double> buffer(3 * static_cast<std::size_t>(std::min(kBlock, n)));
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index count = std::min(kBlock, n - start);
    PointsView view(buffer.data(), count, 3);
    view = in.middleRows(start, count).cast<double>();
    apply(ConstPointsView(buffer.data(), count, 3), view);
    out.middleRows(start, count) = view.cast<float>();
  }
}

Vec3 Warp::apply_point(const Vec3& p) const {
  Vec3 q;
  apply(ConstPointsView(p.data(), 1, 3), PointsView(q.data(), 1, 3));
  return q;
}

Mat3 Warp::jacobian_point(const Vec3& p) const {
  Mat3 j;
  jacobian(ConstPointsView(p.data(), 1, 3), &j);
  return j;
}

std::optional<Vec3> Warp::inverse_point(const Vec3& p) const {
  Vec3 q;
  std::uint8_t ok = 0;
  inverse(ConstPointsView(p.data(), 1, 3), PointsView(q.data(), 1, 3), &ok);
  if (!ok) return std::nullopt;
  return q;
}

std::optional<Vec3> newton_inverse(const std::function<Vec3(const Vec3&)>& apply,
                                   const std::function<Mat3(const Vec3&)>& jacobian, const Vec3& y,
                                   const Vec3& seed, const InverseOptions& options) {
  const double tol = options.tolerance * (1.0 + y.norm());
  Vec3 x = seed;
  Vec3 r = apply(x) - y;
  if (!r.allFinite()) {
    x = y;
    r = apply(x) - y;
  }
  bool converged = r.norm() <= tol;
  for (int it = 0; it < options.max_iterations && !converged; ++it) {
    const Eigen::FullPivLU<Mat3> lu(jacobian(x));
    if (!lu.isInvertible()) break;
    const Vec3 step = lu.solve(r);
    // Damped Newton: halve the step while the residual does not decrease.
    double t = 1.0;
    Vec3 x_next = x - step;
    Vec3 r_next = apply(x_next) - y;
    for (int h = 0; h < 30 && !(r_next.norm() < r.norm()); ++h) {
      t *= 0.5;
      x_next = x - t * step;
      r_next = apply(x_next) - y;
    }
    if (!(r_next.norm() < r.norm())) break;
    x = x_next;
    r = r_next;
    converged = r.norm() <= tol;
  }
  if (!converged) return std::nullopt;
  return x;
}

void invert_numerically(const Warp& warp, ConstPointsView in, PointsView out,
                        std::uint8_t* has_preimage, const InverseOptions& options) {
  const Eigen::Index n = in.rows();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::function<Vec3(const Vec3&)> apply = [&warp](const Vec3& p) {
    return warp.apply_point(p);
  };
  const std::function<Mat3(const Vec3&)> jacobian = [&warp](const Vec3& p) {
    return warp.jacobian_point(p);
  };
#pragma omp parallel for schedule(dynamic, 256) if (n > 1024)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 y = in.row(i).transpose();
    // Fixed-point seed: if D(x) = x + Δ(x), then x ≈ y − Δ(y).
    const std::optional<Vec3> x =
        newton_inverse(apply, jacobian, y, y - (warp.apply_point(y) - y), options);
    has_preimage[i] = x.has_value();
    out.row(i) = (x ? *x : Vec3::Constant(nan)).transpose();
  }
}

void jacobian_by_differences(const Warp& warp, ConstPointsView in, Mat3* jacobians,
                             double relative_step) {
  const Eigen::Index n = in.rows();
  // Six evaluations per point, batched so bound deformers see whole arrays.
  PointMatrix probes(6 * n, 3);
  std::vector<double> steps(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 p = in.row(i).transpose();
    const double h = relative_step * std::max(1.0, p.cwiseAbs().maxCoeff());
    steps[static_cast<std::size_t>(i)] = h;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = h;
      probes.row(6 * i + 2 * a) = (p + e).transpose();
      probes.row(6 * i + 2 * a + 1) = (p - e).transpose();
    }
  }
  PointMatrix mapped(6 * n, 3);
  warp.apply(ConstPointsView(probes.data(), probes.rows(), 3),
             PointsView(mapped.data(), mapped.rows(), 3));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = steps[static_cast<std::size_t>(i)];
    for (int a = 0; a < 3; ++a)
      jacobians[i].col(a) =
          (mapped.row(6 * i + 2 * a) - mapped.row(6 * i + 2 * a + 1)).transpose() / (2.0 * h);
  }
}

}  // namespace warpkit
