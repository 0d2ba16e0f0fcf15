#include "warpkit/core/rig.h"

namespace warpkit {

void Rig::apply(ConstPointsView in, PointsView out) const {
  if (warps_.empty()) {
    if (out.data() != in.data()) out = in;
    return;
  }
  // First stage reads `in`, every later stage works in place on `out`.
  warps_.front()->apply(in, out);
  for (std::size_t s = 1; s < warps_.size(); ++s) warps_[s]->apply(as_const(out), out);
}

void Rig::jacobian(ConstPointsView in, Mat3* jacobians) const {
  const Eigen::Index n = in.rows();
  for (Eigen::Index i = 0; i < n; ++i) jacobians[i].setIdentity();
  PointMatrix current = in;
  std::vector<Mat3> stage(static_cast<std::size_t>(n));
  for (const auto& w : warps_) {
    // Chain rule: J = J_s(p_{s-1}) · … · J_1(p_0).
    ConstPointsView cur(current.data(), n, 3);
    w->jacobian(cur, stage.data());
    for (Eigen::Index i = 0; i < n; ++i) jacobians[i] = stage[static_cast<std::size_t>(i)] * jacobians[i];
    w->apply(cur, PointsView(current.data(), n, 3));
  }
}

void Rig::inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const {
  const Eigen::Index n = in.rows();
  for (Eigen::Index i = 0; i < n; ++i) has_preimage[i] = 1;
  if (out.data() != in.data()) out = in;
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(n));
  for (auto it = warps_.rbegin(); it != warps_.rend(); ++it) {
    (*it)->inverse(as_const(out), out, ok.data());
    for (Eigen::Index i = 0; i < n; ++i) has_preimage[i] &= ok[static_cast<std::size_t>(i)];
  }
}

std::vector<StageReport> Rig::check_domain_stages(ConstPointsView in) const {
  std::vector<StageReport> reports;
  PointMatrix current = in;
  const Eigen::Index n = in.rows();
  for (std::size_t s = 0; s < warps_.size(); ++s) {
    ConstPointsView cur(current.data(), n, 3);
    DomainReport r = warps_[s]->check_domain(cur);
    if (r.invalid || r.folded) reports.push_back({s, r});
    if (r.invalid) break;  // later stages would see undefined points
    if (s + 1 < warps_.size()) warps_[s]->apply(cur, PointsView(current.data(), n, 3));
  }
  return reports;
}

DomainReport Rig::check_domain(ConstPointsView in) const {
  DomainReport total;
  for (const StageReport& s : check_domain_stages(in)) {
    if (total.what.empty()) {
      total.what = s.report.what;
      total.first = s.report.first;
    }
    total.invalid += s.report.invalid;
    total.folded += s.report.folded;
  }
  return total;
}

}  // namespace warpkit
