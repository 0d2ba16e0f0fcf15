#include "warpkit/surfaces/deform_surface.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "warpkit/core/geometry.h"
#include "warpkit/curves/bspline.h"

namespace warpkit {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The distinct knot values of the domain [knots[degree], knots[count]]: the span borders.
std::vector<double> span_breaks(const std::vector<double>& knots, int degree, std::size_t count) {
  std::vector<double> breaks;
  for (std::size_t i = static_cast<std::size_t>(degree); i <= count; ++i)
    if (breaks.empty() || knots[i] > breaks.back()) breaks.push_back(knots[i]);
  return breaks;
}

/// `per_span` points strictly inside every span, at the midpoints of per_span equal parts.
std::vector<double> span_interior_samples(const std::vector<double>& knots, int degree,
                                          std::size_t count, int per_span) {
  const std::vector<double> breaks = span_breaks(knots, degree, count);
  std::vector<double> samples;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
    for (int i = 0; i < per_span; ++i)
      samples.push_back(breaks[k] + (breaks[k + 1] - breaks[k]) * ((i + 0.5) / per_span));
  return samples;
}

/// S(us[a], vs[b]) in row a·|vs| + b.
PointMatrix sample(const Surface& s, const std::vector<double>& us, const std::vector<double>& vs) {
  const Eigen::Index nu = static_cast<Eigen::Index>(us.size()),
                     nv = static_cast<Eigen::Index>(vs.size());
  PointMatrix points(nu * nv, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index a = 0; a < nu; ++a)
    for (Eigen::Index b = 0; b < nv; ++b)
      points.row(a * nv + b) =
          s.point(us[static_cast<std::size_t>(a)], vs[static_cast<std::size_t>(b)]).transpose();
  return points;
}

PointMatrix warped(const Warp& warp, const PointMatrix& points) {
  PointMatrix out(points.rows(), 3);
  warp.apply(points_view(points.data(), static_cast<std::size_t>(points.rows())),
             points_view(out.data(), static_cast<std::size_t>(out.rows())));
  return out;
}

double max_distance(const PointMatrix& a, const PointMatrix& b) {
  return a.rows() == 0 ? 0.0 : (a - b).rowwise().norm().maxCoeff();
}

/// Rows: the B-spline basis N_{i,p}(params[r]) of all `count` functions (The NURBS Book A2.2).
Eigen::MatrixXd basis_matrix(const std::vector<double>& knots, int degree, std::size_t count,
                             const std::vector<double>& params) {
  const std::size_t p = static_cast<std::size_t>(degree);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(params.size()),
                                            static_cast<Eigen::Index>(count));
  std::vector<double> n(p + 1);
  for (std::size_t r = 0; r < params.size(); ++r) {
    const double u = params[r];
    const std::size_t i = find_knot_span(knots, degree, count, u);
    basis_functions(knots, degree, i, u, n.data());
    for (std::size_t k = 0; k <= p; ++k)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(i - p + k)) = n[k];
  }
  return m;
}

/// The knot vector with a knot inserted in the middle of every non-empty span of the domain.
std::vector<double> halve_spans(const std::vector<double>& knots, int degree, std::size_t count,
                                std::vector<double>& inserted) {
  const std::vector<double> breaks = span_breaks(knots, degree, count);
  inserted.clear();
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
    inserted.push_back(0.5 * (breaks[k] + breaks[k + 1]));
  std::vector<double> out = knots;
  out.insert(out.end(), inserted.begin(), inserted.end());
  std::sort(out.begin(), out.end());
  return out;
}

