// Adaptive refinement of a polygon mesh for a warp (refine.h, docs/refinement.md).
#include "warpkit/mesh/refine.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "warpkit/core/errors.h"
#include "warpkit/core/geometry.h"
#include "warpkit/core/warp.h"

namespace warpkit {
namespace {

Vec3 load(const std::vector<double>& a, std::size_t i) {
  return Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
}
void append3(std::vector<double>& a, const Vec3& v) { a.insert(a.end(), v.data(), v.data() + 3); }

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

/// Unit vector of s, or `fallback` where s is zero (two opposite normals) or not finite.
Vec3 renormalised(const Vec3& s, const Vec3& fallback) {
  const double length = s.norm();
  if (!(length > 0.0) || !std::isfinite(length)) return fallback;
  return s / length;
}

/// One face corner: a vertex and, for per-corner bindings, its uv and normal entries.
struct Corner {
  std::uint32_t p = kNoIndex, uv = kNoIndex, n = kNoIndex;
};

struct Face {
  std::vector<Corner> corners;
  std::uint32_t origin = 0;  ///< the input face it came from
  bool alive = true;         ///< false once replaced by its pieces
  bool checked = false;      ///< its sides and triangles were tested and passed (or cannot split)
};

/// A side of the mesh, keyed by the pair of its ends' canonical vertices (equal positions share
/// one, so faces that do not share vertex indices, as in STL, still split a side together).
struct EdgeState {
  bool tested = false;
  bool split = false;
  double deviation = 0.0;                  ///< |D((a+b)/2) − (D(a)+D(b))/2|, once tested
  Vec3 warped_mid = Vec3::Zero();          ///< D((a+b)/2), once tested
  std::uint32_t canonical_mid = kNoIndex;  ///< first vertex made at this midpoint
};

/// The batch of one round: points to warp and what each one is.
struct Batch {
  std::vector<double> points;  // 3 per point
  std::size_t add(const Vec3& p) {
    append3(points, p);
    return points.size() / 3 - 1;
  }
  std::size_t size() const { return points.size() / 3; }
};

class Refiner {
 public:
  Refiner(const Mesh& mesh, const Warp& warp, const RefineOptions& options)
      : mesh_(mesh), warp_(warp), options_(options) {}

  RefineStats run(Mesh& out) {
    RefineStats stats;
    stats.faces_before = mesh_.face_count();
    setup();
    bool changed = false;  // anything split or triangulated
    for (int round = 0;; ++round) {
      options_.run.check_cancel();
      options_.run.report(static_cast<double>(round) / (options_.max_depth + 1), "refining");
      bool round_changed = subdivide_all();
      std::vector<std::uint32_t> unchecked;
      for (std::uint32_t f = 0; f < faces_.size(); ++f)
        if (faces_[f].alive && !faces_[f].checked) unchecked.push_back(f);
      if (unchecked.empty()) break;
      const bool can_change = round < options_.max_depth;
      const bool decided = test_and_decide(unchecked, can_change);
      round_changed |= decided;
      changed |= round_changed;
      if (!can_change) {
        stats.depth_limited = would_change_;
        break;
      }
      if (round_changed) ++stats.rounds;
    }
    stats.split_edges = split_edges_;
    stats.added_vertices = positions_.size() / 3 - mesh_.vertex_count();
    changed |= stats.added_vertices > 0;
    if (changed)
      write(out, stats);
    else
      stats.faces_after = stats.faces_before;
    const RefineStats measured = measure_deviation(changed ? out : mesh_, warp_);
    stats.max_deviation = measured.max_deviation;
    stats.max_edge_deviation = measured.max_edge_deviation;
    stats.max_centroid_deviation = measured.max_centroid_deviation;
    return stats;
  }

