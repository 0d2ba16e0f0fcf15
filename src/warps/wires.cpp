#include "warpkit/warps/wires.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/number_text.h"
#include "warps/fingerprint.h"
#include "warps/local_math.h"

namespace warpkit {

namespace {

[[noreturn]] void fail(std::size_t wire, const std::string& field, const std::string& message) {
  throw InputError::at_path(
      "<wires>", "wires[" + std::to_string(wire) + "]" + (field.empty() ? "" : "." + field),
      message);
}

/// unit((1 − t)·d₁ + t·d₂), falling back to d₂ where the blend vanishes (a cusp turning back).
Vec3 corner_blend(const Vec3& d1, const Vec3& d2, double t) {
  const Vec3 m = (1 - t) * d1 + t * d2;
  const double length = m.norm();
  return length > 1e-300 ? Vec3(m / length) : d2;
}

/// One-sided unit directions d₁ (arriving) and d₂ (leaving) at the start of span k (the seam
/// for k = 0 of a closed curve).
void corner_directions(const Curve& c, std::size_t k, Vec3& d1, Vec3& d2) {
  const double u = c.spans()[k].begin;
  d1 = k == 0 ? c.direction(c.end(), Side::below) : c.direction(u, Side::below);
  d2 = c.direction(u, Side::above);
}

/// W's corner tangent at the start of span k: corner_blend of its one-sided directions.
Vec3 corner_direction(const Curve& c, std::size_t k, double t) {
  Vec3 d1, d2;
  corner_directions(c, k, d1, d2);
  return corner_blend(d1, d2, t);
}

/// The closest point stays put under a small move of p: an end of an open curve, or a corner
/// (Influence::held_u).
bool held_at(const Curve& c, const CurvePoint& cp) {
  if (cp.corner) return true;
  if (c.closed()) return false;
  return (cp.span == 0 && cp.local == 0) || (cp.span + 1 == c.spans().size() && cp.local == 1);
}

/// du*/dp (spline parameter per model unit) at a closest point `closest` = C(u*) of p:
/// 0 where held, else the stationarity rule (local_math.h). derivatives receives C, C', C''.
Vec3 parameter_gradient(const Curve& c, std::size_t span, double local, bool held, const Vec3& p,
                        const Vec3& closest, Vec3* derivatives) {
  bezier_derivatives(c.spans()[span], local, 2, derivatives);
  derivatives[0] = closest;
  return held ? Vec3::Zero() : local::closest_parameter_gradient(p, derivatives);
}

/// ∂ corner_blend(d1, d2, t)/∂p for ∂t/∂p = dt.
Mat3 corner_blend_derivative(const Vec3& d1, const Vec3& d2, double t, const Vec3& dt) {
  const Vec3 m = (1 - t) * d1 + t * d2;
  if (!(m.norm() > 1e-300)) return Mat3::Zero();
  return local::unit_derivative(m, (d2 - d1) * dt.transpose());
}

/// Whether a wire needs t* (any keys) or frames.
bool keyed(const WireOptions& o) {
  return o.twist_keys || o.radius_keys || o.scale_keys || o.frame == WireFrame::rmf;
}

/// The global parameter of local t in span k.
double global_parameter(const Curve& c, std::size_t k, double t) {
  const BezierSpan& s = c.spans()[k];
  return s.begin + t * (s.end - s.begin);
}

/// ψ + 2πk nearest to `reference` (the continuous lift).
double nearest_branch(double psi, double reference) {
  return psi + 2 * M_PI * std::round((reference - psi) / (2 * M_PI));
}

/// The largest value of a track (k_r: keys are monotone between keys, smooth included).
double largest_value(const KeyTrack& k) {
  double m = -INFINITY;
  for (const Key& key : k.keys()) m = std::max(m, key.value);
  return m;
}

/// A curve's frame normal at a bound point: at a corner the arriving normal turned by the
/// minimal rotation onto the blended tangent `t` (issue 10: inside the wedge N turns with
/// the corner rule's tangent), else the frame at u.
Vec3 frame_normal(const RotationMinimizingFrame& frame, std::size_t span, double local,
                  bool corner, const Vec3& t, const Vec3& arriving_direction) {
  const Curve& c = frame.curve();
  if (!corner) return frame.at(global_parameter(c, span, local)).normal;
  const double u = span == 0 ? c.end() : c.spans()[span].begin;
  const Vec3 n = frame.at(u, Side::below).normal;
  return minimal_rotation(arriving_direction, t, n, n);
}

}  // namespace

void WireDeformer::build_deformed_frame(WireData& d, std::size_t index) {
  const Curve& R = d.wire.reference;
  const Curve& W = d.wire.deformed;
  FrameOptions fo;
  if (d.wire.options.deformed_up) {
    fo.up = d.wire.options.deformed_up;
  } else {
    // N_W(0) = Rot(â₀, θ₀)·N_R(0): an untwisted W has ψ(0) = 0.
    const Frame r0 = d.reference_frame->at(R.begin());
    Vec3 axis;
    double angle = 0;
    const Vec3 t0 = W.direction(W.begin());
    fo.up = local::turn(r0.tangent, t0, axis, angle) ? local::rotate(axis, angle, r0.normal)
                                                     : r0.normal;
  }
  try {
    d.deformed_frame = std::make_shared<const RotationMinimizingFrame>(W, fo);
  } catch (const InputError& e) {
    fail(index, e.location() == "up" ? "deformed_up" : "deformed", e.message());
  }
  // ψ on a grid of each span, refined until consecutive values differ by ≤ 0.5 rad (mod 2π),
  // then lifted: each value on the branch nearest the one before (across spans too).
  const auto principal = [&d](double u, Side side) {
    const Frame fr = d.reference_frame->at(u, side), fw = d.deformed_frame->at(u, side);
    return local::frame_roll(fr.tangent, fw.tangent, fr.normal, fw.normal);
  };
  d.roll_table.assign(R.spans().size(), {});
  double previous = NAN;
  for (std::size_t k = 0; k < R.spans().size(); ++k) {
    std::vector<double>& values = d.roll_table[k];
    for (std::size_t n = 32;; n *= 2) {
      values.resize(n + 1);
      for (std::size_t j = 0; j <= n; ++j)
        values[j] = principal(global_parameter(R, k, static_cast<double>(j) / static_cast<double>(n)),
                              j == n ? Side::below : Side::above);
      double worst = 0;
      for (std::size_t j = 1; j <= n; ++j)
        worst = std::max(worst, std::abs(nearest_branch(values[j], values[j - 1]) - values[j - 1]));
      if (worst <= 0.5 || n >= 4096) break;
    }
    for (std::size_t j = 0; j < values.size(); ++j) {
      const double reference = j == 0 ? previous : values[j - 1];
      if (!std::isnan(reference)) values[j] = nearest_branch(values[j], reference);
    }
    previous = values.back();
  }
}

double WireDeformer::roll_of(const WireData& d, const Influence& inf, const Vec3& tw,
                             const Vec3& nw) const {
  const double psi = local::frame_roll(inf.direction, tw, inf.normal, nw);
  const std::vector<double>& table = d.roll_table[inf.span];
  double reference;
  if (inf.corner >= 0) {
    // In the wedge: between the value arriving (end of the span before) and leaving.
    const std::size_t spans = d.roll_table.size();
    const double before = d.roll_table[(inf.span + spans - 1) % spans].back();
    reference = (1 - inf.corner) * before + inf.corner * table.front();
  } else {
    const std::size_t n = table.size() - 1;
    const double x = inf.u * static_cast<double>(n);
    const std::size_t j = std::min(static_cast<std::size_t>(x), n - 1);
    reference = table[j] + (x - static_cast<double>(j)) * (table[j + 1] - table[j]);
  }
  return nearest_branch(psi, reference);
}

std::vector<std::pair<Frame, Frame>> WireDeformer::frames(std::size_t wire,
                                                          int per_span) const {
  const WireData& d = wires_.at(wire);
  const Curve& R = d.wire.reference;
  const Curve& W = d.wire.deformed;
  const WireOptions& o = d.wire.options;
  std::shared_ptr<const RotationMinimizingFrame> rf = d.reference_frame;
  if (!rf) {
    try {
      rf = std::make_shared<const RotationMinimizingFrame>(R);
    } catch (const InputError&) {
      return {};  // a zero-length R has no frame to draw
    }
  }
  const double length = rf->arc_length().length();
  std::vector<std::pair<Frame, Frame>> out;
  const int n = std::max(per_span, 2) - 1;
  for (std::size_t k = 0; k < R.spans().size(); ++k)
    for (int j = 0; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      const double u = global_parameter(R, k, t);
      const Side side = j == n ? Side::below : Side::above;
      const Frame fr = rf->at(u, side);
      const Vec3 tw = W.direction(u, side);
      double roll = o.twist_keys ? o.twist_keys->value(rf->arc_length().at(u) / length) : 0.0;
      if (d.deformed_frame) {
        Influence inf;
        inf.span = static_cast<std::uint32_t>(k);
        inf.u = t;
        inf.direction = fr.tangent;
        inf.normal = fr.normal;
        roll += roll_of(d, inf, tw, d.deformed_frame->at(u, side).normal);
      }
      Frame fw;
      fw.point = W.point(u);
      fw.tangent = fr.tangent;
      fw.normal = local::rotate(fr.tangent, o.rotation * roll, fr.normal);
      fw.binormal = local::rotate(fr.tangent, o.rotation * roll, fr.binormal);
      Vec3 axis;
      double angle = 0;
      if (o.rotation > 0 && local::turn(fr.tangent, tw, axis, angle)) {
        fw.tangent = local::rotate(axis, o.rotation * angle, fw.tangent);
        fw.normal = local::rotate(axis, o.rotation * angle, fw.normal);
        fw.binormal = local::rotate(axis, o.rotation * angle, fw.binormal);
      }
      out.emplace_back(fr, fw);
    }
  return out;
}

WireDeformer::WireDeformer(std::vector<Wire> wires, WiresOptions options) : options_(options) {
  if (wires.empty())
    throw InputError::at_path("<wires>", "wires", "a wires deformer needs at least one wire");
  if (!(options_.localization > 0) || !std::isfinite(options_.localization))
    throw InputError::at_path("<wires>", "localization",
                              "must be > 0, got " + number_text(options_.localization));
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t i = 0; i < wires.size(); ++i) {
    Wire& w = wires[i];
    const WireOptions& o = w.options;
    if (!(o.radius > 0) || !std::isfinite(o.radius))
      fail(i, "radius", "must be > 0, got " + number_text(o.radius));
    if (!(o.rotation >= 0 && o.rotation <= 1))
      fail(i, "rotation", "must be in [0, 1], got " + number_text(o.rotation));
    if (!std::isfinite(o.scale)) fail(i, "scale", "must be finite");
    if (o.radius_keys)
      for (std::size_t k = 0; k < o.radius_keys->keys().size(); ++k)
        if (!(o.radius_keys->keys()[k].value > 0))
          fail(i, "radius_keys[" + std::to_string(k) + "][1]",
               "must be > 0, got " + number_text(o.radius_keys->keys()[k].value));
    if (o.scale_keys && o.scale != 1)
      fail(i, "scale_keys", "cannot be given with scale (scale_keys replaces it)");
    if (o.frame != WireFrame::rmf) {
      if (o.up) fail(i, "up", "is only used with \"frame\": \"rmf\"");
      if (o.deformed_up) fail(i, "deformed_up", "is only used with \"frame\": \"rmf\"");
    }
    try {
      check_same_structure(w.reference, w.deformed);
    } catch (const InputError& e) {
      fail(i, "deformed", e.message());
    }
    const std::vector<Vec3>& pts = w.reference.points();
    if (w.reference.type() == CurveType::polyline || w.reference.degree() == 1) {
      for (std::size_t j = 1; j <= pts.size(); ++j) {
        if (j == pts.size() && !w.reference.closed()) break;
        if (pts[j % pts.size()] == pts[j - 1])
          fail(i, "reference",
               "points[" + std::to_string(j % pts.size()) + "] repeats points[" +
                   std::to_string(j - 1) + "]: a zero-length segment has no direction");
      }
    }
    for (const Vec3& q : pts) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    WireData d{std::move(w), nullptr, nullptr, nullptr, nullptr, nullptr, {}};
    d.tree = std::make_shared<const CurveTree>(d.wire.reference);
    if (d.wire.options.holder) d.holder = std::make_shared<const CurveTree>(*d.wire.options.holder);
    if (d.wire.options.frame == WireFrame::rmf) {
      FrameOptions fo;
      fo.up = d.wire.options.up;
      try {
        d.reference_frame = std::make_shared<const RotationMinimizingFrame>(d.wire.reference, fo);
      } catch (const InputError& e) {
        fail(i, e.location() == "up" ? "up" : "reference", e.message());
      }
      d.length = std::shared_ptr<const ArcLength>(d.reference_frame,
                                                  &d.reference_frame->arc_length());
      build_deformed_frame(d, i);
    } else {
      // t* is cached for every wire, so that adding twist or scale keys needs no new bind.
      d.length = std::make_shared<const ArcLength>(d.wire.reference);
      if (keyed(d.wire.options) && !(d.length->length() > 0))
        fail(i, "reference", "has zero length: keys along it need an arc length");
    }
    wires_.push_back(std::move(d));
  }
  double scale = (hi - lo).norm();
  if (!(scale > 0)) scale = 1;
  skip_ = 1e-12 * scale;
  local::Fingerprint f(type());
  for (const WireData& d : wires_) {
    const WireOptions& o = d.wire.options;
    f.add(d.wire.reference).add(o.radius).add(static_cast<int>(o.falloff));
    f.add(static_cast<int>(o.holder.has_value()));
    if (o.holder) f.add(*o.holder);
    // Issue 10's bind-time fields (the binding caches t*, F and R's frame), hashed only when
    // given so that rigs without them keep their fingerprint.
    if (o.radius_keys) {
      f.add("radius_keys").add(static_cast<int>(o.radius_keys->interp()));
      for (const Key& k : o.radius_keys->keys()) f.add(k.t).add(k.value);
    }
    if (o.frame == WireFrame::rmf) {
      f.add("rmf").add(static_cast<int>(o.up.has_value()));
      if (o.up) f.add(*o.up);
    }
  }
  fingerprint_ = f.value();
}