/// The scalar spline w(u, v) (count_u × count_v coefficients, index i·count_v + j) on refined
/// knots, by inserting `new_u` / `new_v` into every row and column (Boehm, The NURBS Book A5.1).
std::vector<double> refine_weights(const std::vector<double>& w, std::size_t count_u,
                                   std::size_t count_v, int degree_u, int degree_v,
                                   const std::vector<double>& knots_u,
                                   const std::vector<double>& knots_v,
                                   const std::vector<double>& new_u,
                                   const std::vector<double>& new_v) {
  auto refine_line = [](int degree, const std::vector<double>& knots, std::vector<double> values,
                        const std::vector<double>& inserted) {
    BSpline line;
    line.degree = degree;
    line.knots = knots;
    for (double x : values) line.points.emplace_back(x, 0, 0);
    for (double u : inserted) line = insert_knot(line, u);
    values.clear();
    for (const Vec3& q : line.points) values.push_back(q.x());
    return values;
  };
  const std::size_t nv = count_v + new_v.size(), nu = count_u + new_u.size();
  std::vector<double> rows(count_u * nv);
  for (std::size_t i = 0; i < count_u; ++i) {
    const std::vector<double> r =
        refine_line(degree_v, knots_v,
                    std::vector<double>(w.begin() + static_cast<std::ptrdiff_t>(i * count_v),
                                        w.begin() + static_cast<std::ptrdiff_t>((i + 1) * count_v)),
                    new_v);
    std::copy(r.begin(), r.end(), rows.begin() + static_cast<std::ptrdiff_t>(i * nv));
  }
  std::vector<double> out(nu * nv);
  for (std::size_t j = 0; j < nv; ++j) {
    std::vector<double> column(count_u);
    for (std::size_t i = 0; i < count_u; ++i) column[i] = rows[i * nv + j];
    const std::vector<double> c = refine_line(degree_u, knots_u, column, new_u);
    for (std::size_t i = 0; i < nu; ++i) out[i * nv + j] = c[i];
  }
  return out;
}

/// The knots, weights and size of the surface being fitted.
struct FitSpace {
  std::vector<double> knots_u, knots_v, weights;  ///< weights empty: polynomial
  std::size_t count_u = 0, count_v = 0;
};

