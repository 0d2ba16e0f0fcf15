#include "warpkit/warps/path.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "warpkit/core/errors.h"
#include "warpkit/curves/closest_point.h"
#include "warpkit/curves/frames.h"

namespace warpkit {

namespace {

// The table's targets: positions along the curve to 1e-11·L (so the circle-versus-bend test
// holds to 1e-8 with room) and the one-step frame transport to 1e-10 rad (the RMF's own bound
// is 1e-9).
constexpr double table_position_tolerance = 1e-11;
constexpr double table_frame_tolerance = 1e-10;
// Intervals per piece: start at 8 per span, double until the targets hold, at most 2^16
// (a piece whose u(σ) is not smooth, e.g. at a cusp, stops there).
constexpr std::size_t max_intervals = std::size_t(1) << 16;
// |up·T| above this: N = unit(up − (up·T)T) is ill-defined (issue 10).
constexpr double parallel_up = 0.999;
// Frenet: curvature·L below this counts as vanishing.
constexpr double vanishing_curvature = 1e-9;

[[noreturn]] void fail(const std::string& field, const std::string& message) {
  throw InputError::at_path("<path>", field, message);
}

Vec3 orthonormal(const Vec3& n, const Vec3& t) { return (n - n.dot(t) * t).normalized(); }

}  // namespace

/// One grid node of a piece: σ_i = piece.begin + i·step.
struct TableNode {
  double u, du;                 ///< u(σ_i), du/dσ there
  std::size_t span;             ///< the span holding u (at the piece's end: its last span)
  Vec3 point, tangent, normal;  ///< C, T and the RMF normal (rmf frames only)
};

/// A smooth stretch of the curve between corners (or ends), σ ∈ [begin, end].
struct Piece {
  double begin = 0, end = 0, step = 0, inverse_step = 0;
  std::size_t first_span = 0, last_span = 0;
  std::vector<TableNode> nodes;
};

/// What the frame computation gives at one σ.
struct Sample {
  Vec3 point, tangent, normal;
  Vec3 dpoint = Vec3::Zero(), dtangent = Vec3::Zero(), dnormal = Vec3::Zero();  ///< d/dσ
  double curvature = 0;  ///< |dT/dσ| (computed for frenet only)
};

struct Path::Data {
  Data(Curve c, const Options& o);
  Sample sample(double sigma, bool derivatives) const;
  void frame(Sample& s, const TableNode* from, bool derivatives, const Vec3* d) const;
  void build_piece(Piece& piece) const;

