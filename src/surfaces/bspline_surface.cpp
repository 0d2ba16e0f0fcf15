#include "warpkit/surfaces/bspline_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/geometry.h"

namespace warpkit {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<surface>", path, message);
}

using H = std::array<double, 4>;

/// Validates one direction's knots through the curve validation, reporting at `field`.
void validate_direction(int degree, std::size_t count, const std::vector<double>& knots,
                        const char* field, const char* degree_field) {
  BSpline s;
  s.degree = degree;
  s.points.assign(count, Vec3::Zero());
  s.knots = knots;
  try {
    validate(s);
  } catch (const InputError& e) {
    const std::string& loc = e.location();
    // Map the curve's field names onto the surface's: knots → knots_u, degree → degree.
    if (loc.rfind("knots", 0) == 0) fail(std::string(field) + loc.substr(5), e.message());
    fail(degree_field, e.message());
  }
}

}  // namespace

void patch_derivatives(const BezierPatch& patch, double s, double t, Vec3 d[3][3]) {
  const int pu = patch.degree_u, pv = patch.degree_v;
  // Rows: for each u-index a, the v-derivatives 0..2 at t; then u-derivatives of those.
  H rows[3][max_spline_degree + 1];
  H tmp[3];
  for (int a = 0; a <= pu; ++a) {
    homogeneous_bezier_derivatives(&patch.control[static_cast<std::size_t>(a * (pv + 1))], pv, t, 2,
                                   1.0, tmp);
    for (int l = 0; l <= 2; ++l) rows[l][a] = tmp[l];
  }
  H A[3][3];
  for (int l = 0; l <= 2; ++l) {
    homogeneous_bezier_derivatives(rows[l], pu, s, 2, 1.0, tmp);
    for (int k = 0; k <= 2; ++k) A[k][l] = tmp[k];
  }
  const double hu = 1.0 / (patch.u1 - patch.u0), hv = 1.0 / (patch.v1 - patch.v0);
  const double su[3] = {1, hu, hu * hu}, sv[3] = {1, hv, hv * hv};
  // Quotient rule (The NURBS Book eq. 4.20).
  const double binom[3][3] = {{1, 0, 0}, {1, 1, 0}, {1, 2, 1}};
  const double w = A[0][0][3];
  for (int k = 0; k <= 2; ++k)
    for (int l = 0; l + k <= 2; ++l) {
      const double f = su[k] * sv[l];
      Vec3 v(A[k][l][0] * f, A[k][l][1] * f, A[k][l][2] * f);
      for (int i = 0; i <= k; ++i)
        for (int j = 0; j <= l; ++j) {
          if (i == 0 && j == 0) continue;
          v -= binom[k][i] * binom[l][j] * A[i][j][3] * su[i] * sv[j] * d[k - i][l - j];
        }
      d[k][l] = v / w;
    }
}

Vec3 patch_point(const BezierPatch& patch, double s, double t) {
  const int pu = patch.degree_u, pv = patch.degree_v;
  H col[max_spline_degree + 1], w[max_spline_degree + 1];
  for (int a = 0; a <= pu; ++a) {
    std::copy(&patch.control[static_cast<std::size_t>(a * (pv + 1))],
              &patch.control[static_cast<std::size_t>(a * (pv + 1))] + pv + 1, w);
    for (int r = 1; r <= pv; ++r)
      for (int i = 0; i <= pv - r; ++i)
        for (std::size_t e = 0; e < 4; ++e) w[i][e] = (1 - t) * w[i][e] + t * w[i + 1][e];
    col[a] = w[0];
  }
  for (int r = 1; r <= pu; ++r)
    for (int i = 0; i <= pu - r; ++i)
      for (std::size_t e = 0; e < 4; ++e) col[i][e] = (1 - s) * col[i][e] + s * col[i + 1][e];
  return Vec3(col[0][0], col[0][1], col[0][2]) / col[0][3];
}

Vec3 patch_normal(const BezierPatch& patch, double s, double t, double scale) {
  Vec3 d[3][3];
  patch_derivatives(patch, s, t, d);
  const Vec3 n = d[1][0].cross(d[0][1]);
  const double area = (patch.u1 - patch.u0) * (patch.v1 - patch.v0);
  // |S_u × S_v|·area is the patch's parametric area element in local parameters.
  if (!(n.norm() * area > 1e-14 * scale * scale)) return Vec3::Zero();
  return n.normalized();
}

