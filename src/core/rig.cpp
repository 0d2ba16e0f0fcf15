#include "warpkit/core/rig.h"

#include <cstring>
#include <functional>
#include <stdexcept>

namespace warpkit {

namespace {

bool same_points(const PointMatrix& a, ConstPointsView b) {
  return a.rows() == b.rows() &&
         (a.rows() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * 3 * a.rows()) == 0);
}

/// Called with each enabled stage's index and input before it runs; returns false to stop.
using BeforeStage = std::function<bool(std::size_t stage, ConstPointsView input)>;

/// The one walk over a rig: out = rest, then every enabled stage in place on out, bound stages
/// through binding.stages (rebound where stale), Jacobians chained when asked for.
/// With bind_only, stops right after binding the last bound stage (its output is not needed).
void run_stages(const Rig& rig, RigBinding& binding, PointsView out, Mat3* jacobians,
                const RunOptions& run, const BeforeStage& before = {}, bool bind_only = false) {
  const Eigen::Index n = binding.rest.rows();
  if (out.rows() != n)
    throw Error("deform: output has " + std::to_string(out.rows()) +
                " points but the rig is bound to " + std::to_string(n));
  binding.rebound.clear();
  binding.stages.resize(rig.size());
  std::vector<Mat3> stage_jacobians;
  if (jacobians) {
    for (Eigen::Index i = 0; i < n; ++i) jacobians[i].setIdentity();
    stage_jacobians.resize(static_cast<std::size_t>(n));
  }
  std::size_t last_bound = 0;
  for (std::size_t s = 0; s < rig.size(); ++s)
    if (rig.stage(s).enabled && dynamic_cast<const BoundDeformer*>(rig.stage(s).warp.get()))
      last_bound = s + 1;
  if (bind_only && last_bound == 0) return;  // nothing binds: no pass over the points
  out = binding.rest;
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    if (!stage.enabled) continue;
    if (bind_only && s >= last_bound) return;
    run.check_cancel();
    const ConstPointsView input(out.data(), n, 3);
    if (before && !before(s, input)) return;
    Mat3* js = jacobians ? stage_jacobians.data() : nullptr;
    if (const auto* bound = dynamic_cast<const BoundDeformer*>(stage.warp.get())) {
      Binding& b = binding.stages[s];
      if (b.fingerprint != bound->bind_fingerprint() || b.offsets.empty() ||
          !same_points(b.rest, input)) {
        b = bound->bind(input, run);
        binding.rebound.push_back(s);
      }
      if (bind_only && s + 1 == last_bound) return;
      bound->deform(b, out, js);
    } else {
      binding.stages[s] = Binding{};
      if (js) stage.warp->jacobian(input, js);
      stage.warp->apply(input, out);
    }
    // Chain rule: J = J_s(p_{s−1}) · … · J_1(p_0).
    if (js)
      for (Eigen::Index i = 0; i < n; ++i)
        jacobians[i] = stage_jacobians[static_cast<std::size_t>(i)] * jacobians[i];
  }
}

}  // namespace

void Rig::push_back(std::shared_ptr<Warp> warp, std::string name, bool enabled) {
  if (!warp) throw std::invalid_argument("Rig::push_back: null warp");
  if (!name.empty() && find(name))
    throw std::invalid_argument("a stage named \"" + name + "\" already exists");
  stages_.push_back(Stage{std::move(warp), std::move(name), enabled});
}

std::optional<std::size_t> Rig::find(const std::string& name) const {
  for (std::size_t s = 0; s < stages_.size(); ++s)
    if (!name.empty() && stages_[s].name == name) return s;
  return std::nullopt;
}

std::size_t Rig::index_of(const std::string& name) const {
  if (const std::optional<std::size_t> s = find(name)) return *s;
  throw std::out_of_range("the rig has no stage named \"" + name + "\"");
}

void Rig::set_warp(std::size_t index, std::shared_ptr<Warp> warp) {
  if (!warp) throw std::invalid_argument("Rig::set_warp: null warp");
  stages_.at(index).warp = std::move(warp);
}

void Rig::set_name(std::size_t index, std::string name) {
  const std::optional<std::size_t> other = find(name);
  if (other && *other != index)
    throw std::invalid_argument("a stage named \"" + name + "\" already exists");
  stages_.at(index).name = std::move(name);
}

void Rig::apply(ConstPointsView in, PointsView out) const {
  // First enabled stage reads `in`, every later one works in place on `out`; a bound stage
  // binds once (BoundDeformer::apply).
  bool first = true;
  for (const Stage& s : stages_) {
    if (!s.enabled) continue;
    s.warp->apply(first ? in : as_const(out), out);
    first = false;
  }
  if (first && out.data() != in.data()) out = in;
}

void Rig::apply(ConstPointsViewF in, PointsViewF out) const {
  const Stage* only = nullptr;
  std::size_t enabled = 0;
  for (const Stage& s : stages_) {
    if (!s.enabled) continue;
    only = &s;
    ++enabled;
  }
  if (enabled == 0) {
    if (out.data() != in.data()) out = in;
  } else if (enabled == 1) {
    only->warp->apply(in, out);
  } else {
    Warp::apply(in, out);
  }
}

void Rig::jacobian(ConstPointsView in, Mat3* jacobians) const {
  RigBinding b;
  b.rest = in;
  PointMatrix out(in.rows(), 3);
  run_stages(*this, b, PointsView(out.data(), out.rows(), 3), jacobians, {});
}

void Rig::inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const {
  const Eigen::Index n = in.rows();
  for (Eigen::Index i = 0; i < n; ++i) has_preimage[i] = 1;
  if (out.data() != in.data()) out = in;
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(n));
  for (auto it = stages_.rbegin(); it != stages_.rend(); ++it) {
    if (!it->enabled) continue;
    it->warp->inverse(as_const(out), out, ok.data());
    for (Eigen::Index i = 0; i < n; ++i) has_preimage[i] &= ok[static_cast<std::size_t>(i)];
  }
}

std::vector<StageReport> Rig::check_domain_stages(ConstPointsView in) const {
  RigBinding b;
  b.rest = in;
  return warpkit::check_domain_stages(*this, b);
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

RigBinding bind(const Rig& rig, ConstPointsView rest, const RunOptions& run) {
  RigBinding b;
  b.rest = rest;
  PointMatrix out(rest.rows(), 3);
  run_stages(rig, b, PointsView(out.data(), out.rows(), 3), nullptr, run, {}, true);
  return b;
}

void deform(const Rig& rig, RigBinding& binding, PointsView out, Mat3* jacobians,
            const RunOptions& run) {
  if (out.rows() > 0 && out.data() == binding.rest.data())
    throw Error("deform: out must not alias the binding's rest points");
  run_stages(rig, binding, out, jacobians, run);
}

std::vector<StageReport> check_domain_stages(const Rig& rig, RigBinding& binding,
                                             const RunOptions& run) {
  std::vector<StageReport> reports;
  PointMatrix out(binding.rest.rows(), 3);
  run_stages(rig, binding, PointsView(out.data(), out.rows(), 3), nullptr, run,
             [&](std::size_t s, ConstPointsView input) {
               const DomainReport r = rig.stage(s).warp->check_domain(input);
               if (r.invalid || r.folded) reports.push_back({s, r});
               return r.invalid == 0;  // later stages would see undefined points
             });
  return reports;
}

}  // namespace warpkit
