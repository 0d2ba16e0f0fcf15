#include "warpkit/core/rig.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <stdexcept>

#include "core/memory_advice.h"
#include "core/number_text.h"
#include "warpkit/core/errors.h"

namespace warpkit {

namespace {

std::string weight_path(std::size_t stage) {
  return "deformers[" + std::to_string(stage) + "].weight";
}

[[noreturn]] void throw_no_vertex_weights(std::size_t stage, const StageWeight& weight) {
  const std::string source = weight.source == WeightSource::file
                                 ? "{\"file\": \"" + weight.name + "\"}"
                                 : "{\"vertex_property\": \"" + weight.name + "\"}";
  throw Error(weight_path(stage) + ": per-vertex weights " + source +
              " exist only when deforming a mesh (a surface file, an implicit scene or bare "
              "points has none)");
}

/// The weights of stage `s` at its input points, into w (and ∇w into gradients when asked
/// and the weight is a mask). Per-vertex weights come from `vertex` (RigBinding::weights[s]).
void stage_weights(std::size_t s, const StageWeight& weight, ConstPointsView input,
                   const std::vector<double>* vertex, std::vector<double>& w,
                   std::vector<Vec3>* gradients) {
  const std::size_t n = static_cast<std::size_t>(input.rows());
  w.resize(n);
  if (gradients) gradients->clear();
  switch (weight.source) {
    case WeightSource::constant:
      std::fill(w.begin(), w.end(), weight.value);
      return;
    case WeightSource::vertex_property:
    case WeightSource::file:
      if (!vertex || vertex->size() != n) throw_no_vertex_weights(s, weight);
      std::copy(vertex->begin(), vertex->end(), w.begin());
      return;
    case WeightSource::mask:
      if (gradients) gradients->resize(n);
      weight.mask->weights(input, w.data(), gradients ? gradients->data() : nullptr);
      return;
  }
}

/// Stage `s` with its weight, in place: `out` holds the stage's input and becomes D'(p);
/// `js` (when not null) receives J'. `run_unweighted` writes D(p) into out (and J into js).
void run_weighted(std::size_t s, const StageWeight& weight, PointsView out, Mat3* js,
                  const std::vector<double>* vertex,
                  const std::function<void(PointsView, Mat3*)>& run_unweighted,
                  RigBinding::Scratch& scratch) {
  PointMatrix& before = scratch.before;
  before = out;  // reuses the buffer when the count is unchanged
  const ConstPointsView p(before.data(), before.rows(), 3);
  std::vector<double>& w = scratch.w;
  std::vector<Vec3>& gradients = scratch.gradients;
  stage_weights(s, weight, p, vertex, w, js ? &gradients : nullptr);
  run_unweighted(out, js);
  if (js)
    apply_weight_jacobians(p, as_const(out), w.data(),
                           gradients.empty() ? nullptr : gradients.data(), js);
  apply_weights(p, w.data(), out);
}

/// Points per block of the rig's own passes over every point (the copy of the rest points, the
/// binding's same-points check, the Jacobians' identity and chain), which run on all threads:
/// on one, the copy and the check were about 1 ms of `warpkit bench`'s 19-ms wires deform of a
/// million points (docs/performance.md, "The rig's own passes on both threads").
constexpr Eigen::Index kPassBlock = 65536;

bool same_points(const PointMatrix& a, ConstPointsView b) {
  if (a.rows() != b.rows()) return false;
  const Eigen::Index n = a.rows();
  bool same = true;
#pragma omp parallel for reduction(&& : same) if (n > kPassBlock)
  for (Eigen::Index i = 0; i < n; i += kPassBlock) {
    const Eigen::Index m = std::min(kPassBlock, n - i);
    same = same && std::memcmp(a.data() + 3 * i, b.data() + 3 * i, sizeof(double) * 3 * m) == 0;
  }
  return same;
}

/// out = rest, in blocks on all threads (a no-op where they are the same array).
void copy_points(ConstPointsView rest, PointsView out) {
  if (out.data() == rest.data()) return;
  const Eigen::Index n = rest.rows();
#pragma omp parallel for if (n > kPassBlock)
  for (Eigen::Index i = 0; i < n; i += kPassBlock) {
    const Eigen::Index m = std::min(kPassBlock, n - i);
    std::memcpy(out.data() + 3 * i, rest.data() + 3 * i, sizeof(double) * 3 * m);
  }
}

/// A stored binding (RigBinding::reuse_only) that deform() would have to rebind at stage s.
[[noreturn]] void throw_not_reusable(const Rig& rig, std::size_t s, const Binding& b,
                                     const BoundDeformer* bound, const std::string& file) {
  const Stage& stage = rig.stage(s);
  const std::string what =
      "the " + bound->type() + " stage" + (stage.name.empty() ? "" : " \"" + stage.name + "\"");
  const std::string why =
      b.offsets.empty() ? "the binding file holds no binding for it"
      : b.fingerprint != bound->bind_fingerprint()
          ? "bind fingerprint differs: its bind-time parameters (reference set, radius, falloff, "
            "mode, ...) are not the ones it was bound with"
          : "input points hash differs: its input (the output of the stages before it) is not "
            "the one it was bound on";
  throw InputError::at_path(file, "deformers[" + std::to_string(s) + "]",
                            what + ": " + why + "; bind again (warpkit bind)");
}

/// How many stages of the rig are enabled; `last` receives the index of the last of them.
std::size_t enabled_stages(const Rig& rig, std::size_t& last) {
  std::size_t count = 0;
  for (std::size_t s = 0; s < rig.size(); ++s)
    if (rig.stage(s).enabled) ++count, last = s;
  return count;
}

/// One past the last enabled stage that binds (0: the rig binds nothing).
std::size_t end_of_bound_stages(const Rig& rig) {
  std::size_t end = 0;
  for (std::size_t s = 0; s < rig.size(); ++s)
    if (rig.stage(s).enabled && dynamic_cast<const BoundDeformer*>(rig.stage(s).warp.get()))
      end = s + 1;
  return end;
}

/// Called with each enabled stage's index and input before it runs; returns false to stop.
using BeforeStage = std::function<bool(std::size_t stage, ConstPointsView input)>;

/// binding.rest as a view.
ConstPointsView rest_of(const RigBinding& binding) {
  return ConstPointsView(binding.rest.data(), binding.rest.rows(), 3);
}

/// The one walk over a rig: out = rest (binding.rest, or the points themselves when out is
/// them: deform_in_place), then every enabled stage in place on out, bound stages through
/// binding.stages (rebound where stale), Jacobians chained when asked for. With bind_only,
/// stops right after binding the last bound stage (its output is not needed).
void run_stages(const Rig& rig, RigBinding& binding, ConstPointsView rest, PointsView out,
                Mat3* jacobians, const RunOptions& run, const BeforeStage& before = {},
                bool bind_only = false) {
  const Eigen::Index n = rest.rows();
  if (out.rows() != n)
    throw Error("deform: output has " + std::to_string(out.rows()) +
                " points but the rig is bound to " + std::to_string(n));
  binding.rebound.clear();
  binding.stages.resize(rig.size());
  // Jacobians: the first stage that runs writes its own into `jacobians`; each later one
  // writes into stage_jacobians and is chained on. No stage at all: the identity (at the end).
  std::vector<Mat3>& stage_jacobians = binding.scratch.jacobians;
  bool chained = false;
  struct IdentityUnlessChained {  // on every return, a throw included
    Mat3* jacobians;
    Eigen::Index n;
    const bool& chained;
    ~IdentityUnlessChained() {
      if (!jacobians || chained) return;
#pragma omp parallel for if (n > kPassBlock)
      for (Eigen::Index i = 0; i < n; ++i) jacobians[i].setIdentity();
    }
  } identity{jacobians, n, chained};
  const std::size_t last_bound = end_of_bound_stages(rig);
  if (bind_only && last_bound == 0) return;  // nothing binds: no pass over the points
  copy_points(rest, out);
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    if (!stage.enabled) continue;
    if (bind_only && s >= last_bound) return;
    run.check_cancel();
    const ConstPointsView input(out.data(), n, 3);
    if (before && !before(s, input)) return;
    if (jacobians && chained) stage_jacobians.resize(static_cast<std::size_t>(n));
    Mat3* js = !jacobians ? nullptr : chained ? stage_jacobians.data() : jacobians;
    std::function<void(PointsView, Mat3*)> unweighted;
    if (const auto* bound = dynamic_cast<const BoundDeformer*>(stage.warp.get())) {
      Binding& b = binding.stages[s];
      if (b.fingerprint != bound->bind_fingerprint() || b.offsets.empty() ||
          !same_points(b.rest, input)) {
        if (!binding.reuse_only.empty()) throw_not_reusable(rig, s, b, bound, binding.reuse_only);
        b = bound->bind(input, run);
        binding.rebound.push_back(s);
      }
      if (bind_only && s + 1 == last_bound) return;
      unweighted = [bound, &b](PointsView o, Mat3* j) { bound->deform(b, o, j); };
    } else {
      binding.stages[s] = Binding{};
      unweighted = [&stage](PointsView o, Mat3* j) {
        const ConstPointsView in(o.data(), o.rows(), 3);
        if (j) stage.warp->jacobian(in, j);
        stage.warp->apply(in, o);
      };
    }
    if (stage.weight) {
      const std::vector<double>* vertex =
          s < binding.weights.stages.size() && !binding.weights.stages[s].empty()
              ? &binding.weights.stages[s]
                                                                     : nullptr;
      run_weighted(s, *stage.weight, out, js, vertex, unweighted, binding.scratch);
    } else {
      unweighted(out, js);
    }
    // Chain rule: J = J_s(p_{s−1}) · … · J_1(p_0); the first stage's J_1 is already there.
    if (js && chained) {
#pragma omp parallel for if (n > kPassBlock)
      for (Eigen::Index i = 0; i < n; ++i)
        jacobians[i] = stage_jacobians[static_cast<std::size_t>(i)] * jacobians[i];
    }
    if (js) chained = true;
  }
}

/// check_domain_stages on `rest`: binding.rest, or points of the caller with no copy in the binding.
std::vector<StageReport> check_domain_stages_of(const Rig& rig, RigBinding& binding, ConstPointsView rest,
                                                const RunOptions& run) {
  std::vector<StageReport> reports;
  const auto check = [&](std::size_t s, ConstPointsView input) {
    const DomainReport r = rig.stage(s).warp->check_domain(input);
    if (r.invalid || r.folded) reports.push_back({s, r});
    return r.invalid == 0;  // later stages would see undefined points
  };
  // One enabled stage (the usual rig) is checked on the rest points themselves: no copy of them
  // and no pass through the stage. Its binding is left to deform(), which rebinds what is stale
  // — except for a stored binding, whose staleness is an error best found here, before any work.
  std::size_t only = 0;
  if (enabled_stages(rig, only) == 1 && binding.reuse_only.empty()) {
    run.check_cancel();
    check(only, rest);
    return reports;
  }
  PointMatrix out(rest.rows(), 3);
  memory::advise_huge_pages(out.data(), sizeof(double) * out.size());
  run_stages(rig, binding, rest, PointsView(out.data(), out.rows(), 3), nullptr, run, check);
  return reports;
}

/// `weights` with one (possibly empty) entry per stage, checked against the rig and the n points
/// (bind's and deform_in_place's \throw).
VertexWeights checked_weights(const Rig& rig, std::size_t n, VertexWeights weights) {
  weights.stages.resize(rig.size());
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    if (!stage.enabled || !stage.weight || !stage.weight->per_vertex()) continue;
    const std::vector<double>& w = weights.stages[s];
    if (w.empty()) throw_no_vertex_weights(s, *stage.weight);
    if (w.size() != n)
      throw Error(weight_path(s) + ": " + std::to_string(w.size()) + " weights for " +
                  std::to_string(n) + " points");
    for (std::size_t i = 0; i < n; ++i)
      if (!(w[i] >= 0 && w[i] <= 1))
        throw Error(weight_path(s) + ": the weight of point " + std::to_string(i) +
                    " must be in [0, 1], got " + number_text(w[i]));
  }
  return weights;
}

}  // namespace

