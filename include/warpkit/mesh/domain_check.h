#pragma once
/// \file domain_check.h
/// A rig's domain check on the points it is about to deform, stage by stage: where a stage is
/// undefined (an error: nothing should be written) or folds space (a warning), with counts, the
/// first point and the stage, and the located message the CLI prints (docs/errors.md, "Rig
/// applied to an object").

#include <cstddef>
#include <string>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

class Rig;
struct Mesh;
struct RigBinding;
struct VertexWeights;

/// One stage's finding.
struct DomainFinding {
  std::size_t stage = 0;  ///< index into the rig's warps: `deformers[stage]` in the rig file
  bool invalid = false;   ///< true: the stage is undefined there (an error); false: it folds
  std::size_t count = 0;  ///< points affected, > 0
  std::size_t first = 0;  ///< 0-based index of the first point affected
  std::size_t total = 0;  ///< points checked
  std::string what;       ///< the condition, e.g. "bend folds the object where k*z >= 1 (...)"

  /// `deformers[stage]`, the finding's JSON path in the rig file.
  std::string path() const;
};

/// How messages name the checked points: "<count> of <total> <plural> of <source>
/// [(first: <singular> K)]", K 1-based, the parenthesis omitted when `singular` is empty.
struct PointSetName {
  std::string plural;    ///< "vertices", "control points", "surface samples"
  std::string singular;  ///< "vertex", or "" when indices mean nothing to the user
  std::string source;    ///< "mesh.obj", "surf.json surfaces[0]"
};

/// The findings of Rig::check_domain_stages on `points` (N×3): each stage checked on the points
/// it receives from the stages before it, in stage order, one finding per stage that has invalid
/// points (then its folded ones are not reported) or else folded ones.
std::vector<DomainFinding> check_domain(const Rig& rig, ConstPointsView points);

/// check_domain on the vertices of `mesh`.
std::vector<DomainFinding> check_domain(const Rig& rig, const Mesh& mesh);

/// check_domain on the points `binding` holds (bind(rig, points)), rebinding only what
/// deform() would (check_domain_stages(rig, binding), core/rig.h).
std::vector<DomainFinding> check_domain(const Rig& rig, RigBinding& binding);

/// check_domain on `points` with their per-vertex weights, as through bind(rig, points,
/// weights) but without its copy of the points (check_domain_stages, core/rig.h).
std::vector<DomainFinding> check_domain(const Rig& rig, ConstPointsView points, VertexWeights weights);

/// The finding's message without the file and path: "<what> at 12 of 482 vertices of mesh.obj
/// (first: vertex 3)".
std::string describe(const DomainFinding& finding, const PointSetName& points);

}  // namespace warpkit
