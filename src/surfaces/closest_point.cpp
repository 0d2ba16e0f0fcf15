#include "warpkit/surfaces/closest_point.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "curves/bernstein.h"

namespace warpkit {

namespace {

using H = std::array<double, 4>;

void control_box(const std::vector<H>& c, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(INFINITY);
  hi = Vec3::Constant(-INFINITY);
  for (const H& h : c) {
    const Vec3 q(h[0] / h[3], h[1] / h[3], h[2] / h[3]);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
}

/// Splits a patch's control net at ½ in u (dir 0) or v (dir 1).
void split(const std::vector<H>& c, int pu, int pv, int dir, std::vector<H>& first,
           std::vector<H>& second) {
  first = c;
  second = c;
  const int n = dir == 0 ? pu : pv;
  const int lines = dir == 0 ? pv + 1 : pu + 1;
  H w[max_spline_degree + 1];
  for (int line = 0; line < lines; ++line) {
    auto at = [&](int k) -> std::size_t {
      return static_cast<std::size_t>(dir == 0 ? k * (pv + 1) + line : line * (pv + 1) + k);
    };
    for (int k = 0; k <= n; ++k) w[k] = c[at(k)];
    for (int level = 0; level <= n; ++level) {
      first[at(level)] = w[0];
      second[at(n - level)] = w[n - level];
      for (int i = 0; i < n - level; ++i)
        for (std::size_t e = 0; e < 4; ++e) w[i][e] = 0.5 * (w[i][e] + w[i + 1][e]);
    }
  }
}

}  // namespace

struct SurfaceTree::Best {
  double distance = INFINITY, u = INFINITY, v = INFINITY;
  std::size_t patch = 0;
  double s = 0, t = 0;
};

SurfaceTree::SurfaceTree(Surface surface) : surface_(std::move(surface)) {
  const std::vector<BezierPatch>& patches = surface_.patches();
  std::vector<Vec3> lo(patches.size()), hi(patches.size());
  edges_.resize(patches.size());
  double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
  for (const BezierPatch& q : patches) {
    u_min = std::min(u_min, q.u0);
    u_max = std::max(u_max, q.u1);
    v_min = std::min(v_min, q.v0);
    v_max = std::max(v_max, q.v1);
  }
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const BezierPatch& q = patches[k];
    control_box(q.control, lo[k], hi[k]);
    const int pu = q.degree_u, pv = q.degree_v;
    auto edge = [&](int e) {
      BezierSpan s;
      const bool along_v = e < 2;  // u fixed: the curve runs in v
      s.degree = along_v ? pv : pu;
      s.begin = along_v ? q.v0 : q.u0;
      s.end = along_v ? q.v1 : q.u1;
      for (int i = 0; i <= s.degree; ++i) {
        int a = 0, b = 0;
        if (along_v) {
          a = e == 0 ? 0 : pu;
          b = i;
        } else {
          a = i;
          b = e == 2 ? 0 : pv;
        }
        s.control[static_cast<std::size_t>(i)] =
            q.control[static_cast<std::size_t>(a * (pv + 1) + b)];
      }
      return std::vector<BezierSpan>{s};
    };
    if (q.u0 == u_min) edges_[k][0] = edge(0);
    if (q.u1 == u_max) edges_[k][1] = edge(1);
    if (q.v0 == v_min) edges_[k][2] = edge(2);
    if (q.v1 == v_max) edges_[k][3] = edge(3);
  }
  boxes_ = BoxTree(lo, hi);
  tie_ = 1e-12 * surface_.scale();
}

void SurfaceTree::solve_patch(const Vec3& p, std::size_t k, Best& best, double max_distance) const {
  const BezierPatch& patch = surface_.patches()[k];
  const double tie = tie_;
  auto consider = [&](double s, double t) {
    const Vec3 q = patch_point(patch, s, t);
    const double d = (q - p).norm();
    const double u = s >= 1 ? patch.u1 : patch.u0 + s * (patch.u1 - patch.u0);
    const double v = t >= 1 ? patch.v1 : patch.v0 + t * (patch.v1 - patch.v0);
    const bool earlier = u < best.u || (u == best.u && v < best.v);
    if (d < best.distance - tie || (d <= best.distance + tie && earlier)) best = {d, u, v, k, s, t};
  };
  auto bound2 = [&]() {
    const double b = std::min(best.distance + tie, max_distance);
    return b * b;
  };
  // Boundary curves of the surface: exact 1-D minima (Schneider), plus their ends.
  for (int e = 0; e < 4; ++e) {
    if (edges_[k][static_cast<std::size_t>(e)].empty()) continue;
    const BezierSpan& span = edges_[k][static_cast<std::size_t>(e)][0];
    auto on_edge = [&](double x) {
      if (e < 2)
        consider(e == 0 ? 0.0 : 1.0, x);
      else
        consider(x, e == 2 ? 0.0 : 1.0);
    };
    on_edge(0.0);
    on_edge(1.0);
    bernstein::critical_point_minima(span, p, on_edge);
  }
  // Branch and bound over sub-patches, Newton in each surviving cell (depth 3: 1/8 × 1/8).
  const int pu = patch.degree_u, pv = patch.degree_v;
  struct Cell {
    std::vector<H> control;
    double s0, s1, t0, t1;
    int depth;
  };
  // The distance test of newton() stalls where |S − p|² stops changing in floating point, i.e. with
  // parameters still ~√ε ≈ 1e-8 off; polish by Newton on the stationarity condition itself,
  // g = ((S − p)·S_s, (S − p)·S_t) = 0, while |g| decreases. A parameter at 0 or 1 whose
  // gradient points out of the patch stays there (a boundary minimum: not orthogonal).
  auto polish = [&](double& s, double& t) {
    const double hu = patch.u1 - patch.u0, hv = patch.v1 - patch.v0;
    auto state = [&](double s1, double t1, Eigen::Vector2d& g, Eigen::Matrix2d& hm) {
      Vec3 d[3][3];
      patch_derivatives(patch, s1, t1, d);
      const Vec3 r = d[0][0] - p, Ss = d[1][0] * hu, St = d[0][1] * hv;
      g << r.dot(Ss), r.dot(St);
      const double mixed = Ss.dot(St) + r.dot(d[1][1] * hu * hv);
      hm << Ss.dot(Ss) + r.dot(d[2][0] * hu * hu), mixed, mixed,
          St.dot(St) + r.dot(d[0][2] * hv * hv);
    };
    auto free_part = [](const Eigen::Vector2d& g, bool fs, bool ft) {
      return std::hypot(fs ? g[0] : 0.0, ft ? g[1] : 0.0);
    };
    Eigen::Vector2d g;
    Eigen::Matrix2d hm;
    state(s, t, g, hm);
    for (int it = 0; it < 8; ++it) {
      const bool fs = !((s == 0 && g[0] > 0) || (s == 1 && g[0] < 0));
      const bool ft = !((t == 0 && g[1] > 0) || (t == 1 && g[1] < 0));
      const double before = free_part(g, fs, ft);
      if (before == 0) break;
      Eigen::Vector2d step(0, 0);
      if (fs && ft) {
        const double det = hm.determinant();
        if (!(hm(0, 0) > 0 && det > 0)) break;
        step << (hm(1, 1) * g[0] - hm(0, 1) * g[1]) / det,
            (hm(0, 0) * g[1] - hm(0, 1) * g[0]) / det;
      } else if (fs) {
        if (!(hm(0, 0) > 0)) break;
        step[0] = g[0] / hm(0, 0);
      } else if (ft) {
        if (!(hm(1, 1) > 0)) break;
        step[1] = g[1] / hm(1, 1);
      } else {
        break;
      }
      const double ns = std::clamp(s - step[0], 0.0, 1.0), nt = std::clamp(t - step[1], 0.0, 1.0);
      if (ns == s && nt == t) break;
      Eigen::Vector2d g1;
      Eigen::Matrix2d h1;
      state(ns, nt, g1, h1);
      if (!(free_part(g1, fs, ft) < before)) break;
      s = ns;
      t = nt;
      g = g1;
      hm = h1;
    }
  };
  auto newton = [&](double s0, double s1, double t0, double t1) {
    double s = 0.5 * (s0 + s1), t = 0.5 * (t0 + t1);
    Vec3 d[3][3];
    const double hu = patch.u1 - patch.u0, hv = patch.v1 - patch.v0;
    for (int it = 0; it < 30; ++it) {
      patch_derivatives(patch, s, t, d);
      // Derivatives in local (s, t): ∂/∂s = hu ∂/∂u.
      const Vec3 r = d[0][0] - p, Ss = d[1][0] * hu, St = d[0][1] * hv;
      const Vec3 Sss = d[2][0] * hu * hu, Sst = d[1][1] * hu * hv, Stt = d[0][2] * hv * hv;
      const Eigen::Vector2d g(r.dot(Ss), r.dot(St));
      Eigen::Matrix2d Hm;
      Hm << Ss.dot(Ss) + r.dot(Sss), Ss.dot(St) + r.dot(Sst), Ss.dot(St) + r.dot(Sst),
          St.dot(St) + r.dot(Stt);
      Eigen::Vector2d step;
      const double det = Hm.determinant();
      if (Hm(0, 0) > 0 && det > 1e-300) {
        step = -Hm.inverse() * g;
      } else {
        const double gn = Ss.squaredNorm() + St.squaredNorm();
        if (!(gn > 0)) break;
        step = -g / gn;  // gradient step scaled by the first fundamental form's trace
      }
      // Clamp to the patch and halve while the distance grows.
      const double f0 = r.squaredNorm();
      double ns = std::clamp(s + step[0], 0.0, 1.0), nt = std::clamp(t + step[1], 0.0, 1.0);
      for (int h = 0; h < 20 && (patch_point(patch, ns, nt) - p).squaredNorm() > f0; ++h) {
        step *= 0.5;
        ns = std::clamp(s + step[0], 0.0, 1.0);
        nt = std::clamp(t + step[1], 0.0, 1.0);
      }
      const double moved = std::abs(ns - s) + std::abs(nt - t);
      s = ns;
      t = nt;
      if (moved < 1e-15) break;
    }
    polish(s, t);
    consider(s, t);
  };
  thread_local std::vector<Cell> stack;
  stack.clear();
  stack.push_back({patch.control, 0, 1, 0, 1, 0});
  while (!stack.empty()) {
    Cell cell = std::move(stack.back());
    stack.pop_back();
    Vec3 lo, hi;
    control_box(cell.control, lo, hi);
    if (box_distance2(p, lo, hi) > bound2()) continue;
    if (cell.depth == 3) {
      newton(cell.s0, cell.s1, cell.t0, cell.t1);
      continue;
    }
    std::vector<H> a, b, aa, ab, ba, bb;
    split(cell.control, pu, pv, 0, a, b);
    split(a, pu, pv, 1, aa, ab);
    split(b, pu, pv, 1, ba, bb);
    const double sm = 0.5 * (cell.s0 + cell.s1), tm = 0.5 * (cell.t0 + cell.t1);
    Cell children[4] = {{std::move(aa), cell.s0, sm, cell.t0, tm, cell.depth + 1},
                        {std::move(ab), cell.s0, sm, tm, cell.t1, cell.depth + 1},
                        {std::move(ba), sm, cell.s1, cell.t0, tm, cell.depth + 1},
                        {std::move(bb), sm, cell.s1, tm, cell.t1, cell.depth + 1}};
    // Nearest child on top of the stack.
    double dist[4];
    for (int c = 0; c < 4; ++c) {
      control_box(children[c].control, lo, hi);
      dist[c] = box_distance2(p, lo, hi);
    }
    int order[4] = {0, 1, 2, 3};
    std::sort(order, order + 4, [&](int x, int y) { return dist[x] > dist[y]; });
    for (int c : order)
      if (dist[c] <= bound2()) stack.push_back(std::move(children[c]));
  }
}

std::optional<SurfacePoint> SurfaceTree::closest_point(const Vec3& p, double max_distance) const {
  Best best;
  auto bound2 = [&]() {
    const double b = std::min(best.distance + tie_, max_distance);
    return b * b;
  };
  boxes_.search(p, bound2, [&](std::size_t patch) { solve_patch(p, patch, best, max_distance); });
  if (!(best.distance <= max_distance)) return std::nullopt;
  SurfacePoint r;
  r.u = best.u;
  r.v = best.v;
  r.patch = best.patch;
  r.local_u = best.s;
  r.local_v = best.t;
  r.point = patch_point(surface_.patches()[best.patch], best.s, best.t);
  r.distance = best.distance;
  return r;
}

}  // namespace warpkit