void Rig::push_back(std::shared_ptr<Warp> warp, std::string name, bool enabled) {
  if (!warp) throw std::invalid_argument("Rig::push_back: null warp");
  if (!name.empty() && find(name))
    throw std::invalid_argument("a stage named \"" + name + "\" already exists");
  stages_.push_back(Stage{std::move(warp), std::move(name), enabled, std::nullopt});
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

void Rig::set_weight(std::size_t index, std::optional<StageWeight> weight) {
  Stage& stage = stages_.at(index);
  if (weight && weight->source == WeightSource::constant &&
      !(weight->value >= 0 && weight->value <= 1))
    throw std::invalid_argument("Rig::set_weight: a constant weight must be in [0, 1]");
  if (weight && weight->source == WeightSource::mask && !weight->mask)
    throw std::invalid_argument("Rig::set_weight: a mask weight without a mask");
  stage.weight = std::move(weight);
}

std::optional<std::size_t> Rig::first_per_vertex_stage() const {
  for (std::size_t s = 0; s < stages_.size(); ++s)
    if (stages_[s].enabled && stages_[s].weight && stages_[s].weight->per_vertex()) return s;
  return std::nullopt;
}

void Rig::apply(ConstPointsView in, PointsView out) const {
  // First enabled stage reads `in`, every later one works in place on `out`; a bound stage
  // binds once (BoundDeformer::apply).
  RigBinding::Scratch scratch;  // shared by the weighted stages of this call
  bool first = true;
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    const Stage& stage = stages_[s];
    if (!stage.enabled) continue;
    if (!stage.weight) {
      stage.warp->apply(first ? in : as_const(out), out);
    } else {
      if (first && out.data() != in.data()) out = in;
      run_weighted(
          s, *stage.weight, out, nullptr, nullptr,
          [&stage](PointsView o, Mat3*) {
            stage.warp->apply(ConstPointsView(o.data(), o.rows(), 3), o);
          },
          scratch);
    }
    first = false;
  }
  if (first && out.data() != in.data()) out = in;
}