void WireDeformer::set_deformed(std::size_t wire, Curve deformed) {
  if (wire >= wires_.size())
    throw std::out_of_range("set_deformed: no wire " + std::to_string(wire));
  check_same_structure(wires_[wire].wire.reference, deformed);
  WireData& d = wires_[wire];
  if (d.reference_frame) {
    WireData next = d;
    next.wire.deformed = std::move(deformed);
    build_deformed_frame(next, wire);
    d = std::move(next);
  } else {
    d.wire.deformed = std::move(deformed);
  }
}

WiresBinding WireDeformer::bind(ConstPointsView points, const RunOptions& run) const {
  // How far each wire reaches: its radius, times its largest radius key.
  std::vector<double> reach(wires_.size());
  for (std::size_t w = 0; w < wires_.size(); ++w) {
    const WireOptions& o = wires_[w].wire.options;
    reach[w] = o.radius_keys ? o.radius * largest_value(*o.radius_keys) : o.radius;
  }
  // The influence of wire w on point i at p, if any, appended to out.
  const auto one_wire = [this, &reach](std::size_t w, std::uint32_t i, const Vec3& p,
                                       std::vector<Influence>& out) {
    const WireData& d = wires_[w];
    const WireOptions& o = d.wire.options;
    const std::optional<CurvePoint> cp = d.tree->closest_point(p, reach[w]);
    if (!cp) return;
    const Vec3 v = p - cp->point;
    const bool held = held_at(d.wire.reference, *cp);
    // t* (issue 10 §1), and the radius r·k_r(t*) with the keys.
    const double length = d.length->length();
    const double arc = length > 0 ? d.length->at(cp->parameter) / length : 0.0;
    double radius = o.radius;
    double key = 1, key_slope = 0;
    if (o.radius_keys) {
      o.radius_keys->evaluate(arc, key, key_slope);
      radius = o.radius * key;
    }
    double x = cp->distance / radius;
    // ∂x/∂p of |v|/r is v̂ᵀ/r: ∂v/∂p = I − R'·∂u*ᵀ and v ⊥ R' at u* (stationarity), or
    // ∂u* = 0 where held.
    Vec3 dx = cp->distance > 0 ? Vec3(v / (cp->distance * radius)) : Vec3::Zero();
    if (key_slope != 0 && !held) {
      // |v|/(r·k_r(t*)): −x·k_r'/k_r·∂t*, ∂t* = |R'|/L·∂u*.
      Vec3 rd[3];
      const Vec3 g =
          parameter_gradient(d.wire.reference, cp->span, cp->local, held, p, cp->point, rd);
      dx -= (x * key_slope / key) * (rd[1].norm() / d.length->length()) * g;
    }
    if (d.holder) {
      // Holder: the influence ends on the plane through H(R_p) normal to h (wires.h).
      const std::optional<CurvePoint> hp = d.holder->closest_point(cp->point);
      const Vec3 h = hp->point - cp->point;
      const double hh = h.squaredNorm();
      const double xh = hh > 0 ? v.dot(h) / hh : 1.0;
      if (hh > 0 && xh > x) {
        // ∂x/∂p of v·h/h·h, with R_p moving by R'·∂u*ᵀ and H(R_p) by H'·∂u_Hᵀ·∂R_p.
        Vec3 rd[3], hd[3];
        const Vec3 g =
            parameter_gradient(d.wire.reference, cp->span, cp->local, held, p, cp->point, rd);
        const Vec3 gh = parameter_gradient(*o.holder, hp->span, hp->local, held_at(*o.holder, *hp),
                                           cp->point, hp->point, hd);
        const Mat3 drp = rd[1] * g.transpose();
        const Mat3 dh = (hd[1] * gh.transpose() - Mat3::Identity()) * drp;
        const Mat3 dv = Mat3::Identity() - drp;
        dx = ((dv.transpose() * h + dh.transpose() * v) / hh -
              (2 * v.dot(h) / (hh * hh)) * (dh.transpose() * h));
      }
      x = std::max(x, xh);
    }
    const double f = falloff(o.falloff, x);
    if (!(f > 0)) return;
    Influence inf;
    inf.point = i;
    inf.source = static_cast<std::uint32_t>(w);
    inf.span = static_cast<std::uint32_t>(cp->span);
    inf.held = held ? Influence::held_u : 0;
    inf.u = cp->local;
    inf.falloff = f;
    inf.falloff_gradient = falloff_derivative(o.falloff, x) * dx;
    inf.closest = cp->point;
    if (cp->corner) {
      // Corner rule: t = (v·d₁)/(v·d₁ − v·d₂), ½ when the denominator is 0; in the corner's
      // wedge v·d₁ ≥ 0 ≥ v·d₂, so t ∈ [0, 1] (clamped against rounding).
      const double a = v.dot(cp->incoming), b = v.dot(cp->outgoing);
      const double den = a - b;
      const double t = den > 0 ? std::clamp(a / den, 0.0, 1.0) : 0.5;
      inf.corner = t;
      inf.direction = corner_blend(cp->incoming, cp->outgoing, t);
    } else {
      inf.direction = cp->outgoing;
    }
    inf.arc = arc;
    if (d.reference_frame)
      inf.normal = frame_normal(*d.reference_frame, cp->span, cp->local, cp->corner, inf.direction,
                                cp->incoming);
    out.push_back(inf);
  };
  // Every wire on every point, with bind_points' group hook: a wire whose box lies beyond its
  // reach from a whole group's box finds nothing for any point of it (CurveTree::beyond) and is
  // skipped for all of them (bit w of `near` clear; wires past the 64th are always searched).
  // On the benchmark's million points most of the eight million queries ended so, one at a time.
  struct Influences {
    const decltype(one_wire)* of_wire;
    const std::vector<WireData>* wires;
    const std::vector<double>* reach;
    std::uint64_t near = ~std::uint64_t{0};
    void group(const Vec3& lo, const Vec3& hi) {
      near = ~std::uint64_t{0};
      const std::size_t n = std::min<std::size_t>(wires->size(), 64);
      for (std::size_t w = 0; w < n; ++w)
        if ((*wires)[w].tree->beyond(lo, hi, (*reach)[w])) near &= ~(std::uint64_t{1} << w);
    }
    void operator()(std::uint32_t i, const Vec3& p, std::vector<Influence>& out) const {
      for (std::size_t w = 0; w < wires->size(); ++w)
        if (w >= 64 || ((near >> w) & 1)) (*of_wire)(w, i, p, out);
    }
  };
  return local::bind_points(points, run, fingerprint_, Influences{&one_wire, &wires_, &reach});
}