 private:
  void setup() {
    positions_ = mesh_.positions;
    if (options_.vertex_values) values_ = *options_.vertex_values;
    uvs_ = mesh_.uvs;
    normals_ = mesh_.normals;
    const std::size_t n = mesh_.vertex_count();
    vertex_uvs_ = mesh_.uv_binding == AttributeBinding::per_vertex && uvs_.size() == 2 * n;
    vertex_normals_ = mesh_.normal_binding == AttributeBinding::per_vertex && normals_.size() == 3 * n;
    corner_uvs_ = !vertex_uvs_ && mesh_.corner_uvs.size() == mesh_.corner_count();
    corner_normals_ = !vertex_normals_ && mesh_.corner_normals.size() == mesh_.corner_count();

    // Canonical vertex per position (bitwise), so coincident vertices share their sides.
    canonical_.resize(n);
    struct Bits {
      std::uint64_t v[3];
      bool operator==(const Bits& o) const { return std::memcmp(v, o.v, sizeof v) == 0; }
    };
    struct BitsHash {
      std::size_t operator()(const Bits& b) const {
        return std::hash<std::uint64_t>()(b.v[0] * 0x9E3779B97F4A7C15ULL ^
                                          (b.v[1] + 0x632BE59BD9B4E019ULL) * 31 ^ b.v[2]);
      }
    };
    std::unordered_map<Bits, std::uint32_t, BitsHash> first;
    first.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      Bits b;
      std::memcpy(b.v, &positions_[3 * i], sizeof b.v);
      canonical_[i] = first.emplace(b, i).first->second;
    }

    warped_.resize(n);
    if (n > 0)
      warp_.apply(points_view(static_cast<const double*>(positions_.data()), n),
                  points_view(warped_[0].data(), n));

    faces_.resize(mesh_.face_count());
    for (std::size_t f = 0; f < mesh_.face_count(); ++f) {
      Face& face = faces_[f];
      // A mesh refined before keeps naming the file's faces (so refining twice still writes back).
      face.origin = mesh_.face_origin.size() == mesh_.face_count() ? mesh_.face_origin[f]
                                                                   : static_cast<std::uint32_t>(f);
      for (std::uint32_t c = mesh_.face_offsets[f]; c < mesh_.face_offsets[f + 1]; ++c)
        face.corners.push_back({mesh_.corner_positions[c],
                                corner_uvs_ ? mesh_.corner_uvs[c] : kNoIndex,
                                corner_normals_ ? mesh_.corner_normals[c] : kNoIndex});
    }
    touched_.assign(mesh_.face_count(), 0);
  }

  std::uint64_t side_key(std::uint32_t a, std::uint32_t b) const {
    return pair_key(canonical_[a], canonical_[b]);
  }

  std::uint32_t new_vertex(const Vec3& p, const Vec3& warped, std::uint32_t canonical) {
    const std::size_t added = positions_.size() / 3 + 1 - mesh_.vertex_count();
    if (added > options_.max_added_vertices)
      throw Error("refinement of " +
                  (mesh_.source_name.empty() ? std::string("the mesh") : mesh_.source_name) +
                  " needs more than " + std::to_string(options_.max_added_vertices) +
                  " new vertices at this tolerance; use a larger tolerance");
    if (positions_.size() / 3 >= kNoIndex - 1)
      throw Error("refinement would exceed 4294967294 vertices");
    const auto index = static_cast<std::uint32_t>(positions_.size() / 3);
    append3(positions_, p);
    warped_.push_back(warped);
    canonical_.push_back(canonical == kNoIndex ? index : canonical);
    return index;
  }

