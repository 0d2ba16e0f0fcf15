#pragma once
/// \file rig.h
/// A rig: an ordered stack of warps applied one after another, D = D_n ∘ … ∘ D_1.
/// A Rig is itself a Warp (Jacobians by the chain rule, inverse in reverse order).

#include <memory>
#include <vector>

#include "warpkit/core/warp.h"

namespace warpkit {

/// Per-stage findings of Rig::check_domain_stages.
struct StageReport {
  std::size_t stage = 0;   ///< index into the rig's warps (deformers[stage] in the rig file)
  DomainReport report;
};

class Rig final : public Warp {
 public:
  Rig() = default;
  explicit Rig(std::vector<std::shared_ptr<const Warp>> warps) : warps_(std::move(warps)) {}

  void push_back(std::shared_ptr<const Warp> warp) { warps_.push_back(std::move(warp)); }
  const std::vector<std::shared_ptr<const Warp>>& warps() const { return warps_; }
  bool empty() const { return warps_.empty(); }

  std::string type() const override { return "rig"; }
  void apply(ConstPointsView in, PointsView out) const override;
  void jacobian(ConstPointsView in, Mat3* jacobians) const override;
  void inverse(ConstPointsView in, PointsView out, std::uint8_t* has_preimage) const override;
  DomainReport check_domain(ConstPointsView in) const override;

  /// Applies the stack to `in` stage by stage and reports every stage whose domain check finds
  /// invalid or folded points (each stage checked on the points it actually receives).
  std::vector<StageReport> check_domain_stages(ConstPointsView in) const;

 private:
  std::vector<std::shared_ptr<const Warp>> warps_;
};

}  // namespace warpkit
