#include "warpkit/mesh/domain_check.h"

#include "warpkit/core/rig.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {

std::string DomainFinding::path() const { return "deformers[" + std::to_string(stage) + "]"; }

namespace {

std::vector<DomainFinding> findings_of(const std::vector<StageReport>& reports, std::size_t total) {
  std::vector<DomainFinding> findings;
  for (const StageReport& s : reports) {
    const DomainReport& r = s.report;
    if (!r.invalid && !r.folded) continue;
    DomainFinding f;
    f.stage = s.stage;
    f.invalid = r.invalid > 0;
    f.count = f.invalid ? r.invalid : r.folded;
    f.first = r.first;
    f.total = total;
    f.what = r.what;
    findings.push_back(std::move(f));
  }
  return findings;
}

}  // namespace

std::vector<DomainFinding> check_domain(const Rig& rig, ConstPointsView points) {
  return findings_of(rig.check_domain_stages(points), static_cast<std::size_t>(points.rows()));
}

std::vector<DomainFinding> check_domain(const Rig& rig, RigBinding& binding) {
  return findings_of(check_domain_stages(rig, binding), binding.point_count());
}

std::vector<DomainFinding> check_domain(const Rig& rig, ConstPointsView points, VertexWeights weights) {
  return findings_of(check_domain_stages(rig, points, std::move(weights)),
                     static_cast<std::size_t>(points.rows()));
}

std::vector<DomainFinding> check_domain(const Rig& rig, const Mesh& mesh) {
  return check_domain(rig, points_view(mesh.positions.data(), mesh.vertex_count()));
}

std::string describe(const DomainFinding& f, const PointSetName& points) {
  std::string text = f.what + " at " + std::to_string(f.count) + " of " + std::to_string(f.total) +
                     " " + points.plural + " of " + points.source;
  if (!points.singular.empty())
    text += " (first: " + points.singular + " " + std::to_string(f.first + 1) + ")";
  return text;
}

}  // namespace warpkit