  /// The vertex at the midpoint of the side (a, b), made once per vertex pair.
  std::uint32_t midpoint_vertex(std::uint32_t a, std::uint32_t b, EdgeState& edge) {
    const std::uint64_t key = pair_key(a, b);
    const auto found = midpoints_.find(key);
    if (found != midpoints_.end()) return found->second;
    const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
    const Vec3 p = 0.5 * (load(positions_, lo) + load(positions_, hi));
    const std::uint32_t v = new_vertex(p, edge.warped_mid, edge.canonical_mid);
    if (edge.canonical_mid == kNoIndex) edge.canonical_mid = v;
    if (vertex_uvs_)
      for (int k = 0; k < 2; ++k) uvs_.push_back(0.5 * (uvs_[2 * lo + k] + uvs_[2 * hi + k]));
    if (vertex_normals_)
      append3(normals_, renormalised(load(normals_, lo) + load(normals_, hi), load(normals_, lo)));
    for (std::vector<double>& c : values_)
      if (!c.empty()) c.push_back(0.5 * (c[lo] + c[hi]));
    midpoints_.emplace(key, v);
    return v;
  }

  std::uint32_t midpoint_uv(std::uint32_t a, std::uint32_t b) {
    if (a == kNoIndex || b == kNoIndex) return kNoIndex;
    if (a == b) return a;
    const auto [it, inserted] =
        uv_midpoints_.emplace(pair_key(a, b), static_cast<std::uint32_t>(uvs_.size() / 2));
    if (inserted)
      for (int k = 0; k < 2; ++k) uvs_.push_back(0.5 * (uvs_[2 * a + k] + uvs_[2 * b + k]));
    return it->second;
  }

  std::uint32_t midpoint_normal(std::uint32_t a, std::uint32_t b) {
    if (a == kNoIndex || b == kNoIndex) return kNoIndex;
    if (a == b) return a;
    const auto [it, inserted] =
        normal_midpoints_.emplace(pair_key(a, b), static_cast<std::uint32_t>(normals_.size() / 3));
    if (inserted)
      append3(normals_, renormalised(load(normals_, a) + load(normals_, b), load(normals_, a)));
    return it->second;
  }

  /// A new vertex at the preimage centroid of a face, its attributes the corners' means; its
  /// warped position comes with the next batch.
  Corner centre(const std::vector<Corner>& corners) {
    Vec3 p = Vec3::Zero();
    for (const Corner& c : corners) p += load(positions_, c.p);
    p /= static_cast<double>(corners.size());
    Corner out;
    out.p = new_vertex(p, Vec3::Zero(), kNoIndex);
    pending_.push_back(out.p);
    const double w = 1.0 / static_cast<double>(corners.size());
    for (std::vector<double>& c : values_) {
      if (c.empty()) continue;
      double mean = 0;
      for (const Corner& k : corners) mean += w * c[k.p];
      c.push_back(mean);
    }
    if (vertex_uvs_) {
      double uv[2] = {0, 0};
      for (const Corner& c : corners)
        for (int k = 0; k < 2; ++k) uv[k] += w * uvs_[2 * c.p + k];
      uvs_.insert(uvs_.end(), uv, uv + 2);
    }
    if (vertex_normals_) {
      Vec3 s = Vec3::Zero();
      for (const Corner& c : corners) s += load(normals_, c.p);
      append3(normals_, renormalised(s, load(normals_, corners[0].p)));
    }
    const auto all = [&](std::uint32_t Corner::*member) {
      return std::all_of(corners.begin(), corners.end(),
                         [&](const Corner& c) { return c.*member != kNoIndex; });
    };
    if (corner_uvs_ && all(&Corner::uv)) {
      double uv[2] = {0, 0};
      for (const Corner& c : corners)
        for (int k = 0; k < 2; ++k) uv[k] += w * uvs_[2 * c.uv + k];
      out.uv = static_cast<std::uint32_t>(uvs_.size() / 2);
      uvs_.insert(uvs_.end(), uv, uv + 2);
    }
    if (corner_normals_ && all(&Corner::n)) {
      Vec3 s = Vec3::Zero();
      for (const Corner& c : corners) s += load(normals_, c.n);
      out.n = static_cast<std::uint32_t>(normals_.size() / 3);
      append3(normals_, renormalised(s, load(normals_, corners[0].n)));
    }
    return out;
  }

  void add_child(std::uint32_t origin, std::initializer_list<Corner> corners) {
    Face child;
    child.origin = origin;
    child.corners.assign(corners.begin(), corners.end());
    faces_.push_back(std::move(child));
  }