/// Least-squares fit of D(S) sampled at `per_span` interior points per span and direction, in
/// the space `f` with S's degrees. Separable: for data H on the tensor grid and basis matrices
/// B_u, B_v, min ‖B_u P B_vᵀ − H‖ is solved by P = B_u⁺ H (B_v⁺)ᵀ.
Surface fit(const Surface& s, const Warp& warp, const FitSpace& f, int per_span) {
  const int pu = s.degree_u(), pv = s.degree_v();
  const std::vector<double> us = span_interior_samples(f.knots_u, pu, f.count_u, per_span);
  const std::vector<double> vs = span_interior_samples(f.knots_v, pv, f.count_v, per_span);
  const PointMatrix q = warped(warp, sample(s, us, vs));
  const Eigen::MatrixXd bu = basis_matrix(f.knots_u, pu, f.count_u, us);
  const Eigen::MatrixXd bv = basis_matrix(f.knots_v, pv, f.count_v, vs);
  const Eigen::Index mu = bu.rows(), mv = bv.rows();
  const Eigen::Index nu = bu.cols(), nv = bv.cols();
  Eigen::MatrixXd weights = Eigen::MatrixXd::Ones(nu, nv);
  Eigen::MatrixXd denominator = Eigen::MatrixXd::Ones(mu, mv);
  if (!f.weights.empty()) {
    for (Eigen::Index i = 0; i < nu; ++i)
      for (Eigen::Index j = 0; j < nv; ++j)
        weights(i, j) = f.weights[static_cast<std::size_t>(i * nv + j)];
    denominator = bu * weights * bv.transpose();  // W(u, v) = Σ N_i(u) N_j(v) w_ij
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr_u(bu), qr_v(bv);
  std::vector<Vec3> points(static_cast<std::size_t>(nu * nv));
  for (int c = 0; c < 3; ++c) {
    Eigen::MatrixXd h(mu, mv);
    for (Eigen::Index a = 0; a < mu; ++a)
      for (Eigen::Index b = 0; b < mv; ++b) h(a, b) = q(a * mv + b, c) * denominator(a, b);
    const Eigen::MatrixXd x = qr_u.solve(h);  // nu × mv
    const Eigen::MatrixXd homogeneous =
        qr_v.solve(x.transpose()).transpose();  // nu × nv: w_ij·P_ij
    for (Eigen::Index i = 0; i < nu; ++i)
      for (Eigen::Index j = 0; j < nv; ++j)
        points[static_cast<std::size_t>(i * nv + j)][c] = homogeneous(i, j) / weights(i, j);
  }
  if (s.type() == SurfaceType::bezier_surface && f.count_u == s.count_u() &&
      f.count_v == s.count_v())
    return Surface::bezier(f.count_u, f.count_v, std::move(points), f.weights);
  return Surface::bspline(pu, pv, f.count_u, f.count_v, std::move(points), f.knots_u, f.knots_v,
                          f.weights);
}

struct Refit {
  Surface surface;
  int refinements = 0;
  double tolerance = 0, deviation = 0;
  bool met = true;
};

Refit refit(const Surface& s, const Warp& warp, const SurfaceDeformOptions& o) {
  const int per_span =
      o.fit_samples > 0 ? o.fit_samples : 2 * std::max(s.degree_u(), s.degree_v()) + 2;
  FitSpace f{s.knots_u(), s.knots_v(), s.weights(), s.count_u(), s.count_v()};
  double tolerance = o.tolerance;
  for (int round = 0;; ++round) {
    Surface r = fit(s, warp, f, per_span);
    const std::vector<double> gu = span_grid(f.knots_u, s.degree_u(), f.count_u, o.check_samples);
    const std::vector<double> gv = span_grid(f.knots_v, s.degree_v(), f.count_v, o.check_samples);
    const PointMatrix exact = warped(warp, sample(s, gu, gv));
    if (round == 0 && !(tolerance > 0))
      tolerance = o.relative_tolerance * bounding_box_diagonal(exact);
    const double deviation = max_distance(sample(r, gu, gv), exact);
    if (deviation <= tolerance) return Refit{std::move(r), round, tolerance, deviation, true};
    const std::size_t spans_u = span_breaks(f.knots_u, s.degree_u(), f.count_u).size() - 1;
    const std::size_t spans_v = span_breaks(f.knots_v, s.degree_v(), f.count_v).size() - 1;
    if ((f.count_u + spans_u) * (f.count_v + spans_v) > o.max_control_points)
      return Refit{std::move(r), round, tolerance, deviation, false};
    std::vector<double> new_u, new_v;
    std::vector<double> knots_u = halve_spans(f.knots_u, s.degree_u(), f.count_u, new_u);
    std::vector<double> knots_v = halve_spans(f.knots_v, s.degree_v(), f.count_v, new_v);
    if (!f.weights.empty())
      f.weights = refine_weights(f.weights, f.count_u, f.count_v, s.degree_u(), s.degree_v(),
                                 f.knots_u, f.knots_v, new_u, new_v);
    f.knots_u = std::move(knots_u);
    f.knots_v = std::move(knots_v);
    f.count_u += new_u.size();
    f.count_v += new_v.size();
  }
}

/// The mesh point with texture coordinates (u, v) of a tessellation on the grid gu × gv.
Vec3 mesh_point(const TriangleMesh& mesh, const std::vector<double>& gu,
                const std::vector<double>& gv, double u, double v) {
  auto cell = [](const std::vector<double>& g, double x, double& local) {
    const auto it = std::upper_bound(g.begin(), g.end(), x);
    std::size_t a = it == g.begin() ? 0 : static_cast<std::size_t>(it - g.begin()) - 1;
    a = std::min(a, g.size() - 2);
    local = std::clamp((x - g[a]) / (g[a + 1] - g[a]), 0.0, 1.0);
    return a;
  };
  double s = 0, t = 0;
  const std::size_t a = cell(gu, u, s), b = cell(gv, v, t);
  const std::size_t nv = gv.size();
  auto p = [&](std::size_t i, std::size_t j) -> Vec3 {
    return mesh.positions.row(static_cast<Eigen::Index>(i * nv + j)).transpose();
  };
  const Vec3 p00 = p(a, b), p10 = p(a + 1, b), p11 = p(a + 1, b + 1), p01 = p(a, b + 1);
  // Triangle (00, 10, 11) holds t ≤ s, triangle (00, 11, 01) holds t ≥ s (see tessellate).
  if (t <= s) return p00 + s * (p10 - p00) + t * (p11 - p10);
  return p00 + t * (p01 - p00) + s * (p11 - p01);
}

void check_intervals(int n, const char* name) {
  if (n < 1)
    throw std::invalid_argument(std::string(name) + " must be >= 1, got " + std::to_string(n));
}

}  // namespace