void Rig::apply(ConstPointsViewF in, PointsViewF out) const {
  std::size_t only = 0;
  const std::size_t enabled = enabled_stages(*this, only);
  if (enabled == 0) {
    if (out.data() != in.data()) out = in;
  } else if (enabled == 1) {
    stages_[only].warp->apply(in, out);
  } else {
    Warp::apply(in, out);
  }
}

void Rig::jacobian(ConstPointsView in, Mat3* jacobians) const {
  RigBinding b;  // no copy of `in`: run_stages reads it as the rest points
  PointMatrix out(in.rows(), 3);
  run_stages(*this, b, in, PointsView(out.data(), out.rows(), 3), jacobians, {});
}

void Rig::inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const {
  const Eigen::Index n = in.rows();
  for (Eigen::Index i = 0; i < n; ++i) has_preimage[i] = 1;
  if (out.data() != in.data()) out = in;
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(n));
  for (std::size_t s = stages_.size(); s-- > 0;) {
    const Stage& stage = stages_[s];
    if (!stage.enabled) continue;
    if (!stage.weight) {
      stage.warp->inverse(as_const(out), out, ok.data());
    } else {
      if (stage.weight->per_vertex()) throw_no_vertex_weights(s, *stage.weight);
      // The weighted stage alone, inverted by Newton on its map and exact Jacobian.
      Rig one;
      one.push_back(stage.warp);
      one.set_weight(0, stage.weight);
      invert_numerically(one, as_const(out), out, ok.data());
    }
    for (Eigen::Index i = 0; i < n; ++i) has_preimage[i] &= ok[static_cast<std::size_t>(i)];
  }
}