  Curve curve;
  ArcLength arc;
  std::optional<RotationMinimizingFrame> rmf;
  CurveTree tree;
  std::vector<Piece> pieces;
  double length = 0;
  AxisIndices ix;
  double lambda = 1, sigma0 = 0, volume = 1, roll = 0;
  PathFrame frame_kind;
  Vec3 up;
  Sample start, finish;  ///< the frames at σ = 0 and σ = L (for the straight continuations)
};

const char* path_mode_name(PathMode m) { return m == PathMode::fit ? "fit" : "keep_length"; }
const char* path_frame_name(PathFrame f) {
  return f == PathFrame::frenet ? "frenet" : f == PathFrame::up ? "up" : "rmf";
}
const char* path_volume_name(PathVolume v) { return v == PathVolume::keep ? "keep" : "none"; }

Path::Data::Data(Curve c, const Options& o)
    : curve(c), arc(c), tree(c), ix(o.axis), frame_kind(o.frame) {
  length = arc.length();
  if (!(length > 0)) fail("curve", "has zero length (a path needs a curve of positive length)");
  up = o.up ? *o.up : Vec3::Unit(ix.b);
  if (o.frame == PathFrame::rmf) {
    FrameOptions f;
    f.up = up;
    f.close = o.close_frame.value_or(true);
    try {
      rmf.emplace(curve, f);
    } catch (const InputError& e) {
      throw InputError::at_path("<path>", e.location(), e.message());
    }
    roll = rmf->roll_rate();
  } else {
    up.normalize();
  }
  // Pieces: split at every corner.
  const std::vector<BezierSpan>& spans = curve.spans();
  Piece piece;
  piece.first_span = 0;
  for (std::size_t k = 1; k <= spans.size(); ++k) {
    if (k < spans.size() && !curve.corner_before(k)) continue;
    piece.last_span = k - 1;
    piece.end = k < spans.size() ? arc.at(spans[k].begin) : length;
    pieces.push_back(piece);
    piece = Piece();
    piece.begin = pieces.back().end;
    piece.first_span = k;
  }
  for (Piece& p : pieces) build_piece(p);
  start = sample(0, true);
  finish = sample(length, true);
  if (o.mode == PathMode::keep_length) {
    lambda = o.stretch;
    sigma0 = o.offset;
  } else {
    lambda = o.stretch * length / (o.range->hi - o.range->lo);
    sigma0 = o.offset - lambda * o.range->lo;
  }
  volume = o.volume == PathVolume::keep ? 1 / std::sqrt(lambda) : 1.0;
}

void Path::Data::build_piece(Piece& piece) const {
  const std::vector<BezierSpan>& spans = curve.spans();
  const double u_begin = spans[piece.first_span].begin, u_end = spans[piece.last_span].end;
  const double width = piece.end - piece.begin;
  auto node_at = [&](double sigma, std::size_t i, std::size_t n) {
    TableNode t;
    const Side side = i == n ? Side::below : Side::above;
    t.u = i == 0 ? u_begin : i == n ? u_end : std::clamp(arc.parameter(sigma), u_begin, u_end);
    t.span = std::clamp(curve.span_index(t.u, side), piece.first_span, piece.last_span);
    t.point = curve.point(t.u);
    const double speed = curve.derivative(t.u, side).norm();
    t.du = speed > 0 ? 1 / speed : 0;  // 0: filled in below from the neighbours
    t.tangent = curve.direction(t.u, side);
    if (rmf) t.normal = rmf->transported(t.u, side).normal;
    return t;
  };
  std::size_t n = std::max<std::size_t>(8, 8 * (piece.last_span - piece.first_span + 1));
  for (;; n *= 2) {
    piece.step = width / static_cast<double>(n);
    piece.inverse_step = static_cast<double>(n) / width;
    piece.nodes.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i)
      piece.nodes[i] = node_at(piece.begin + piece.step * static_cast<double>(i), i, n);
    // Where |C'| vanishes (a cusp) du/dσ is infinite: use the secant slope instead.
    for (std::size_t i = 0; i <= n; ++i)
      if (piece.nodes[i].du == 0) {
        const std::size_t a = i == 0 ? 0 : i - 1, b = i == n ? n : i + 1;
        piece.nodes[i].du =
            (piece.nodes[b].u - piece.nodes[a].u) / (piece.step * static_cast<double>(b - a));
      }
    if (n >= max_intervals) break;
    bool fine = true;
    for (std::size_t i = 0; i < n && fine; ++i) {
      const double sigma = piece.begin + piece.step * (static_cast<double>(i) + 0.5);
      const TableNode &a = piece.nodes[i], &b = piece.nodes[i + 1];
      const double hermite =
          0.5 * (a.u + b.u) + piece.step * (a.du - b.du) / 8;  // the cubic at its midpoint
      const double exact = std::clamp(arc.parameter(sigma), u_begin, u_end);
      const double along = std::fabs(hermite - exact) * curve.derivative(exact).norm();
      if (along > table_position_tolerance * length) fine = false;
      if (rmf) {
        const Vec3 carried = double_reflection(a.point, a.tangent, a.normal, b.point, b.tangent);
        if ((orthonormal(carried, b.tangent) - b.normal).norm() > table_frame_tolerance)
          fine = false;
      }
    }
    if (fine) break;
  }
}