  /// Replaces every face with a split side by its pieces (and those pieces too, while any side
  /// of theirs is split). True if any face changed.
  bool subdivide_all() {
    bool any = false;
    std::vector<Corner> mids;
    std::vector<std::uint8_t> has;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      if (!faces_[f].alive) continue;
      const std::size_t n = faces_[f].corners.size();
      mids.assign(n, Corner{});
      has.assign(n, 0);
      int k = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const Corner a = faces_[f].corners[i], b = faces_[f].corners[(i + 1) % n];
        const auto it = edges_.find(side_key(a.p, b.p));
        if (it == edges_.end() || !it->second.split) continue;
        mids[i] = {midpoint_vertex(a.p, b.p, it->second), midpoint_uv(a.uv, b.uv),
                   midpoint_normal(a.n, b.n)};
        has[i] = 1;
        ++k;
      }
      if (k == 0) continue;
      any = true;
      faces_[f].alive = false;
      touched_[faces_[f].origin] = 1;
      const std::vector<Corner> c = faces_[f].corners;  // copy: faces_ grows below
      const std::uint32_t origin = faces_[f].origin;
      if (n == 3) {
        if (k == 3) {
          add_child(origin, {c[0], mids[0], mids[2]});
          add_child(origin, {mids[0], c[1], mids[1]});
          add_child(origin, {mids[2], mids[1], c[2]});
          add_child(origin, {mids[0], mids[1], mids[2]});
        } else if (k == 1) {
          const std::size_t i = has[0] ? 0 : has[1] ? 1 : 2;
          add_child(origin, {c[i], mids[i], c[(i + 2) % 3]});
          add_child(origin, {mids[i], c[(i + 1) % 3], c[(i + 2) % 3]});
        } else {
          // Side j (A, B) unsplit; B→C split at m1, C→A at m2: the corner triangle at C, and the
          // quad A B m1 m2 cut along its shorter diagonal (in the preimage).
          const std::size_t j = !has[0] ? 0 : !has[1] ? 1 : 2;
          const Corner A = c[j], B = c[(j + 1) % 3], C = c[(j + 2) % 3];
          const Corner m1 = mids[(j + 1) % 3], m2 = mids[(j + 2) % 3];
          add_child(origin, {m1, C, m2});
          const double am1 = (load(positions_, A.p) - load(positions_, m1.p)).squaredNorm();
          const double bm2 = (load(positions_, B.p) - load(positions_, m2.p)).squaredNorm();
          if (am1 <= bm2) {
            add_child(origin, {A, B, m1});
            add_child(origin, {A, m1, m2});
          } else {
            add_child(origin, {A, B, m2});
            add_child(origin, {B, m1, m2});
          }
        }
      } else {
        const Corner mid = centre(c);
        if (k == static_cast<int>(n)) {
          for (std::size_t i = 0; i < n; ++i)
            add_child(origin, {c[i], mids[i], mid, mids[(i + n - 1) % n]});
        } else {
          std::vector<Corner> boundary;
          for (std::size_t i = 0; i < n; ++i) {
            boundary.push_back(c[i]);
            if (has[i]) boundary.push_back(mids[i]);
          }
          for (std::size_t i = 0; i < boundary.size(); ++i)
            add_child(origin, {boundary[i], boundary[(i + 1) % boundary.size()], mid});
        }
      }
    }
    return any;
  }

  /// Tests the sides and triangles of the unchecked faces with one batched apply, then splits
  /// sides, marks faces for splitting or triangulates them (when `can_change`). True if anything
  /// was split or triangulated.
  bool test_and_decide(const std::vector<std::uint32_t>& unchecked, bool can_change) {
    Batch batch;
    const std::size_t pending_count = pending_.size();
    for (std::uint32_t v : pending_) batch.add(load(positions_, v));
    std::vector<std::pair<EdgeState*, std::pair<std::uint32_t, std::uint32_t>>> tested;
    std::vector<std::size_t> centroid_first(unchecked.size());
    for (std::size_t u = 0; u < unchecked.size(); ++u) {
      const Face& face = faces_[unchecked[u]];
      const std::size_t n = face.corners.size();
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t a = face.corners[i].p, b = face.corners[(i + 1) % n].p;
        EdgeState& edge = edges_[side_key(a, b)];
        if (edge.tested) continue;
        edge.tested = true;
        tested.push_back({&edge, {a, b}});
        batch.add(0.5 * (load(positions_, std::min(a, b)) + load(positions_, std::max(a, b))));
      }
    }
    for (std::size_t u = 0; u < unchecked.size(); ++u) {
      const Face& face = faces_[unchecked[u]];
      centroid_first[u] = batch.size();
      for (std::size_t k = 1; k + 1 < face.corners.size(); ++k)
        batch.add((load(positions_, face.corners[0].p) + load(positions_, face.corners[k].p) +
                   load(positions_, face.corners[k + 1].p)) /
                  3.0);
    }
    std::vector<double> result(batch.points.size());
    const std::size_t count = batch.size();
    if (count > 0)
      warp_.apply(points_view(static_cast<const double*>(batch.points.data()), count),
                  points_view(result.data(), count));
    const auto at = [&](std::size_t i) { return load(result, i); };

    for (std::size_t i = 0; i < pending_count; ++i) warped_[pending_[i]] = at(i);
    pending_.clear();
    bool changed = false;
    const double tol = options_.tolerance;
    std::size_t next = pending_count;
    for (auto& [edge, ends] : tested) {
      edge->warped_mid = at(next++);
      edge->deviation =
          (edge->warped_mid - 0.5 * (warped_[ends.first] + warped_[ends.second])).norm();
      if (edge->deviation > tol) split(*edge, can_change, changed);
    }
    for (std::size_t u = 0; u < unchecked.size(); ++u) {
      Face& face = faces_[unchecked[u]];
      const std::size_t n = face.corners.size();
      double worst = 0.0;
      for (std::size_t k = 1; k + 1 < n; ++k) {
        const Vec3 mean = (warped_[face.corners[0].p] + warped_[face.corners[k].p] +
                           warped_[face.corners[k + 1].p]) /
                          3.0;
        worst = std::max(worst, (at(centroid_first[u] + k - 1) - mean).norm());
      }
      face.checked = true;
      if (worst > tol) {
        split_for_centroid(face, can_change, changed);
        continue;
      }
      if (n < 4 || any_side_split(face) || non_planarity(face) <= tol) continue;
      if (!can_change) {
        would_change_ = true;
        continue;
      }
      // Non-planar beyond TOL once warped: the fan triangulation that was measured.
      face.alive = false;
      touched_[face.origin] = 1;
      const std::vector<Corner> c = face.corners;
      const std::uint32_t origin = face.origin;
      for (std::size_t k = 1; k + 1 < n; ++k) add_child(origin, {c[0], c[k], c[k + 1]});
      changed = true;
    }
    return changed;
  }

  void split(EdgeState& edge, bool can_change, bool& changed) {
    if (edge.split) return;
    if (!can_change) {
      would_change_ = true;
      return;
    }
    edge.split = true;
    ++split_edges_;
    changed = true;
  }

  /// A face whose middle misses: split the sides that bend most (deviation at least half the
  /// face's largest), or, where the sides are nearly straight (a saddle), the longest ones
  /// (at least half the longest, in the preimage). Not all sides: a straight side shared with a
  /// face that needs nothing would make that face split too.
  void split_for_centroid(const Face& face, bool can_change, bool& changed) {
    const std::size_t n = face.corners.size();
    std::vector<EdgeState*> sides(n);
    std::vector<double> length(n);
    double bend = 0.0, longest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t a = face.corners[i].p, b = face.corners[(i + 1) % n].p;
      sides[i] = &edges_[side_key(a, b)];
      length[i] = (load(positions_, a) - load(positions_, b)).norm();
      bend = std::max(bend, sides[i]->deviation);
      longest = std::max(longest, length[i]);
    }
    const bool straight = bend <= 0.25 * options_.tolerance;
    for (std::size_t i = 0; i < n; ++i)
      if (straight ? length[i] >= 0.5 * longest : sides[i]->deviation >= 0.5 * bend)
        split(*sides[i], can_change, changed);
  }

  bool any_side_split(const Face& face) const {
    const std::size_t n = face.corners.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = edges_.find(side_key(face.corners[i].p, face.corners[(i + 1) % n].p));
      if (it != edges_.end() && it->second.split) return true;
    }
    return false;
  }

  /// Largest distance of the warped corners from their plane (Newell normal through their mean).
  double non_planarity(const Face& face) const {
    Vec3 g = Vec3::Zero();
    for (const Corner& c : face.corners) g += warped_[c.p];
    g /= static_cast<double>(face.corners.size());
    Vec3 normal = Vec3::Zero();
    const std::size_t n = face.corners.size();
    for (std::size_t i = 0; i < n; ++i)
      normal += (warped_[face.corners[i].p] - g).cross(warped_[face.corners[(i + 1) % n].p] - g);
    const double length = normal.norm();
    if (!(length > 0.0)) return 0.0;
    normal /= length;
    double worst = 0.0;
    for (const Corner& c : face.corners)
      worst = std::max(worst, std::abs((warped_[c.p] - g).dot(normal)));
    return worst;
  }

  void write(Mesh& out, RefineStats& stats) {
    std::vector<std::uint32_t> order;
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
      if (faces_[f].alive) order.push_back(f);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return faces_[a].origin < faces_[b].origin;
    });
    out.positions = std::move(positions_);
    if (options_.vertex_values) *options_.vertex_values = std::move(values_);
    out.uvs = std::move(uvs_);
    out.normals = std::move(normals_);
    out.face_offsets.assign(1, 0);
    out.corner_positions.clear();
    out.corner_uvs.clear();
    out.corner_normals.clear();
    out.face_origin.clear();
    for (std::uint32_t f : order) {
      for (const Corner& c : faces_[f].corners) {
        out.corner_positions.push_back(c.p);
        if (corner_uvs_) out.corner_uvs.push_back(c.uv);
        if (corner_normals_) out.corner_normals.push_back(c.n);
      }
      out.face_offsets.push_back(static_cast<std::uint32_t>(out.corner_positions.size()));
      out.face_origin.push_back(faces_[f].origin);
    }
    if (order.empty()) out.face_offsets.clear();
    stats.faces_after = order.size();
    stats.triangulated_faces =
        static_cast<std::size_t>(std::count(touched_.begin(), touched_.end(), 1));
  }

  const Mesh& mesh_;
  const Warp& warp_;
  const RefineOptions& options_;
  std::vector<double> positions_, uvs_, normals_;
  std::vector<std::vector<double>> values_;  ///< options_.vertex_values, extended
  bool vertex_uvs_ = false, vertex_normals_ = false, corner_uvs_ = false, corner_normals_ = false;
  std::vector<std::uint32_t> canonical_;
  std::vector<Vec3> warped_;
  std::vector<Face> faces_;
  std::vector<std::uint8_t> touched_;
  std::unordered_map<std::uint64_t, EdgeState>
      edges_;  // by canonical pair; never rehashed away: node-based
  std::unordered_map<std::uint64_t, std::uint32_t> midpoints_, uv_midpoints_, normal_midpoints_;
  std::vector<std::uint32_t> pending_;
  std::size_t split_edges_ = 0;
  bool would_change_ = false;
};

}  // namespace