std::vector<StageReport> Rig::check_domain_stages(ConstPointsView in) const {
  RigBinding b;  // no copy of `in`
  return check_domain_stages_of(*this, b, in, {});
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
  return bind(rig, rest, VertexWeights{}, run);
}

RigBinding bind(const Rig& rig, ConstPointsView rest, VertexWeights weights,
                const RunOptions& run) {
  const std::size_t n = static_cast<std::size_t>(rest.rows());
  weights = checked_weights(rig, n, std::move(weights));
  RigBinding b;
  b.rest.resize(rest.rows(), 3);
  memory::advise_huge_pages(b.rest.data(), sizeof(double) * 3 * n);
  b.rest = rest;
  b.weights = std::move(weights);
  if (binds_nothing(rig)) {  // global warps only: no pass, no output buffer
    b.stages.resize(rig.size());
    return b;
  }
  PointMatrix out(rest.rows(), 3);
  memory::advise_huge_pages(out.data(), sizeof(double) * 3 * n);
  run_stages(rig, b, rest_of(b), PointsView(out.data(), out.rows(), 3), nullptr, run, {}, true);
  return b;
}

void deform(const Rig& rig, RigBinding& binding, PointsView out, Mat3* jacobians,
            const RunOptions& run) {
  if (out.rows() > 0 && out.data() == binding.rest.data())
    throw Error("deform: out must not alias the binding's rest points");
  run_stages(rig, binding, rest_of(binding), out, jacobians, run);
}

