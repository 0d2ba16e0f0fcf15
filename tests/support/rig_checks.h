#pragma once
// The rig writer's contract (docs/rig-format.md, "Canonical form"), checked on any rig:
// read_rig(serialize_rig(r)) deforms bit for bit as r does (positions and Jacobians, on points
// around every handle of the rig), and writing it again gives the same bytes.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "warpkit/core/rig.h"
#include "warpkit/io/deformer_registry.h"
#include "warpkit/io/rig.h"

namespace warpkit::test {

/// Points in the box around the rig's handles (and the unit box), grown by half its size.
inline PointMatrix points_around(const Rig& rig, int count, unsigned seed) {
  DeformerControls c;
  add_controls(rig, c);
  Vec3 lo = Vec3::Constant(-1), hi = Vec3::Constant(1);
  auto grow = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& w : c.curves)
    for (const Vec3& p : w.reference.points()) grow(p);
  for (const auto& s : c.points)
    for (const Vec3& p : s.reference) grow(p);
  for (const auto& s : c.surfaces)
    for (const Vec3& p : s.reference.points()) grow(p);
  for (const auto& l : c.lattices)
    for (const Vec3& p : l.reference) grow(p);
  const Vec3 pad = 0.5 * (hi - lo);
  lo -= pad;
  hi += pad;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  PointMatrix m(count, 3);
  for (int i = 0; i < count; ++i)
    for (int a = 0; a < 3; ++a) m(i, a) = lo[a] + u(rng) * (hi[a] - lo[a]);
  return m;
}

/// One deformer object (JSON text) as `deformers[0]` of a rig file "rig.json", through the rig
/// parser, so its errors carry the paths a file gets.
inline std::shared_ptr<Warp> parse_stage(const std::string& deformer) {
  return parse_rig("{\"deformers\": [" + deformer + "]}", "rig.json").stages().at(0).warp;
}

/// The InputError message parse_stage gives, or "no error".
inline std::string stage_error_of(const std::string& deformer) {
  try {
    parse_stage(deformer);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

inline ConstPointsView view_of(const PointMatrix& m) {
  return ConstPointsView(m.data(), m.rows(), 3);
}

inline bool same_bits(const double* a, const double* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

/// \returns the canonical text, for further checks.
inline std::string expect_round_trip(const Rig& rig, const std::string& label) {
  const std::string text = serialize_rig(rig);
  Rig again;
  try {
    again = parse_rig(text, label);
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": the canonical form does not parse: " << e.what() << "\n" << text;
    return text;
  }
  EXPECT_EQ(serialize_rig(again), text) << label;
  const PointMatrix p = points_around(rig, 200, 7);
  const auto n = p.rows();
  PointMatrix a(n, 3), b(n, 3);
  std::vector<Mat3> ja(static_cast<std::size_t>(n)), jb(static_cast<std::size_t>(n));
  // Per-vertex weights (core/weight.h) for the stages that have them: the same for both rigs.
  VertexWeights w;
  w.stages.resize(rig.size());
  for (std::size_t s = 0; s < rig.size(); ++s)
    if (rig.stage(s).weight && rig.stage(s).weight->per_vertex())
      for (Eigen::Index i = 0; i < n; ++i) w.stages[s].push_back(static_cast<double>((i * 7 + s) % 11) / 10);
  RigBinding ba = bind(rig, view_of(p), w), bb = bind(again, view_of(p), w);
  deform(rig, ba, PointsView(a.data(), n, 3), ja.data());
  deform(again, bb, PointsView(b.data(), n, 3), jb.data());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!same_bits(a.row(i).data(), b.row(i).data(), 3) ||
        !same_bits(ja[static_cast<std::size_t>(i)].data(), jb[static_cast<std::size_t>(i)].data(),
                   9)) {
      ADD_FAILURE() << label << ": point " << i << " deforms differently after the round trip\n"
                    << text;
      break;
    }
  }
  return text;
}

}  // namespace warpkit::test
