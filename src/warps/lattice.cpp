#include "warpkit/warps/lattice.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/number_text.h"
#include "curves/bernstein.h"
#include "warpkit/core/errors.h"

namespace warpkit {

namespace {

/// Axes with |det A| ≤ this times |a₀||a₁||a₂| (the volume of the box against that of a cube
/// with the same edges) count as dependent: A⁻¹ would amplify rounding by more than 1e12.
constexpr double kIndependence = 1e-12;
/// A bezier lattice's boundary counts as displaced where |D| exceeds this times the box size
/// |a₀| + |a₁| + |a₂|: above rounding of the points written in a rig file.
constexpr double kDisplaced = 1e-12;

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<lattice>", path, message);
}

/// Every coordinate finite (std::isfinite: Eigen's allFinite computes inf − inf, which raises
/// FE_INVALID where floating-point exceptions are trapped).
bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

std::string indexed(const char* field, std::size_t i) {
  return std::string(field) + "[" + std::to_string(i) + "]";
}

/// The four uniform weights of taps c − 1 .. c + 2 at τ ∈ [0, 1) and their derivatives, the
/// curves of Blender's key.cc key_curve_position_weights written as:
///  bspline: the uniform cubic B-spline basis ((1−τ)³, 3τ³−6τ²+4, −3τ³+3τ²+3τ+1, τ³)/6;
///  cardinal with tangent factor f: the cubic Hermite basis h₀₀, h₁₀, h₀₁, h₁₁ with the
///  tangents f·(P₊₁ − P₋₁) at both ends: (−f·h₁₀, h₀₀ − f·h₁₁, h₀₁ + f·h₁₀, f·h₁₁);
///  linear: (0, 1 − τ, τ, 0).
/// dw may be null (apply needs no derivatives).
void tap_weights(LatticeInterpolation kind, double t, double* w, double* dw) {
  switch (kind) {
    case LatticeInterpolation::linear:
      w[0] = 0, w[1] = 1 - t, w[2] = t, w[3] = 0;
      if (!dw) return;
      dw[0] = 0, dw[1] = -1, dw[2] = 1, dw[3] = 0;
      return;
    case LatticeInterpolation::bspline: {
      const double s = 1 - t, t2 = t * t, t3 = t2 * t;
      w[0] = s * s * s / 6;
      w[1] = (3 * t3 - 6 * t2 + 4) / 6;
      w[2] = (-3 * t3 + 3 * t2 + 3 * t + 1) / 6;
      w[3] = t3 / 6;
      if (!dw) return;
      dw[0] = -0.5 * s * s;
      dw[1] = 1.5 * t2 - 2 * t;
      dw[2] = -1.5 * t2 + t + 0.5;
      dw[3] = 0.5 * t2;
      return;
    }
    case LatticeInterpolation::cardinal:
    case LatticeInterpolation::catmull_rom: {
      // Blender's tension for "cardinal"; Catmull–Rom is the tangent factor ½.
      const double f = kind == LatticeInterpolation::cardinal ? 0.71 : 0.5;
      const double t2 = t * t, t3 = t2 * t;
      const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
                   h11 = t3 - t2;
      const double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t,
                   d11 = 3 * t2 - 2 * t;
      w[0] = -f * h10, w[1] = h00 - f * h11, w[2] = h01 + f * h10, w[3] = f * h11;
      if (!dw) return;
      dw[0] = -f * d10, dw[1] = d00 - f * d11, dw[2] = d01 + f * d10, dw[3] = f * d11;
      return;
    }
    case LatticeInterpolation::bezier:
      break;
  }
  throw std::logic_error("tap_weights: bezier has no taps");
}

/// The taps of one axis at index coordinate x, on a lattice of `count` points along it.
struct Taps {
  int first;  ///< c − 1, the unclamped index of tap 0 (≥ −2)
  int index[4];
  double w[4], dw[4];
};

/// `derivatives` false: dw is left unset (the apply path).
Taps taps(LatticeInterpolation kind, double x, int count, bool derivatives = true) {
  // More than one cell outside the grid every tap clamps to the boundary point: the
  // interpolant is constant there, so x is clamped (and its derivative is 0).
  bool flat = false;
  if (x < -1.0) {
    x = -1.0;
    flat = true;
  } else if (x > count) {
    x = count;
    flat = true;
  }
  const double c = std::floor(x);
  Taps t;
  t.first = static_cast<int>(c) - 1;
  tap_weights(kind, x - c, t.w, derivatives ? t.dw : nullptr);
  for (int k = 0; k < 4; ++k) {
    t.index[k] = std::clamp(static_cast<int>(c) - 1 + k, 0, count - 1);
    if (flat && derivatives) t.dw[k] = 0;
  }
  return t;
}

}  // namespace