Surface Surface::bspline(int degree_u, int degree_v, std::size_t count_u, std::size_t count_v,
                         std::vector<Vec3> points, std::vector<double> knots_u,
                         std::vector<double> knots_v, std::vector<double> weights) {
  Surface s;
  s.type_ = SurfaceType::bspline_surface;
  s.degree_u_ = degree_u;
  s.degree_v_ = degree_v;
  s.count_u_ = count_u;
  s.count_v_ = count_v;
  s.points_ = std::move(points);
  s.knots_u_ = std::move(knots_u);
  s.knots_v_ = std::move(knots_v);
  s.weights_ = std::move(weights);
  s.build();
  return s;
}

Surface Surface::bezier(std::size_t count_u, std::size_t count_v, std::vector<Vec3> points,
                        std::vector<double> weights) {
  const std::size_t cap = static_cast<std::size_t>(max_spline_degree) + 1;
  if (count_u < 2 || count_u > cap || count_v < 2 || count_v > cap)
    fail("size", "a bezier surface needs 2 to " + std::to_string(cap) +
                     " points in each direction, got " + std::to_string(count_u) + " x " +
                     std::to_string(count_v));
  Surface s = bspline(static_cast<int>(count_u) - 1, static_cast<int>(count_v) - 1, count_u,
                      count_v, std::move(points), {}, {}, std::move(weights));
  s.type_ = SurfaceType::bezier_surface;
  return s;
}