// Evaluates C, T, N (and d/dσ) at σ ∈ [0, L] from the table.
Sample Path::Data::sample(double sigma, bool derivatives) const {
  // The piece holding σ: the last one beginning at or before it (at a corner, the leaving one).
  std::size_t p = 0;
  if (pieces.size() > 1) {
    const auto it = std::upper_bound(pieces.begin(), pieces.end(), sigma,
                                     [](double x, const Piece& q) { return x < q.begin; });
    p = it == pieces.begin() ? 0 : static_cast<std::size_t>(it - pieces.begin()) - 1;
  }
  const Piece& piece = pieces[p];
  const std::size_t n = piece.nodes.size() - 1;
  const double x =
      std::clamp((sigma - piece.begin) * piece.inverse_step, 0.0, static_cast<double>(n));
  const std::size_t i = std::min(static_cast<std::size_t>(x), n - 1);
  const double r = x - static_cast<double>(i), h = piece.step;
  const TableNode &a = piece.nodes[i], &b = piece.nodes[i + 1];
  // Cubic Hermite u(σ) and its derivative.
  const double r2 = r * r, r3 = r2 * r;
  const double u =
      a.u + (b.u - a.u) * (3 * r2 - 2 * r3) + h * a.du * (r3 - 2 * r2 + r) + h * b.du * (r3 - r2);
  const double du =
      (b.u - a.u) * (6 * r - 6 * r2) / h + a.du * (3 * r2 - 4 * r + 1) + b.du * (3 * r2 - 2 * r);
  // The span holding u, near the one the node's parameter is in.
  const std::vector<BezierSpan>& spans = curve.spans();
  std::size_t k = a.span;
  while (k < piece.last_span && u > spans[k].end) ++k;
  while (k > piece.first_span && u < spans[k].begin) --k;
  const BezierSpan& span = spans[k];
  const double t = std::clamp((u - span.begin) / (span.end - span.begin), 0.0, 1.0);
  Sample s;
  Vec3 d[4];
  const int order = (derivatives ? 2 : 1) + (frame_kind == PathFrame::frenet ? 1 : 0);
  if (order == 1)
    bezier_point_derivative(span, t, d[0], d[1]);
  else
    bezier_derivatives(span, t, order, d);
  s.point = d[0];
  const double speed = d[1].norm();
  s.tangent = speed > 0 ? Vec3(d[1] / speed) : a.tangent;
  d[0] = Vec3(du, 0, 0);  // d[0] now carries du/dσ for frame()
  frame(s, &a, derivatives, d);
  return s;
}

// The frame at s.point/s.tangent; d = {(du/dσ, 0, 0), C', C'', C'''} (w.r.t. u) when
// derivatives are wanted.
void Path::Data::frame(Sample& s, const TableNode* from, bool derivatives, const Vec3* d) const {
  const Vec3& T = s.tangent;
  Vec3 tu = Vec3::Zero();  // dT/du
  double du = 0;
  if (derivatives || frame_kind == PathFrame::frenet) {
    du = d[0].x();
    const double v = d[1].norm();
    if (v > 0) tu = (d[2] - T.dot(d[2]) * T) / v;
    s.dpoint = d[1] * du;
    s.dtangent = tu * du;
  }
  switch (frame_kind) {
    case PathFrame::rmf: {
      // Double reflection keeps N unit and ⊥ T up to rounding: no re-orthonormalisation.
      s.normal = double_reflection(from->point, from->tangent, from->normal, s.point, T);
      if (derivatives) s.dnormal = -s.normal.dot(s.dtangent) * T;  // N' = −(N·T')T
      return;
    }
    case PathFrame::up: {
      Vec3 w = up - up.dot(T) * T;
      // Exactly along up, N is undefined: the least-aligned axis stands in (check_domain
      // warns long before, at |up·T| > 0.999).
      if (!(w.norm() > 1e-12)) w = orthonormal(least_aligned_axis(T), T);
      const double wn = w.norm();
      s.normal = w / wn;
      if (derivatives) {
        const Vec3 dw = -up.dot(s.dtangent) * T - up.dot(T) * s.dtangent;
        s.dnormal = (dw - s.normal.dot(dw) * s.normal) / wn;
      }
      return;
    }
    case PathFrame::frenet: {
      const double v = d[1].norm();
      const double kn = tu.norm();
      s.curvature = v > 0 ? kn / v : 0;
      s.normal = kn > 0 ? Vec3(tu / kn) : Vec3(Vec3::Unit(ix.b));
      if (derivatives && kn > 0) {
        // d²T/du² = C'''/v − 2C''(C'·C'')/v³ − C'(C''·C'' + C'·C''')/v³ + 3C'(C'·C'')²/v⁵.
        const double v3 = v * v * v, dd = d[1].dot(d[2]);
        const Vec3 tuu = d[3] / v - 2 * d[2] * dd / v3 -
                         d[1] * (d[2].squaredNorm() + d[1].dot(d[3])) / v3 +
                         3 * d[1] * dd * dd / (v3 * v * v);
        s.dnormal = (tuu - s.normal.dot(tuu) * s.normal) / kn * du;
      }
      return;
    }
  }
}

// ---------------------------------------------------------------------------------------------