const char* interpolation_name(LatticeInterpolation interpolation) {
  switch (interpolation) {
    case LatticeInterpolation::bezier:
      return "bezier";
    case LatticeInterpolation::bspline:
      return "bspline";
    case LatticeInterpolation::cardinal:
      return "cardinal";
    case LatticeInterpolation::catmull_rom:
      return "catmull_rom";
    case LatticeInterpolation::linear:
      return "linear";
  }
  return "?";
}

Lattice::Lattice(Options options) : options_(std::move(options)) {
  const std::array<int, 3>& n = options_.divisions;
  for (std::size_t a = 0; a < 3; ++a)
    if (n[a] < 2 || n[a] > max_divisions)
      fail(indexed("divisions", a), "must be between 2 and " + std::to_string(max_divisions) +
                                        ", got " + std::to_string(n[a]));
  if (!finite(options_.origin)) fail("origin", "must be finite");
  for (std::size_t a = 0; a < 3; ++a)
    if (!finite(options_.axes[a])) fail(indexed("axes", a), "must be finite");
  Mat3 axes;
  for (int a = 0; a < 3; ++a) axes.col(a) = options_.axes[static_cast<std::size_t>(a)];
  const double det = axes.determinant();
  const double bound = kIndependence * axes.col(0).norm() * axes.col(1).norm() * axes.col(2).norm();
  if (!(std::fabs(det) > bound))
    fail("axes",
         "the three axes must be linearly independent, got det [a0 a1 a2] = " + number_text(det));
  to_lattice_ = axes.inverse();
  to_index_ = Vec3(n[0] - 1, n[1] - 1, n[2] - 1).asDiagonal() * to_lattice_;

  const std::size_t count = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  reference_.reserve(count);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        reference_.push_back(options_.origin +
                             (static_cast<double>(i) / (n[0] - 1)) * options_.axes[0] +
                             (static_cast<double>(j) / (n[1] - 1)) * options_.axes[1] +
                             (static_cast<double>(k) / (n[2] - 1)) * options_.axes[2]);
  shift_.assign(count, Vec3::Zero());
  padded_.assign(3 * static_cast<std::size_t>(n[0] + 5) * n[1] * n[2], 0.0);
  if (options_.points.empty()) return;
  if (options_.points.size() != count)
    fail("points", "expected " + std::to_string(count) + " points (divisions " +
                       std::to_string(n[0]) + " x " + std::to_string(n[1]) + " x " +
                       std::to_string(n[2]) + "), got " + std::to_string(options_.points.size()));
  for (std::size_t i = 0; i < count; ++i) {
    if (!finite(options_.points[i])) fail(indexed("points", i), "must be finite");
    shift_[i] = options_.points[i] - reference_[i];
    undeformed_ = undeformed_ && shift_[i] == Vec3::Zero();
  }
  // Each row along a₀ with two clamped copies before it and three after (taps c − 1 … c + 2
  // for c ∈ [−1, l] reach indices −2 … l + 2).
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = -2; i < n[0] + 3; ++i) {
        const Vec3& v = shift(std::clamp(i, 0, n[0] - 1), j, k);
        double* to = &padded_[3 * static_cast<std::size_t>((n[0] + 5) * (j + n[1] * k) + i + 2)];
        to[0] = v[0], to[1] = v[1], to[2] = v[2];
      }
}

std::vector<Vec3> Lattice::deformed() const {
  return options_.points.empty() ? reference_ : options_.points;
}

Vec3 Lattice::bezier_displacement(const Vec3& st, Mat3* gradient) const {
  const std::array<int, 3>& n = options_.divisions;
  double b[3][max_divisions], db[3][max_divisions];
  for (int a = 0; a < 3; ++a) bernstein::basis(n[a] - 1, st[a], b[a], gradient ? db[a] : nullptr);
  Vec3 d = Vec3::Zero();
  if (gradient) gradient->setZero();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      const double wjk = b[1][j] * b[2][k];
      for (int i = 0; i < n[0]; ++i) {
        const Vec3& s = shift(i, j, k);
        d += (b[0][i] * wjk) * s;
        if (gradient) {
          gradient->col(0) += (db[0][i] * wjk) * s;
          gradient->col(1) += (b[0][i] * db[1][j] * b[2][k]) * s;
          gradient->col(2) += (b[0][i] * b[1][j] * db[2][k]) * s;
        }
      }
    }
  return d;
}