double refine_tolerance(const Mesh& mesh, const RefineOptions& options) {
  if (options.relative_tolerance == 0.0) {
    if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
      throw std::invalid_argument("refinement tolerance must be positive and finite");
    return options.tolerance;
  }
  if (options.tolerance != 0.0)
    throw std::invalid_argument("refinement takes tolerance or relative_tolerance, not both");
  if (!(options.relative_tolerance > 0.0) || !std::isfinite(options.relative_tolerance))
    throw std::invalid_argument("refinement relative_tolerance must be positive and finite");
  const double diagonal =
      bounding_box_diagonal(points_view(mesh.positions.data(), mesh.vertex_count()));
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
    throw InputError::in_file(mesh.source_name.empty() ? std::string("<mesh>") : mesh.source_name,
                              "a relative tolerance needs a mesh with a bounding box of non-zero "
                              "size; give an absolute tolerance");
  return options.relative_tolerance * diagonal;
}

RefineStats refine_for_warp(Mesh& mesh, const Warp& warp, const RefineOptions& given) {
  RefineOptions options = given;
  options.tolerance = refine_tolerance(mesh, given);
  options.relative_tolerance = 0.0;
  if (options.max_depth < 0) throw std::invalid_argument("refinement max_depth must be >= 0");
  if (mesh.colored_vertices > 0)
    throw Error(
        "cannot refine " + (mesh.source_name.empty() ? std::string("the mesh") : mesh.source_name) +
        ": it has vertex colours, which warpkit does not hold in memory and so cannot interpolate");
  Mesh refined = mesh;
  RefineStats stats = Refiner(mesh, warp, options).run(refined);
  stats.tolerance = options.tolerance;
  // Every change adds a vertex or a face.
  if (stats.added_vertices > 0 || stats.faces_after != stats.faces_before)
    mesh = std::move(refined);
  return stats;
}