std::vector<double> span_grid(const std::vector<double>& knots, int degree, std::size_t count,
                              int intervals) {
  check_intervals(intervals, "intervals");
  const std::vector<double> breaks = span_breaks(knots, degree, count);
  std::vector<double> grid;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
    for (int i = 0; i < intervals; ++i)
      grid.push_back(breaks[k] +
                     (breaks[k + 1] - breaks[k]) * (static_cast<double>(i) / intervals));
  grid.push_back(breaks.back());
  return grid;
}

PointMatrix sample_grid(const Surface& surface, int intervals) {
  return sample(surface,
                span_grid(surface.knots_u(), surface.degree_u(), surface.count_u(), intervals),
                span_grid(surface.knots_v(), surface.degree_v(), surface.count_v(), intervals));
}

TriangleMesh tessellate(const Surface& surface, int n) {
  check_intervals(n, "tessellation");
  const std::vector<double> gu =
      span_grid(surface.knots_u(), surface.degree_u(), surface.count_u(), n);
  const std::vector<double> gv =
      span_grid(surface.knots_v(), surface.degree_v(), surface.count_v(), n);
  const std::size_t nu = gu.size(), nv = gv.size();
  TriangleMesh mesh;
  mesh.positions = sample(surface, gu, gv);
  mesh.normals.resize(static_cast<Eigen::Index>(nu * nv), 3);
  mesh.uvs.resize(static_cast<Eigen::Index>(nu * nv), 2);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t a = 0; a < static_cast<std::ptrdiff_t>(nu); ++a)
    for (std::size_t b = 0; b < nv; ++b) {
      const Eigen::Index k = static_cast<Eigen::Index>(static_cast<std::size_t>(a) * nv + b);
      mesh.normals.row(k) = surface.normal(gu[static_cast<std::size_t>(a)], gv[b]).transpose();
      mesh.uvs(k, 0) = gu[static_cast<std::size_t>(a)];
      mesh.uvs(k, 1) = gv[b];
    }
  mesh.triangles.reserve(2 * (nu - 1) * (nv - 1));
  for (std::size_t a = 0; a + 1 < nu; ++a)
    for (std::size_t b = 0; b + 1 < nv; ++b) {
      const auto id = [nv](std::size_t i, std::size_t j) {
        return static_cast<std::uint32_t>(i * nv + j);
      };
      mesh.triangles.push_back({id(a, b), id(a + 1, b), id(a + 1, b + 1)});
      mesh.triangles.push_back({id(a, b), id(a + 1, b + 1), id(a, b + 1)});
    }
  return mesh;
}

TriangleMesh tessellate_warped(const Surface& surface, const Warp& warp, int n) {
  TriangleMesh mesh = tessellate(surface, n);
  const std::size_t count = mesh.vertex_count();
  std::vector<Mat3> jacobians(count);
  const ConstPointsView rest =
      points_view(static_cast<const double*>(mesh.positions.data()), count);
  warp.jacobian(rest, jacobians.data());
  PointMatrix moved(mesh.positions.rows(), 3);
  warp.apply(rest, points_view(moved.data(), count));
  mesh.positions = std::move(moved);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(count); ++i) {
    mesh.normals.row(i) =
        transform_normal(jacobians[static_cast<std::size_t>(i)], mesh.normals.row(i).transpose())
            .transpose();
  }
  return mesh;
}

