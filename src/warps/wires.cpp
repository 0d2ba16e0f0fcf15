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

/// W's one-sided unit directions at the start of span k (the seam for k = 0 of a closed curve).
Vec3 corner_direction(const Curve& c, std::size_t k, double t) {
  const double u = c.spans()[k].begin;
  const Vec3 d1 = k == 0 ? c.direction(c.end(), Side::below) : c.direction(u, Side::below);
  const Vec3 d2 = c.direction(u, Side::above);
  return corner_blend(d1, d2, t);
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
      points, run, fingerprint_, [this](std::uint32_t i, const Vec3& p, std::vector<Influence>& out) {
        for (std::size_t w = 0; w < wires_.size(); ++w) {
          const WireData& d = wires_[w];
          const WireOptions& o = d.wire.options;
          const std::optional<CurvePoint> cp = d.tree->closest_point(p, o.radius);
          if (!cp) continue;
          const Vec3 v = p - cp->point;
          double x = cp->distance / o.radius;
          if (d.holder) {
            // Holder: the influence ends on the plane through H(R_p) normal to h (wires.h).
            const Vec3 h = d.holder->closest_point(cp->point)->point - cp->point;
            const double hh = h.squaredNorm();
            x = hh > 0 ? std::max(x, v.dot(h) / hh) : 1.0;
          }
          const double f = falloff(o.falloff, x);
          if (!(f > 0)) continue;
          Influence inf;
          inf.point = i;
          inf.source = static_cast<std::uint32_t>(w);
          inf.span = static_cast<std::uint32_t>(cp->span);
          inf.u = cp->local;
          inf.falloff = f;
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
  if (jacobians) local::jacobians_by_differences(*this, binding, jacobians);
  local::deform_points(binding, out, options_.blend, options_.localization, skip_,
                       [this](const Vec3& p, const Influence& inf) {
                         const WireData& d = wires_[inf.source];
                         const Curve& W = d.wire.deformed;
                         const BezierSpan& span = W.spans()[inf.span];
                         Vec3 wp, dw;
                         bezier_point_derivative(span, inf.u, wp, dw);
                         Vec3 tw;
                         if (inf.corner >= 0) {
                           tw = corner_direction(W, inf.span, inf.corner);
                         } else if (dw.norm() * (span.end - span.begin) > 1e-12 * W.scale()) {
                           tw = dw.normalized();
                         } else {
                           tw = W.direction(span.begin + inf.u * (span.end - span.begin),
                                            Side::above);  // vanishing W'
                         }
                         const WireOptions& o = d.wire.options;
                         return local::displacement(p, inf.closest, wp, inf.direction, tw,
                                                    inf.falloff, o.scale, o.rotation);
                       });
}

}  // namespace warpkit
