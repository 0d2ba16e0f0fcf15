#include "warpkit/warps/points.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <string>

#include "core/number_text.h"
#include "warps/fingerprint.h"
#include "warps/local_math.h"

namespace warpkit {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<points>", path, message);
}

std::string indexed(const char* field, std::size_t i) {
  return std::string(field) + "[" + std::to_string(i) + "]";
}

struct Cloud {
  const std::vector<Vec3>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 3, std::size_t>;

void check_tangents(const std::vector<Vec3>& t, std::size_t n, const char* field) {
  if (t.size() != n)
    fail(field, "expected " + std::to_string(n) + " tangents (one per point), got " +
                    std::to_string(t.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!(t[i].norm() > 0) || !t[i].allFinite())
      fail(indexed(field, i), "a tangent must be finite and non-zero");
}

}  // namespace

struct PointDeformer::Index {
  std::vector<Vec3> points;  ///< its own copy: copies of the deformer share the index safely
  Cloud cloud;
  Tree tree;
  explicit Index(const std::vector<Vec3>& reference)
      : points(reference),
        cloud{&points},
        tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

PointDeformer::~PointDeformer() = default;

PointDeformer::PointDeformer(std::vector<Vec3> reference, std::vector<Vec3> deformed,
                             PointsOptions options)
    : reference_(std::move(reference)),
      deformed_(std::move(deformed)),
      options_(std::move(options)) {
  const std::size_t n = reference_.size();
  if (n == 0) fail("reference", "a points deformer needs at least one point");
  if (deformed_.size() != n)
    fail("deformed", "expected " + std::to_string(n) + " points (as reference), got " +
                         std::to_string(deformed_.size()));
  for (std::size_t i = 0; i < n; ++i) {
    if (!reference_[i].allFinite()) fail(indexed("reference", i), "not finite");
    if (!deformed_[i].allFinite()) fail(indexed("deformed", i), "not finite");
  }
  auto check_array = [n](const std::vector<double>& a, const char* field, bool positive) {
    if (a.size() != 1 && a.size() != n)
      fail(field, "expected one value or " + std::to_string(n) + " (one per point), got " +
                      std::to_string(a.size()));
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string path = a.size() == 1 ? std::string(field) : indexed(field, i);
      if (positive && (!(a[i] > 0) || !std::isfinite(a[i])))
        fail(path, "must be > 0, got " + number_text(a[i]));
      if (!std::isfinite(a[i])) fail(path, "must be finite");
    }
  };
  check_array(options_.radius, "radius", true);
  check_array(options_.scale, "scale", false);
  if (!(options_.rotation >= 0 && options_.rotation <= 1))
    fail("rotation", "must be in [0, 1], got " + number_text(options_.rotation));
  if (!(options_.localization > 0) || !std::isfinite(options_.localization))
    fail("localization", "must be > 0, got " + number_text(options_.localization));
  if (options_.reference_tangents.empty() != options_.deformed_tangents.empty())
    fail(options_.reference_tangents.empty() ? "reference_tangents"
                                             : "deformed_tangents",  // the missing one
         "reference_tangents and deformed_tangents must be given together");
  if (!options_.reference_tangents.empty()) {
    check_tangents(options_.reference_tangents, n, "reference_tangents");
    check_tangents(options_.deformed_tangents, n, "deformed_tangents");
    // Unit copies for the formulas; options_ keeps the tangents as given (the rig writer's).
    for (const Vec3& t : options_.reference_tangents) reference_units_.push_back(t.normalized());
    for (const Vec3& t : options_.deformed_tangents) deformed_units_.push_back(t.normalized());
  }
  max_radius_ = *std::max_element(options_.radius.begin(), options_.radius.end());
  Vec3 lo = reference_[0], hi = lo;
  for (const Vec3& q : reference_) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  double s = (hi - lo).norm();
  if (!(s > 0)) s = 1;
  tie_ = 1e-12 * s;
  skip_ = 1e-12 * s;
  index_ = std::make_shared<const Index>(reference_);
  local::Fingerprint f(type());
  f.add(reference_).add(options_.radius).add(static_cast<int>(options_.falloff));
  f.add(static_cast<int>(options_.mode)).add(reference_units_);
  fingerprint_ = f.value();
}

void PointDeformer::set_deformed(std::vector<Vec3> deformed, std::vector<Vec3> deformed_tangents) {
  const std::size_t n = reference_.size();
  if (deformed.size() != n)
    fail("deformed", "expected " + std::to_string(n) + " points (as reference), got " +
                         std::to_string(deformed.size()));
  if (!options_.reference_tangents.empty()) {
    if (!deformed_tangents.empty()) {
      check_tangents(deformed_tangents, n, "deformed_tangents");
      deformed_units_.clear();
      for (const Vec3& t : deformed_tangents) deformed_units_.push_back(t.normalized());
      options_.deformed_tangents = std::move(deformed_tangents);
    }
  } else if (!deformed_tangents.empty()) {
    fail("deformed_tangents", "reference_tangents and deformed_tangents must be given together");
  }
  deformed_ = std::move(deformed);
}

PointsBinding PointDeformer::bind(ConstPointsView points, const RunOptions& run) const {
  const bool tangents = !options_.reference_tangents.empty();
  const std::size_t n = reference_.size();
  return local::bind_points(
      points, run, fingerprint_, [&](std::uint32_t i, const Vec3& p, std::vector<Influence>& out) {
        auto add = [&](std::size_t j, double distance) {
          const double x = distance / radius(j);
          const double f = falloff(options_.falloff, x);
          if (!(f > 0)) return;
          Influence inf;
          inf.point = i;
          inf.source = static_cast<std::uint32_t>(j);
          inf.held = Influence::held_u | Influence::held_v;
          inf.falloff = f;
          // ∂F/∂p = f'(x)·v̂/r_j, v = p − R_j (0 at v = 0, where f' = 0).
          if (distance > 0)
            inf.falloff_gradient =
                (falloff_derivative(options_.falloff, x) / (distance * radius(j))) *
                (p - reference_[j]);
          inf.closest = reference_[j];
          if (tangents) inf.direction = reference_units_[j];
          out.push_back(inf);
        };
        if (options_.mode == PointsMode::closest) {
          const std::size_t k = std::min<std::size_t>(n, 4);
          std::size_t idx[4];
          double d2[4];
          nanoflann::KNNResultSet<double, std::size_t> result(k);
          result.init(idx, d2);
          index_->tree.findNeighbors(result, p.data(), nanoflann::SearchParams());
          const double best = std::sqrt(d2[0]);
          if (!(best < max_radius_)) return;
          // Ties within tie_ of the nearest: the lowest index.
          std::size_t chosen = idx[0];
          for (std::size_t q = 1; q < k; ++q)
            if (std::sqrt(d2[q]) <= best + tie_) chosen = std::min(chosen, idx[q]);
          if (k < n && std::sqrt(d2[k - 1]) <= best + tie_) {
            std::vector<std::pair<std::size_t, double>> hits;
            const double r = best + tie_;
            index_->tree.radiusSearch(p.data(), r * r * (1 + 1e-15), hits,
                                      nanoflann::SearchParams(32, 0, false));
            for (const auto& h : hits)
              if (std::sqrt(h.second) <= best + tie_) chosen = std::min(chosen, h.first);
          }
          add(chosen, (p - reference_[chosen]).norm());
          return;
        }
        std::vector<std::pair<std::size_t, double>> hits;
        index_->tree.radiusSearch(p.data(), max_radius_ * max_radius_, hits,
                                  nanoflann::SearchParams(32, 0, false));
        std::sort(hits.begin(), hits.end());
        for (const auto& h : hits) add(h.first, std::sqrt(h.second));
      });
}

void PointDeformer::deform(const PointsBinding& binding, PointsView out, Mat3* jacobians) const {
  local::check_binding(binding, out, fingerprint_);
  const bool tangents = !options_.reference_tangents.empty();
  // `turned` (for the Jacobian): the displacement's tangent turn, reused by displacement_jacobian.
  auto displace = [&](const Vec3& p, const Influence& inf, local::Turned* turned) {
    const std::size_t j = inf.source;
    const Vec3 tw = tangents ? deformed_units_[j] : Vec3::Zero();
    return local::displacement(p, inf.closest, deformed_[j], inf.direction, tw, inf.falloff,
                               scale(j), options_.rotation, 0, turned);
  };
  auto delta = [&](const Vec3& p, const Influence& inf) { return displace(p, inf, nullptr); };
  // R_j, W_j and the tangents are fixed: only F depends on p (docs/jacobians.md).
  auto delta_jacobian = [&](const Vec3& p, const Influence& inf, Mat3& jacobian) {
    local::Turned turned;
    const Vec3 result = displace(p, inf, &turned);
    const std::size_t j = inf.source;
    const Vec3 tw = tangents ? deformed_units_[j] : Vec3::Zero();
    local::DisplacementDerivatives dd;
    dd.falloff = inf.falloff_gradient;
    jacobian = local::displacement_jacobian(p, inf.closest, deformed_[j], inf.direction, tw,
                                            inf.falloff, scale(j), options_.rotation, dd, 0,
                                            &turned);
    return result;
  };
  local::deform_points(binding, out, jacobians, Blend::biased, options_.localization, skip_, delta,
                       delta_jacobian);
}

}  // namespace warpkit