RefineStats measure_deviation(const Mesh& mesh, const Warp& warp) {
  RefineStats stats;
  const std::size_t n = mesh.vertex_count();
  std::vector<double> points = mesh.positions;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::unordered_map<std::uint64_t, std::uint8_t> seen;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t first = mesh.face_offsets[f], end = mesh.face_offsets[f + 1];
    for (std::uint32_t c = first; c < end; ++c) {
      const std::uint32_t a = mesh.corner_positions[c],
                          b = mesh.corner_positions[c + 1 < end ? c + 1 : first];
      if (seen.emplace(pair_key(a, b), 1).second)
        edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  for (const auto& [a, b] : edges)
    append3(points, 0.5 * (load(mesh.positions, a) + load(mesh.positions, b)));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t first = mesh.face_offsets[f];
    for (std::uint32_t c = first + 1; c + 1 < mesh.face_offsets[f + 1]; ++c)
      append3(points, (load(mesh.positions, mesh.corner_positions[first]) +
                       load(mesh.positions, mesh.corner_positions[c]) +
                       load(mesh.positions, mesh.corner_positions[c + 1])) /
                          3.0);
  }
  const std::size_t count = points.size() / 3;
  std::vector<double> warped(points.size());
  if (count > 0)
    warp.apply(points_view(static_cast<const double*>(points.data()), count),
               points_view(warped.data(), count));
  std::size_t next = n;
  for (const auto& [a, b] : edges) {
    const double d = (load(warped, next++) - 0.5 * (load(warped, a) + load(warped, b))).norm();
    stats.max_edge_deviation = std::max(stats.max_edge_deviation, d);
  }
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t first = mesh.face_offsets[f];
    for (std::uint32_t c = first + 1; c + 1 < mesh.face_offsets[f + 1]; ++c) {
      const Vec3 mean =
          (load(warped, mesh.corner_positions[first]) + load(warped, mesh.corner_positions[c]) +
           load(warped, mesh.corner_positions[c + 1])) /
          3.0;
      stats.max_centroid_deviation =
          std::max(stats.max_centroid_deviation, (load(warped, next++) - mean).norm());
    }
  }
  stats.max_deviation = std::max(stats.max_edge_deviation, stats.max_centroid_deviation);
  return stats;
}

}  // namespace warpkit