Path::Path(Curve curve, Options options) : options_(std::move(options)) {
  const Options& o = options_;
  if (!(o.stretch > 0)) fail("stretch", "must be > 0, got " + number_text(o.stretch));
  if (o.mode == PathMode::fit) {
    if (!o.range) fail("range", "missing required field (mode \"fit\" needs [lo, hi])");
    if (!(o.range->hi > o.range->lo))
      fail("range", "needs lo < hi, got [" + number_text(o.range->lo) + ", " +
                        number_text(o.range->hi) + "]");
  } else if (o.range) {
    fail("range", "is only used with mode \"fit\"");
  }
  if (o.up && !(o.up->norm() > 0)) fail("up", "must not be zero");
  if (o.up && o.frame == PathFrame::frenet)
    fail("up", "is not used with frame \"frenet\" (N follows the curvature)");
  if (o.close_frame && !(curve.closed() && o.frame == PathFrame::rmf))
    fail("close_frame", "only applies to a closed curve with frame \"rmf\"");
  if (o.scale_keys)
    for (std::size_t i = 0; i < o.scale_keys->keys().size(); ++i)
      if (o.scale_keys->keys()[i].value < 0)
        fail("scale_keys[" + std::to_string(i) + "][1]",
             "must be >= 0, got " + number_text(o.scale_keys->keys()[i].value) +
                 " (a negative scale turns the cross-section inside out)");
  data_ = std::make_shared<const Data>(std::move(curve), o);
}

const Curve& Path::curve() const { return data_->curve; }
double Path::length() const { return data_->length; }

namespace {

/// Everything apply and jacobian share: where p lands and the cross-section's frame there.
struct Landing {
  double alpha, beta, gamma, sigma;
  Sample s;
  double m = 1, dm = 0;      ///< cross-section scale and d/dσ
  double tau = 0, dtau = 0;  ///< twist (with the closing roll) and d/dσ
};

}  // namespace

// Evaluates the frame and keys where p lands.
static Landing land(const Path::Data& d, const Path::Options& o, const Vec3& p, bool derivatives) {
  Landing l;
  const Vec3 q = p - o.origin;
  l.alpha = q[d.ix.a];
  l.beta = q[d.ix.b];
  l.gamma = q[d.ix.c];
  double sigma = d.sigma0 + d.lambda * l.alpha;
  const double L = d.length;
  if (d.curve.closed()) sigma -= L * std::floor(sigma / L);
  l.sigma = sigma;
  if (sigma < 0 || sigma > L) {
    // Beyond an open end: straight along the end tangent with the end frame.
    const Sample& e = sigma < 0 ? d.start : d.finish;
    const double past = sigma < 0 ? sigma : sigma - L;
    l.s = e;
    l.s.point = e.point + past * e.tangent;
    l.s.dpoint = e.tangent;
    l.s.dtangent = l.s.dnormal = Vec3::Zero();
  } else {
    l.s = d.sample(sigma, derivatives);
  }
  const double t = sigma / L;
  if (o.scale_keys) {
    double k, dk;
    o.scale_keys->evaluate(t, k, dk);
    l.m = k * d.volume;
    l.dm = dk / L * d.volume;
  } else {
    l.m = d.volume;
  }
  if (o.twist_keys) {
    double tau, dtau;
    o.twist_keys->evaluate(t, tau, dtau);
    l.tau = tau;
    l.dtau = dtau / L;
  }
  if (d.roll != 0 && sigma >= 0 && sigma <= L) {
    l.tau += d.roll * t;
    l.dtau += d.roll / L;
  }
  return l;
}

Vec3 Path::apply(const Vec3& p) const {
  const Landing l = land(*data_, options_, p, false);
  const Vec3& n = l.s.normal;
  const Vec3 b = l.s.tangent.cross(n);
  if (l.tau == 0) return l.s.point + l.m * (l.beta * n + l.gamma * b);
  const double cs = std::cos(l.tau), sn = std::sin(l.tau);
  return l.s.point + l.m * (l.beta * (cs * n + sn * b) + l.gamma * (cs * b - sn * n));
}

Mat3 Path::jacobian(const Vec3& p) const {
  const Data& d = *data_;
  const Landing l = land(d, options_, p, true);
  const Sample& s = l.s;
  const Vec3 b = s.tangent.cross(s.normal);
  const Vec3 db = s.dtangent.cross(s.normal) + s.tangent.cross(s.dnormal);
  const double cs = std::cos(l.tau), sn = std::sin(l.tau);
  const Vec3 nt = cs * s.normal + sn * b, bt = cs * b - sn * s.normal;
  // d/dσ of N_τ = cos τ N + sin τ B and B_τ = cos τ B − sin τ N.
  const Vec3 dnt = l.dtau * bt + cs * s.dnormal + sn * db;
  const Vec3 dbt = -l.dtau * nt + cs * db - sn * s.dnormal;
  const Vec3 along =
      s.dpoint + l.dm * (l.beta * nt + l.gamma * bt) + l.m * (l.beta * dnt + l.gamma * dbt);
  Mat3 j;
  j.col(d.ix.a) = d.lambda * along;
  j.col(d.ix.b) = l.m * nt;
  j.col(d.ix.c) = l.m * bt;
  return j;
}

