#pragma once
/// \file rig.h
/// A rig: an ordered stack of stages applied one after another, D = D_n ∘ … ∘ D_1. A stage is a
/// warp with an optional name (unique within the rig) and an enabled flag (a disabled stage is
/// skipped everywhere). A Rig is itself a Warp (Jacobians by the chain rule, inverse in reverse
/// order) and is edited in place: a stage's warp can be replaced or changed through the rig.
///
/// Bind once, deform many (issue 9): bind(rig, rest) binds every bound stage (wires, points,
/// surface) on the output of the stages before it; deform(rig, binding, out) re-evaluates after
/// any edit, rebinding exactly the stages whose bind-time parameters or input changed.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "warpkit/core/binding.h"
#include "warpkit/core/run_options.h"
#include "warpkit/core/warp.h"
#include "warpkit/core/weight.h"

namespace warpkit {

/// Per-stage findings of check_domain_stages.
struct StageReport {
  std::size_t stage = 0;  ///< index into the rig's stages (deformers[stage] in the rig file)
  DomainReport report;
};

/// One stage of a rig.
struct Stage {
  std::shared_ptr<Warp> warp;
  std::string name;     ///< rig field `name`: "" = unnamed; unique within the rig otherwise
  bool enabled = true;  ///< rig field `enabled`: false mutes the stage (skipped everywhere)
  /// rig field `weight` (core/weight.h): D'(p) = p + w·(D(p) − p); none = w ≡ 1, the stage
  /// exactly as without weights.
  std::optional<StageWeight> weight;
};

class Rig final : public Warp {
 public:
  Rig() = default;
  /// Unnamed, enabled stages. \throw std::invalid_argument on a null warp.
  explicit Rig(const std::vector<std::shared_ptr<Warp>>& warps) {
    for (const auto& w : warps) push_back(w);
  }

  /// Appends a stage. \throw std::invalid_argument on a null warp or a name already used.
  void push_back(std::shared_ptr<Warp> warp, std::string name = {}, bool enabled = true);

  std::size_t size() const { return stages_.size(); }
  bool empty() const { return stages_.empty(); }
  const std::vector<Stage>& stages() const { return stages_; }
  /// \throw std::out_of_range for an index ≥ size().
  const Stage& stage(std::size_t index) const { return stages_.at(index); }
  /// The stage's warp, to read or to change in place (e.g. WireDeformer::set_deformed).
  Warp& warp(std::size_t index) const { return *stages_.at(index).warp; }
  /// Index of the stage named `name`, if any.
  std::optional<std::size_t> find(const std::string& name) const;
  /// Index of the stage named `name`. \throw std::out_of_range naming it when there is none.
  std::size_t index_of(const std::string& name) const;

  /// Replaces stage `index`'s warp (keeping its name and enabled flag).
  /// \throw std::invalid_argument on null, std::out_of_range on a bad index.
  void set_warp(std::size_t index, std::shared_ptr<Warp> warp);
  void set_enabled(std::size_t index, bool enabled) { stages_.at(index).enabled = enabled; }
  /// \throw std::invalid_argument when another stage already has the name.
  void set_name(std::size_t index, std::string name);
  /// Sets (or, with nullopt, removes) stage `index`'s weight. Never changes a binding: the
  /// weight is applied after the stage's deform. \throw std::invalid_argument for a constant
  /// outside [0, 1] or a mask source without a mask; std::out_of_range on a bad index.
  void set_weight(std::size_t index, std::optional<StageWeight> weight);
  /// The first enabled stage whose weight is per-vertex (vertex_property, file), if any: such a
  /// rig deforms only points that come with their weights (bind with VertexWeights).
  std::optional<std::size_t> first_per_vertex_stage() const;

  std::string type() const override { return "rig"; }
  /// The stages in order, weighted stages by their weight. \throw Error for a rig with
  /// per-vertex weights (first_per_vertex_stage: bare points have none; use bind/deform).
  void apply(ConstPointsView in, PointsView out) const override;
  /// float32 points: one enabled stage reads and writes them itself (a global warp in place,
  /// no copy); several go through float64 blocks (Warp's default), so the points are rounded
  /// to float once, not after every stage.
  void apply(ConstPointsViewF in, PointsViewF out) const override;
  /// The chain rule over the enabled stages, J = J_n(p_{n−1}) ⋯ J_1(p_0), one bind per bound
  /// stage.
  void jacobian(ConstPointsView in, Mat3* jacobians) const override;
  /// The stages' inverses in reverse order; a weighted stage's by Newton on its weighted map.
  /// \throw Error for a rig with per-vertex weights.
  void inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const override;
  DomainReport check_domain(ConstPointsView in) const override;

  /// Applies the stack to `in` stage by stage and reports every stage whose domain check finds
  /// invalid or folded points (each stage checked on the points it actually receives; the walk
  /// stops at the first stage with invalid points).
  std::vector<StageReport> check_domain_stages(ConstPointsView in) const;