bool binds_nothing(const Rig& rig) { return end_of_bound_stages(rig) == 0; }

void deform_in_place(const Rig& rig, PointsView points, VertexWeights weights, Mat3* jacobians,
                     const RunOptions& run) {
  if (!binds_nothing(rig)) {
    RigBinding b = bind(rig, as_const(points), std::move(weights), run);
    return deform(rig, b, points, jacobians, run);
  }
  // Nothing binds: the stages read the points themselves (no copy of them).
  RigBinding b;
  b.weights = checked_weights(rig, static_cast<std::size_t>(points.rows()), std::move(weights));
  b.stages.resize(rig.size());
  run_stages(rig, b, as_const(points), points, jacobians, run);
}

std::vector<StageReport> check_domain_stages(const Rig& rig, RigBinding& binding,
                                             const RunOptions& run) {
  return check_domain_stages_of(rig, binding, rest_of(binding), run);
}

std::vector<StageReport> check_domain_stages(const Rig& rig, ConstPointsView points,
                                             VertexWeights weights, const RunOptions& run) {
  RigBinding b;  // no copy of the points
  b.weights = checked_weights(rig, static_cast<std::size_t>(points.rows()), std::move(weights));
  return check_domain_stages_of(rig, b, points, run);
}

}  // namespace warpkit

namespace warpkit {

std::vector<double> stage_weights(const Rig& rig, RigBinding& binding, std::size_t stage,
                                  const RunOptions& run) {
  const Stage& target = rig.stage(stage);
  const std::size_t n = binding.point_count();
  std::vector<double> w(n, 1.0);
  if (!target.weight) return w;
  PointMatrix out(binding.rest.rows(), 3);
  bool reached = false;
  run_stages(rig, binding, rest_of(binding), PointsView(out.data(), out.rows(), 3), nullptr, run,
             [&](std::size_t s, ConstPointsView input) {
               if (s < stage) return true;
               const std::vector<double>* vertex =
                   s < binding.weights.stages.size() && !binding.weights.stages[s].empty()
              ? &binding.weights.stages[s]
                                                                              : nullptr;
               stage_weights(s, *target.weight, input, vertex, w, nullptr);
               reached = true;
               return false;
             });
  if (!reached) {  // a disabled stage: weigh the output of the enabled ones before it
    Rig before;
    for (std::size_t s = 0; s < stage; ++s) {
      const Stage& st = rig.stage(s);
      before.push_back(st.warp, {}, st.enabled);
      before.set_weight(s, st.weight);
    }
    RigBinding b = binding;
    b.stages.resize(stage);
    b.weights.stages.resize(std::min(stage, b.weights.stages.size()));
    deform(before, b, PointsView(out.data(), out.rows(), 3), nullptr, run);
    const std::vector<double>* vertex =
        stage < binding.weights.stages.size() && !binding.weights.stages[stage].empty()
            ? &binding.weights.stages[stage]
                                                                          : nullptr;
    stage_weights(stage, *target.weight, ConstPointsView(out.data(), out.rows(), 3), vertex, w,
                  nullptr);
  }
  return w;
}

}  // namespace warpkit