std::optional<Vec3> Path::inverse(const Vec3& y) const {
  const Data& d = *data_;
  const std::optional<CurvePoint> c = d.tree.closest_point(y);
  if (!c) return std::nullopt;
  double sigma = d.arc.at(c->parameter);
  if (!d.curve.closed()) {
    // Past an end: the continuation's arc length.
    if (c->parameter <= d.curve.begin())
      sigma = std::min(0.0, (y - d.start.point).dot(d.start.tangent));
    if (c->parameter >= d.curve.end())
      sigma = d.length + std::max(0.0, (y - d.finish.point).dot(d.finish.tangent));
  }
  // The seed: α from σ, β and γ from the offsets along the twisted frame there.
  Vec3 x = options_.origin;
  x[d.ix.a] += (sigma - d.sigma0) / d.lambda;
  {
    const Landing l = land(d, options_, x, false);
    if (!(l.m > 0)) return std::nullopt;
    const Vec3 b = l.s.tangent.cross(l.s.normal);
    const double cs = std::cos(l.tau), sn = std::sin(l.tau);
    const Vec3 r = y - l.s.point;
    x[d.ix.b] += r.dot(cs * l.s.normal + sn * b) / l.m;
    x[d.ix.c] += r.dot(cs * b - sn * l.s.normal) / l.m;
  }
  // Newton with step halving while the residual grows (as invert_numerically).
  const InverseOptions options;
  const double target = options.tolerance * (1 + y.norm());
  Vec3 f = apply(x) - y;
  bool converged = f.norm() <= target;
  for (int it = 0; it < options.max_iterations && !converged; ++it) {
    const Mat3 j = jacobian(x);
    Eigen::FullPivLU<Mat3> lu(j);
    if (!lu.isInvertible()) return std::nullopt;
    const Vec3 step = lu.solve(f);
    double scale = 1;
    Vec3 next = x - step, fn = apply(next) - y;
    for (int h = 0; h < 30 && fn.norm() > f.norm(); ++h) {
      scale *= 0.5;
      next = x - scale * step;
      fn = apply(next) - y;
    }
    x = next;
    f = fn;
    converged = f.norm() <= target;
  }
  if (!converged) return std::nullopt;
  if (d.curve.closed()) {
    // The preimage with σ ∈ [0, L).
    const double s = d.sigma0 + d.lambda * (x[d.ix.a] - options_.origin[d.ix.a]);
    const double wrapped = s - d.length * std::floor(s / d.length);
    x[d.ix.a] = options_.origin[d.ix.a] + (wrapped - d.sigma0) / d.lambda;
  }
  return x;
}

DomainReport Path::check_domain(ConstPointsView in) const {
  const Data& d = *data_;
  DomainReport r;
  std::size_t first_folded = 0;
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    const Vec3 p = in.row(i).transpose();
    const auto index = static_cast<std::size_t>(i);
    if (d.frame_kind == PathFrame::frenet) {
      const Landing l = land(d, options_, p, true);
      if (!(l.s.curvature * d.length > vanishing_curvature)) {
        if (r.invalid++ == 0) r.first = index;
        continue;
      }
    }
    bool folded = jacobian(p).determinant() <= 0;
    if (d.frame_kind == PathFrame::up) {
      const Landing l = land(d, options_, p, false);
      if (std::fabs(l.s.tangent.dot(d.up)) > parallel_up) folded = true;
    }
    if (folded && r.folded++ == 0) first_folded = index;
  }
  if (r.invalid > 0) {
    r.what =
        "the curvature vanishes where the object lands on the curve (frame \"frenet\" needs N "
        "along the curvature)";
  } else if (r.folded > 0) {
    r.first = first_folded;
    r.what = d.frame_kind == PathFrame::up
                 ? "the path folds there or the curve runs nearly parallel to up (|up·T| > "
                   "0.999: frame \"up\" flips)"
                 : "the path folds there (the object reaches past the curve's centre of "
                   "curvature)";
  }
  return r;
}

}  // namespace warpkit