void Surface::build() {
  for (int deg : {degree_u_, degree_v_})
    if (deg < 1 || deg > max_spline_degree)
      fail("degree", "must be between 1 and " + std::to_string(max_spline_degree) + ", got " +
                         std::to_string(deg));
  if (count_u_ < static_cast<std::size_t>(degree_u_) + 1 ||
      count_v_ < static_cast<std::size_t>(degree_v_) + 1)
    fail("size", "degree (" + std::to_string(degree_u_) + ", " + std::to_string(degree_v_) +
                     ") needs at least " + std::to_string(degree_u_ + 1) + " x " +
                     std::to_string(degree_v_ + 1) + " points, got " + std::to_string(count_u_) +
                     " x " + std::to_string(count_v_));
  const std::size_t n = count_u_ * count_v_;
  if (points_.size() != n)
    fail("points", "expected " + std::to_string(n) + " points (size " + std::to_string(count_u_) +
                       " x " + std::to_string(count_v_) + "), got " +
                       std::to_string(points_.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!points_[i].allFinite()) fail("points[" + std::to_string(i) + "]", "not finite");
  if (knots_u_.empty()) knots_u_ = clamped_uniform_knots(count_u_, degree_u_);
  if (knots_v_.empty()) knots_v_ = clamped_uniform_knots(count_v_, degree_v_);
  validate_direction(degree_u_, count_u_, knots_u_, "knots_u", "degree");
  validate_direction(degree_v_, count_v_, knots_v_, "knots_v", "degree");
  if (!weights_.empty()) {
    if (weights_.size() != n)
      fail("weights", "expected " + std::to_string(n) + " values (one per point), got " +
                          std::to_string(weights_.size()));
    for (std::size_t i = 0; i < n; ++i)
      if (!(weights_[i] > 0) || !std::isfinite(weights_[i]))
        fail("weights[" + std::to_string(i) + "]",
             "must be finite and > 0, got " + number_text(weights_[i]));
  }
  // Decompose rows in v, then the columns of each v-span in u (knot insertion by blossoming).
  std::vector<std::vector<BezierSpan>> rows(count_u_);
  for (std::size_t i = 0; i < count_u_; ++i) {
    BSpline row;
    row.degree = degree_v_;
    row.knots = knots_v_;
    for (std::size_t j = 0; j < count_v_; ++j) {
      row.points.push_back(points_[i * count_v_ + j]);
      if (!weights_.empty()) row.weights.push_back(weights_[i * count_v_ + j]);
    }
    rows[i] = bezier_spans(row);
  }
  patches_.clear();
  const std::size_t spans_v = rows[0].size();
  std::vector<std::vector<BezierSpan>> columns(static_cast<std::size_t>(degree_v_) + 1);
  std::vector<BezierPatch> by_v;
  for (std::size_t b = 0; b < spans_v; ++b) {
    for (int c = 0; c <= degree_v_; ++c) {
      BSpline col;
      col.degree = degree_u_;
      col.knots = knots_u_;
      for (std::size_t i = 0; i < count_u_; ++i) {
        col.points.push_back(rows[i][b].point(c));
        col.weights.push_back(rows[i][b].weight(c));
      }
      columns[static_cast<std::size_t>(c)] = bezier_spans(col);
    }
    for (std::size_t a = 0; a < columns[0].size(); ++a) {
      BezierPatch patch;
      patch.u0 = columns[0][a].begin;
      patch.u1 = columns[0][a].end;
      patch.v0 = rows[0][b].begin;
      patch.v1 = rows[0][b].end;
      patch.degree_u = degree_u_;
      patch.degree_v = degree_v_;
      patch.control.resize(static_cast<std::size_t>((degree_u_ + 1) * (degree_v_ + 1)));
      for (int ra = 0; ra <= degree_u_; ++ra)
        for (int c = 0; c <= degree_v_; ++c)
          patch.control[static_cast<std::size_t>(ra * (degree_v_ + 1) + c)] =
              columns[static_cast<std::size_t>(c)][a].control[static_cast<std::size_t>(ra)];
      patches_.push_back(std::move(patch));
    }
  }
  // Order patches by (u, v): index = a·spans_v + b.
  const std::size_t spans_u = patches_.size() / spans_v;
  std::vector<BezierPatch> ordered(patches_.size());
  for (std::size_t b = 0; b < spans_v; ++b)
    for (std::size_t a = 0; a < spans_u; ++a) ordered[a * spans_v + b] = patches_[b * spans_u + a];
  patches_ = std::move(ordered);
  breaks_u_.clear();
  breaks_v_.clear();
  for (std::size_t a = 0; a < spans_u; ++a) breaks_u_.push_back(patches_[a * spans_v].u0);
  for (std::size_t b = 0; b < spans_v; ++b) breaks_v_.push_back(patches_[b].v0);
  scale_ = control_point_scale(points_);
}

std::size_t Surface::patch_index(double u, double v) const {
  auto find = [](const std::vector<double>& breaks, double x) {
    const auto it = std::upper_bound(breaks.begin(), breaks.end(), x);
    return it == breaks.begin() ? std::size_t{0}
                                : static_cast<std::size_t>(it - breaks.begin()) - 1;
  };
  return find(breaks_u_, u) * breaks_v_.size() + find(breaks_v_, v);
}

namespace {
double local(double x, double a, double b) { return std::clamp((x - a) / (b - a), 0.0, 1.0); }
}  // namespace

Vec3 Surface::point(double u, double v) const {
  const BezierPatch& p = patches_[patch_index(u, v)];
  return patch_point(p, local(u, p.u0, p.u1), local(v, p.v0, p.v1));
}

void Surface::derivatives(double u, double v, Vec3 d[3][3]) const {
  const BezierPatch& p = patches_[patch_index(u, v)];
  patch_derivatives(p, local(u, p.u0, p.u1), local(v, p.v0, p.v1), d);
}

Vec3 Surface::normal(double u, double v) const {
  const BezierPatch& p = patches_[patch_index(u, v)];
  return patch_normal(p, local(u, p.u0, p.u1), local(v, p.v0, p.v1), scale_);
}

Surface Surface::with_points(std::vector<Vec3> points) const {
  if (points.size() != points_.size())
    fail("points", "expected " + std::to_string(points_.size()) + " points, got " +
                       std::to_string(points.size()));
  Surface s = *this;
  s.points_ = std::move(points);
  s.build();
  return s;
}

void check_same_structure(const Surface& r, const Surface& d) {
  auto name = [](SurfaceType t) {
    return t == SurfaceType::bezier_surface ? "bezier_surface" : "bspline_surface";
  };
  if (r.type() != d.type())
    fail("",
         std::string("deformed is a ") + name(d.type()) + " but reference is a " + name(r.type()));
  if (r.count_u() != d.count_u() || r.count_v() != d.count_v())
    fail("", "deformed has size " + std::to_string(d.count_u()) + " x " +
                 std::to_string(d.count_v()) + " but reference has size " +
                 std::to_string(r.count_u()) + " x " + std::to_string(r.count_v()));
  if (r.degree_u() != d.degree_u() || r.degree_v() != d.degree_v())
    fail("", "deformed has degree " + std::to_string(d.degree_u()) + " x " +
                 std::to_string(d.degree_v()) + " but reference has degree " +
                 std::to_string(r.degree_u()) + " x " + std::to_string(r.degree_v()));
  for (std::size_t i = 0; i < r.knots_u().size(); ++i)
    if (r.knots_u()[i] != d.knots_u()[i])
      fail("",
           "deformed knots_u differ from reference knots_u at knots_u[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < r.knots_v().size(); ++i)
    if (r.knots_v()[i] != d.knots_v()[i])
      fail("",
           "deformed knots_v differ from reference knots_v at knots_v[" + std::to_string(i) + "]");
  if (r.weights().empty() != d.weights().empty())
    fail("", std::string("deformed ") + (d.weights().empty() ? "has no" : "has") +
                 " weights but reference " + (r.weights().empty() ? "has none" : "has"));
  for (std::size_t i = 0; i < r.weights().size(); ++i)
    if (r.weights()[i] != d.weights()[i])
      fail("",
           "deformed weights differ from reference weights at weights[" + std::to_string(i) + "]");
}

}  // namespace warpkit
