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

}  // namespace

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
    WireData d{std::move(w), nullptr, nullptr};
    d.tree = std::make_shared<const CurveTree>(d.wire.reference);
    if (d.wire.options.holder) d.holder = std::make_shared<const CurveTree>(*d.wire.options.holder);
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
  }
  fingerprint_ = f.value();
}

void WireDeformer::set_deformed(std::size_t wire, Curve deformed) {
  if (wire >= wires_.size())
    throw std::out_of_range("set_deformed: no wire " + std::to_string(wire));
  check_same_structure(wires_[wire].wire.reference, deformed);
  wires_[wire].wire.deformed = std::move(deformed);
}

WiresBinding WireDeformer::bind(ConstPointsView points, const RunOptions& run) const {
  return local::bind_points(
      points, run, fingerprint_,
      [this](std::uint32_t i, const Vec3& p, std::vector<Influence>& out) {
        for (std::size_t w = 0; w < wires_.size(); ++w) {
          const WireData& d = wires_[w];
          const WireOptions& o = d.wire.options;
          const std::optional<CurvePoint> cp = d.tree->closest_point(p, o.radius);
          if (!cp) continue;
          const Vec3 v = p - cp->point;
          double x = cp->distance / o.radius;
          // ∂x/∂p of |v|/r is v̂ᵀ/r: ∂v/∂p = I − R'·∂u*ᵀ and v ⊥ R' at u* (stationarity), or
          // ∂u* = 0 where held.
          Vec3 dx = cp->distance > 0 ? Vec3(v / (cp->distance * o.radius)) : Vec3::Zero();
          const bool held = held_at(d.wire.reference, *cp);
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
              const Vec3 gh = parameter_gradient(*o.holder, hp->span, hp->local,
                                                 held_at(*o.holder, *hp), cp->point, hp->point, hd);
              const Mat3 drp = rd[1] * g.transpose();
              const Mat3 dh = (hd[1] * gh.transpose() - Mat3::Identity()) * drp;
              const Mat3 dv = Mat3::Identity() - drp;
              dx = ((dv.transpose() * h + dh.transpose() * v) / hh -
                    (2 * v.dot(h) / (hh * hh)) * (dh.transpose() * h));
            }
            x = std::max(x, xh);
          }
          const double f = falloff(o.falloff, x);
          if (!(f > 0)) continue;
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
          out.push_back(inf);
        }
      });
}

void WireDeformer::deform(const WiresBinding& binding, PointsView out, Mat3* jacobians) const {
  local::check_binding(binding, out, fingerprint_);
  // Δ, with W_p, t_W and whether t_W = unit(W').
  auto evaluate = [this](const Vec3& p, const Influence& inf, Vec3& wp, Vec3& tw, bool& unit_tw) {
    const WireData& d = wires_[inf.source];
    const Curve& W = d.wire.deformed;
    const BezierSpan& span = W.spans()[inf.span];
    Vec3 dw;
    bezier_point_derivative(span, inf.u, wp, dw);
    unit_tw = false;
    if (inf.corner >= 0) {
      tw = corner_direction(W, inf.span, inf.corner);
    } else if (dw.norm() * (span.end - span.begin) > 1e-12 * W.scale()) {
      tw = dw.normalized();
      unit_tw = true;
    } else {
      tw = W.direction(span.begin + inf.u * (span.end - span.begin),
                       Side::above);  // vanishing W'
    }
    const WireOptions& o = d.wire.options;
    return local::displacement(p, inf.closest, wp, inf.direction, tw, inf.falloff, o.scale,
                               o.rotation);
  };
  auto delta = [&evaluate](const Vec3& p, const Influence& inf) {
    Vec3 wp, tw;
    bool unit_tw;
    return evaluate(p, inf, wp, tw, unit_tw);
  };
  // docs/jacobians.md: u* moves by ∂u*/∂p (0 where held), R_p by R'·∂u*ᵀ, W_p by W'·∂u*ᵀ,
  // unit tangents by (I − t̂t̂ᵀ)·C''/|C'|·∂u*ᵀ; at a corner R_p stays and the directions follow
  // the corner rule's t(p).
  auto delta_jacobian = [this, &evaluate](const Vec3& p, const Influence& inf, Mat3& j) {
    Vec3 wp, tw;
    bool unit_tw;
    const Vec3 result = evaluate(p, inf, wp, tw, unit_tw);
    const WireData& d = wires_[inf.source];
    const Curve& R = d.wire.reference;
    const Curve& W = d.wire.deformed;
    local::DisplacementDerivatives dd;
    dd.falloff = inf.falloff_gradient;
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
      if (unit_tw) dd.deformed_direction = local::unit_derivative(wd[1], wd[2] * g.transpose());
    }
    const WireOptions& o = d.wire.options;
    j = local::displacement_jacobian(p, inf.closest, wp, inf.direction, tw, inf.falloff, o.scale,
                                     o.rotation, dd);
    return result;
  };
  local::deform_points(binding, out, jacobians, options_.blend, options_.localization, skip_, delta,
                       delta_jacobian);
}

}  // namespace warpkit