void WireDeformer::deform(const WiresBinding& binding, PointsView out, Mat3* jacobians) const {
  local::check_binding(binding, out, fingerprint_);
  // What the displacement takes besides the binding: W_p, t_W (and whether t_W = unit(W')),
  // and with keys or frames s(t*), the roll ψ + τ(t*) and N_W.
  struct Evaluation {
    Vec3 wp, tw, nw = Vec3::Zero();
    bool unit_tw = false;
    double scale = 1, roll = 0;
    local::Turned turned;  // the displacement's tangent turn, for its Jacobian (`record`)
  };
  auto evaluate = [this](const Vec3& p, const Influence& inf, Evaluation& e, bool record) {
    const WireData& d = wires_[inf.source];
    const Curve& W = d.wire.deformed;
    const BezierSpan& span = W.spans()[inf.span];
    Vec3 dw;
    bezier_point_derivative(span, inf.u, e.wp, dw);
    e.unit_tw = false;
    if (inf.corner >= 0) {
      e.tw = corner_direction(W, inf.span, inf.corner);
    } else if (dw.norm() * (span.end - span.begin) > 1e-12 * W.scale()) {
      e.tw = dw.normalized();
      e.unit_tw = true;
    } else {
      e.tw = W.direction(span.begin + inf.u * (span.end - span.begin),
                         Side::above);  // vanishing W'
    }
    const WireOptions& o = d.wire.options;
    e.scale = o.scale_keys ? o.scale_keys->value(inf.arc) : o.scale;
    e.roll = o.twist_keys ? o.twist_keys->value(inf.arc) : 0.0;
    if (d.deformed_frame) {
      Vec3 e1 = e.tw, e2;
      if (inf.corner >= 0) corner_directions(W, inf.span, e1, e2);
      e.nw = frame_normal(*d.deformed_frame, inf.span, inf.u, inf.corner >= 0, e.tw, e1);
      e.roll += roll_of(d, inf, e.tw, e.nw);
    }
    return local::displacement(p, inf.closest, e.wp, inf.direction, e.tw, inf.falloff, e.scale,
                               o.rotation, e.roll, record ? &e.turned : nullptr);
  };
  auto delta = [&evaluate](const Vec3& p, const Influence& inf) {
    Evaluation e;
    return evaluate(p, inf, e, false);
  };
  // docs/jacobians.md: u* moves by ∂u*/∂p (0 where held), R_p by R'·∂u*ᵀ, W_p by W'·∂u*ᵀ,
  // unit tangents by (I − t̂t̂ᵀ)·C''/|C'|·∂u*ᵀ; at a corner R_p stays and the directions follow
  // the corner rule's t(p). Keys: ∂t* = |R'|/L·∂u*ᵀ; frames: ∂N = −t̂·(Nᵀ·∂t̂) + roll rate·B·∂t
  // (the RMF's N' = −(N·T')T, in the wedge too, plus the closing roll).
  auto delta_jacobian = [this, &evaluate](const Vec3& p, const Influence& inf, Mat3& j) {
    Evaluation e;
    const Vec3 result = evaluate(p, inf, e, true);
    const WireData& d = wires_[inf.source];
    const Curve& R = d.wire.reference;
    const Curve& W = d.wire.deformed;
    const WireOptions& o = d.wire.options;
    local::DisplacementDerivatives dd;
    dd.falloff = inf.falloff_gradient;
    // Twist or scale keys or frames: the displacement depends on t* (radius keys act through
    // the bound F and ∂F only).
    const bool rolls_or_scales = o.twist_keys || o.scale_keys || d.deformed_frame;
    Vec3 darc = Vec3::Zero(), darc_w = Vec3::Zero();  // ∂t*, ∂(W's arc-length fraction)
    if (inf.corner >= 0) {
      Vec3 d1, d2, e1, e2;
      corner_directions(R, inf.span, d1, d2);
      corner_directions(W, inf.span, e1, e2);
      const Vec3 v = p - inf.closest;
      const double a = v.dot(d1), b = v.dot(d2), den = a - b;
      // t = a/(a − b): ∂t/∂p = (a·d₂ − b·d₁)/(a − b)²; constant ½ where the denominator is 0.
      const Vec3 dt = den > 0 ? Vec3((a * d2 - b * d1) / (den * den)) : Vec3::Zero();
      dd.reference_direction = corner_blend_derivative(d1, d2, inf.corner, dt);
      dd.deformed_direction = corner_blend_derivative(e1, e2, inf.corner, dt);
    } else {
      Vec3 rd[3], wd[3];
      const Vec3 g =
          parameter_gradient(R, inf.span, inf.u, inf.held & Influence::held_u, p, inf.closest, rd);
      bezier_derivatives(W.spans()[inf.span], inf.u, 2, wd);
      dd.closest = rd[1] * g.transpose();
      dd.deformed = wd[1] * g.transpose();
      const double width = R.spans()[inf.span].end - R.spans()[inf.span].begin;
      // t_R = unit(R') unless R' vanishes (then a limit direction that does not move).
      if (rd[1].norm() * width > 1e-12 * R.scale())
        dd.reference_direction = local::unit_derivative(rd[1], rd[2] * g.transpose());
      if (e.unit_tw) dd.deformed_direction = local::unit_derivative(wd[1], wd[2] * g.transpose());
      if (rolls_or_scales) darc = (rd[1].norm() / d.length->length()) * g;
      if (d.deformed_frame)
        darc_w = (wd[1].norm() / d.deformed_frame->arc_length().length()) * g;
    }
    if (rolls_or_scales) {
      dd.keyed = true;
      if (o.scale_keys) dd.scale = o.scale_keys->derivative(inf.arc) * darc;
      if (o.twist_keys) dd.roll = o.twist_keys->derivative(inf.arc) * darc;
      if (d.deformed_frame) {
        const Vec3& tr = inf.direction;
        const Vec3& nr = inf.normal;
        const Mat3 dnr = -tr * (nr.transpose() * dd.reference_direction) +
                         d.reference_frame->roll_rate() * tr.cross(nr) * darc.transpose();
        const Mat3 dnw = -e.tw * (e.nw.transpose() * dd.deformed_direction) +
                         d.deformed_frame->roll_rate() * e.tw.cross(e.nw) * darc_w.transpose();
        dd.roll += local::frame_roll_gradient(tr, e.tw, nr, e.nw, dd.reference_direction,
                                              dd.deformed_direction, dnr, dnw);
      }
    }
    j = local::displacement_jacobian(p, inf.closest, e.wp, inf.direction, e.tw, inf.falloff,
                                     e.scale, o.rotation, dd, e.roll, &e.turned);
    return result;
  };
  local::deform_points(binding, out, jacobians, options_.blend, options_.localization, skip_, delta,
                       delta_jacobian);
}

}  // namespace warpkit