 private:
  std::vector<Stage> stages_;
};

/// The bound state of a rig on a set of points (bind once, deform many).
struct RigBinding {
  PointMatrix rest;  ///< N×3 points the rig is bound to, model units
  /// One per rig stage, made by that stage's BoundDeformer::bind on the stage's input; empty
  /// (no rows) for stages that do not bind, are disabled or have not run yet.
  std::vector<Binding> stages;
  /// The stages bound or rebound by the last bind() or deform() call, in increasing order.
  std::vector<std::size_t> rebound;
  /// Per-vertex weights (core/weight.h): weights.stages[s] holds one w ∈ [0, 1] per rest point
  /// for a stage s whose weight is per-vertex; point i keeps weights.stages[s][i] through every
  /// stage.
  VertexWeights weights;
  /// Non-empty: the binding was read from this file (io/binding_file.h) and is reused as it is:
  /// where deform() (and everything that runs the stages through the binding) would rebind a
  /// stage, it throws InputError naming this file, the stage and what differs instead.
  std::string reuse_only;
  /// Buffers deform() keeps from call to call (a weighted stage's input and weights, the
  /// per-stage Jacobians), so that re-deforming through one binding allocates nothing: a fresh
  /// buffer of megabytes per call pays its page faults again whenever the allocator has given
  /// the memory back (docs/performance.md, "Allocation in the frame loop"). Not part of what
  /// the binding means: binding files and comparisons ignore it.
  struct Scratch {
    PointMatrix before;             ///< a weighted stage's input
    std::vector<double> w;          ///< its weights
    std::vector<Vec3> gradients;    ///< their gradients (a mask, with Jacobians)
    std::vector<Mat3> jacobians;    ///< one stage's Jacobians, before the chain rule
  } scratch;

  std::size_t point_count() const { return static_cast<std::size_t>(rest.rows()); }
};

/// Binds every enabled bound stage of `rig` on the output of the stages before it, once.
/// Reports progress per stage through `run` and stops with Cancelled.
/// \throw Error from a stage's bind (e.g. a non-finite point).
RigBinding bind(const Rig& rig, ConstPointsView rest, const RunOptions& run = {});

/// As bind, with the per-vertex weights of the rest points (RigBinding::weights): stages[s] one
/// w ∈ [0, 1] per point for each enabled stage s whose weight is per-vertex (io/weights.h
/// reads them from a mesh or a file). \throw Error naming `deformers[s].weight` when a stage's
/// weights are missing, have another count or lie outside [0, 1].
RigBinding bind(const Rig& rig, ConstPointsView rest, VertexWeights weights,
                const RunOptions& run = {});

/// Re-evaluates `rig` on the bound points into `out` (N×3; may not alias binding.rest) and,
/// when `jacobians` is not null, the Jacobians of the whole rig at the rest points into
/// jacobians[0 .. N). A stage's binding is reused while its input and its bind fingerprint
/// (BoundDeformer::bind_fingerprint) are unchanged; otherwise that stage is rebound here, on
/// its current input (binding.rebound lists it). Stages added or removed since the bind are
/// handled the same way. A weighted stage moves each point by w times its displacement and its
/// Jacobian is J' = I + w(J − I) + (D − p)∇wᵀ (core/weight.h).
/// \throw Error when out has another row count; Cancelled (out then unspecified); InputError
/// naming the file, `deformers[s]` and what differs where a stage would be rebound but the
/// binding is a stored one (RigBinding::reuse_only).
void deform(const Rig& rig, RigBinding& binding, PointsView out, Mat3* jacobians = nullptr,
            const RunOptions& run = {});

/// True when no enabled stage of `rig` binds (BoundDeformer): global warps, lattices, masks
/// and weights only. deform_in_place then makes no copy of the points.
bool binds_nothing(const Rig& rig);

/// One deform of `points`, which are their own rest points, in place: the bits of
/// bind(rig, points, weights) and then deform() into them, jacobians as deform(). For a rig that
/// binds nothing no binding is made, so nothing of the size of the points is copied (the
/// one-shot `warpkit deform`; docs/performance.md); a rig that binds is bound (a copy) and
/// deformed as usual. Unlike deform_mesh, a failure or cancellation half-way leaves the points
/// partly deformed. 	hrow as bind and deform.
void deform_in_place(const Rig& rig, PointsView points, VertexWeights weights = {},
                     Mat3* jacobians = nullptr, const RunOptions& run = {});

/// The weight w of stage `stage` at every bound point, as deform() applies it: on the stage's
/// input (the output of the enabled stages before it), per-vertex weights from the binding;
/// 1 everywhere when the stage has no weight. Runs (and rebinds) only the stages before it.
/// \throw std::out_of_range for a stage index ≥ rig.size(); Error as deform().
std::vector<double> stage_weights(const Rig& rig, RigBinding& binding, std::size_t stage,
                                  const RunOptions& run = {});

/// As Rig::check_domain_stages, on the bound points, rebinding only what deform() would (a rig of
/// one enabled stage is checked on binding.rest itself and leaves its rebinding, if any, to
/// deform(); unless the binding is a stored one, RigBinding::reuse_only).
std::vector<StageReport> check_domain_stages(const Rig& rig, RigBinding& binding,
                                             const RunOptions& run = {});

/// As check_domain_stages(rig, bind(rig, points, weights)), without the binding's copy of the
/// points (the domain check before deform_in_place). \throw as bind.
std::vector<StageReport> check_domain_stages(const Rig& rig, ConstPointsView points,
                                             VertexWeights weights, const RunOptions& run = {});

}  // namespace warpkit