double parametric_deviation(const Surface& result, const Surface& reference, const Warp& warp,
                            int intervals) {
  const std::vector<double> gu =
      span_grid(reference.knots_u(), reference.degree_u(), reference.count_u(), intervals);
  const std::vector<double> gv =
      span_grid(reference.knots_v(), reference.degree_v(), reference.count_v(), intervals);
  return max_distance(sample(result, gu, gv), warped(warp, sample(reference, gu, gv)));
}

SurfaceDeformResult deform_surface(const Surface& surface, const Warp& warp,
                                   const SurfaceDeformOptions& o) {
  check_intervals(o.tessellation, "tessellation");
  check_intervals(o.deviation_samples, "deviation_samples");
  check_intervals(o.check_samples, "check_samples");
  if (o.fit_samples < 0)
    throw std::invalid_argument("fit_samples must be >= 0, got " + std::to_string(o.fit_samples));
  if (o.mode == SurfaceMode::refit && (!(o.tolerance >= 0) || !(o.relative_tolerance > 0)))
    throw std::invalid_argument("refit needs tolerance >= 0 and relative_tolerance > 0");

  SurfaceDeformResult result;
  SurfaceDeformStats& stats = result.stats;
  const Clock::time_point start = Clock::now();
  switch (o.mode) {
    case SurfaceMode::control: {
      PointMatrix points(static_cast<Eigen::Index>(surface.points().size()), 3);
      for (std::size_t i = 0; i < surface.points().size(); ++i)
        points.row(static_cast<Eigen::Index>(i)) = surface.points()[i].transpose();
      const PointMatrix moved = warped(warp, points);
      std::vector<Vec3> out(surface.points().size());
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = moved.row(static_cast<Eigen::Index>(i)).transpose();
      result.surface = surface.with_points(std::move(out));
      break;
    }
    case SurfaceMode::exact:
      result.mesh = tessellate_warped(surface, warp, o.tessellation);
      break;
    case SurfaceMode::refit: {
      Refit r = refit(surface, warp, o);
      stats.refinements = r.refinements;
      stats.tolerance = r.tolerance;
      stats.fit_deviation = r.deviation;
      stats.tolerance_met = r.met;
      result.surface = std::move(r.surface);
      break;
    }
  }
  stats.seconds = seconds_since(start);
  if (result.surface) stats.control_points = result.surface->points().size();
  stats.vertices = result.mesh.vertex_count();
  stats.triangles = result.mesh.triangles.size();

  const int intervals = std::max(o.deviation_samples, 2 * o.tessellation);
  const std::vector<double> gu =
      span_grid(surface.knots_u(), surface.degree_u(), surface.count_u(), intervals);
  const std::vector<double> gv =
      span_grid(surface.knots_v(), surface.degree_v(), surface.count_v(), intervals);
  stats.grid_u = gu.size();
  stats.grid_v = gv.size();
  if (!o.measure_deviation) return result;
  const Clock::time_point measure = Clock::now();
  const PointMatrix exact = warped(warp, sample(surface, gu, gv));
  stats.diagonal = bounding_box_diagonal(exact);
  if (result.surface) {
    stats.max_deviation = max_distance(sample(*result.surface, gu, gv), exact);
  } else {
    const std::vector<double> mu =
        span_grid(surface.knots_u(), surface.degree_u(), surface.count_u(), o.tessellation);
    const std::vector<double> mv =
        span_grid(surface.knots_v(), surface.degree_v(), surface.count_v(), o.tessellation);
    const Eigen::Index nv = static_cast<Eigen::Index>(gv.size());
    double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::ptrdiff_t a = 0; a < static_cast<std::ptrdiff_t>(gu.size()); ++a)
      for (Eigen::Index b = 0; b < nv; ++b) {
        const Vec3 p = mesh_point(result.mesh, mu, mv, gu[static_cast<std::size_t>(a)],
                                  gv[static_cast<std::size_t>(b)]);
        worst = std::max(worst, (p - exact.row(a * nv + b).transpose()).norm());
      }
    stats.max_deviation = worst;
  }
  stats.deviation_seconds = seconds_since(measure);
  return result;
}

}  // namespace warpkit