Vec3 Lattice::tap_displacement(const Vec3& x, Mat3* gradient) const {
  const LatticeInterpolation kind = options_.interpolation;
  const bool derivatives = gradient != nullptr;
  const Taps t[3] = {taps(kind, x[0], options_.divisions[0], derivatives),
                     taps(kind, x[1], options_.divisions[1], derivatives),
                     taps(kind, x[2], options_.divisions[2], derivatives)};
  if (!gradient) {
    // The hot path (apply): the 16 rows of 4 taps along a₀ are 12 contiguous doubles in the
    // padded copy (clamped taps stored), summed over (b, c) as vectors, then over a.
    const int row_length = options_.divisions[0] + 5, m = options_.divisions[1];
    double sum[12] = {};
    for (int c = 0; c < 4; ++c)
      for (int b = 0; b < 4; ++b) {
        const double wbc = t[1].w[b] * t[2].w[c];
        const double* row =
            padded_.data() +
            3 * static_cast<std::ptrdiff_t>(row_length * (t[1].index[b] + m * t[2].index[c]) +
                                            t[0].first + 2);
        for (int e = 0; e < 12; ++e) sum[e] += wbc * row[e];
      }
    Vec3 d = Vec3::Zero();
    for (int a = 0; a < 4; ++a) d += t[0].w[a] * Vec3(sum[3 * a], sum[3 * a + 1], sum[3 * a + 2]);
    return d;
  }
  Vec3 d = Vec3::Zero();
  gradient->setZero();
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b) {
      const double wbc = t[1].w[b] * t[2].w[c];
      for (int a = 0; a < 4; ++a) {
        const Vec3& s = shift(t[0].index[a], t[1].index[b], t[2].index[c]);
        d += (t[0].w[a] * wbc) * s;
        gradient->col(0) += (t[0].dw[a] * wbc) * s;
        gradient->col(1) += (t[0].w[a] * t[1].dw[b] * t[2].w[c]) * s;
        gradient->col(2) += (t[0].w[a] * t[1].w[b] * t[2].dw[c]) * s;
      }
    }
  return d;
}

Vec3 Lattice::apply(const Vec3& p) const {
  if (!finite(p)) return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  const Vec3 q = p - options_.origin;
  if (options_.interpolation == LatticeInterpolation::bezier) {
    const Vec3 st = to_lattice_ * q;
    if ((st.array() < 0.0).any() || (st.array() > 1.0).any()) return p;
    return p + bezier_displacement(st, nullptr);
  }
  return p + tap_displacement(to_index_ * q, nullptr);
}

Mat3 Lattice::jacobian(const Vec3& p) const {
  if (!finite(p)) return Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  const Vec3 q = p - options_.origin;
  Mat3 g;
  if (options_.interpolation == LatticeInterpolation::bezier) {
    const Vec3 st = to_lattice_ * q;
    if ((st.array() < 0.0).any() || (st.array() > 1.0).any()) return Mat3::Identity();
    bezier_displacement(st, &g);
    return Mat3::Identity() + g * to_lattice_;
  }
  tap_displacement(to_index_ * q, &g);
  return Mat3::Identity() + g * to_index_;
}

std::optional<Vec3> Lattice::inverse(const Vec3& p) const {
  return newton_inverse([this](const Vec3& x) { return apply(x); },
                        [this](const Vec3& x) { return jacobian(x); }, p, p - (apply(p) - p));
}

DomainReport Lattice::check_domain(ConstPointsView in) const {
  DomainReport report;
  if (undeformed_) return report;
  const bool bezier = options_.interpolation == LatticeInterpolation::bezier;
  const double size = options_.axes[0].norm() + options_.axes[1].norm() + options_.axes[2].norm();
  const Vec3 cells(options_.divisions[0] - 1, options_.divisions[1] - 1, options_.divisions[2] - 1);
  std::size_t folds = 0, tears = 0;
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    const Vec3 p = in.row(i).transpose();
    if (!finite(p)) continue;  // nothing to say about a point that is not one
    bool flagged = jacobian(p).determinant() <= 0.0;
    folds += flagged;
    if (bezier && !flagged) {
      const Vec3 st = to_lattice_ * (p - options_.origin);
      const Vec3 inside = st.cwiseMax(0.0).cwiseMin(1.0);
      const double cells_out = ((st - inside).cwiseAbs().cwiseProduct(cells)).maxCoeff();
      if (cells_out > 0.0 && cells_out <= 1.0 &&
          bezier_displacement(inside, nullptr).norm() > kDisplaced * size) {
        flagged = true;
        ++tears;
      }
    }
    if (flagged && report.folded++ == 0) report.first = static_cast<std::size_t>(i);
  }
  if (folds)
    report.what = "lattice folds space where det J <= 0 (lattice points moved past each other)";
  if (tears) {
    if (!report.what.empty()) report.what += "; ";
    report.what += std::to_string(tears) +
                   " points just outside a displaced face of the bezier lattice do not move "
                   "while the points inside do (the object tears there)";
  }
  return report;
}

}  // namespace warpkit
