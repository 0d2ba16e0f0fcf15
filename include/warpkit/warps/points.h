#pragma once
/// \file points.h
/// Point-set warps (the founding article's isolated reference points; cf. Scodef, Borrel &
/// Rappoport 1994): reference points R_j with deformed positions W_j, each a one-point wire —
/// F = f(|p − R_j| / r_j), p' = R_j + F·(W_j − R_j) + Rot(â, ρ·θ·F)·[(1 + (s_j − 1)·F)·(p − R_j)],
/// the rotation turning the optional reference tangent of R_j onto the deformed one (none
/// without tangents). Nearest neighbours by a k-d tree (nanoflann).
/// Jacobian (docs/jacobians.md): R_j, W_j and the tangents are fixed, so only F moves,
/// ∂F = f'(x)·v̂ᵀ/r_j (v = p − R_j), through the displacement's and the biased blend's chain rule.

#include <memory>
#include <vector>

#include "warpkit/core/binding.h"
#include "warpkit/core/falloff.h"

namespace warpkit {

enum class PointsMode {
  closest,  ///< only the Euclidean-closest R_j acts (ties: lowest index), even where another's
            ///< larger radius would reach
  blend,    ///< every R_j within its radius acts; the displacements blend by Blend::biased
};

struct PointsOptions {
  std::vector<double> radius = {
      1.0};  ///< r_j > 0, model units: one value for all points, or one per point
  std::vector<double> scale = {1.0};  ///< s_j (finite): one value, or one per point
  double rotation = 1.0;              ///< ρ ∈ [0, 1]; only with tangents
  Falloff falloff = Falloff::smooth;
  PointsMode mode = PointsMode::closest;
  double localization = 1.0;  ///< m > 0 of the biased blend (mode blend)
  std::vector<Vec3>
      reference_tangents;  ///< empty, or one non-zero tangent per point (with deformed_tangents)
  std::vector<Vec3> deformed_tangents;  ///< empty, or one non-zero tangent per point
};

using PointsBinding = Binding;

class PointDeformer final : public BoundDeformer {
 public:
  /// \throw InputError (file "<points>", path = the field) on an empty reference, deformed of
  /// another size, radius/scale arrays of a size other than 1 or N, radius ≤ 0, rotation
  /// outside [0, 1], localization ≤ 0, tangents given for one side only, of the wrong count
  /// or of zero length.
  PointDeformer(std::vector<Vec3> reference, std::vector<Vec3> deformed,
                PointsOptions options = {});
  ~PointDeformer() override;

  std::size_t size() const { return reference_.size(); }
  const std::vector<Vec3>& reference() const { return reference_; }
  const std::vector<Vec3>& deformed() const { return deformed_; }
  const PointsOptions& options() const { return options_; }

  /// New deformed positions (and tangents, if the deformer has tangents); bindings stay valid.
  /// \throw InputError on a size mismatch or zero tangent.
  void set_deformed(std::vector<Vec3> deformed, std::vector<Vec3> deformed_tangents = {});

  PointsBinding bind(ConstPointsView points, const RunOptions& run = {}) const override;
  void deform(const PointsBinding& binding, PointsView out,
              Mat3* jacobians = nullptr) const override;
  std::string type() const override { return "points"; }

 private:
  struct Index;
  double radius(std::size_t j) const {
    return options_.radius.size() == 1 ? options_.radius[0] : options_.radius[j];
  }
  double scale(std::size_t j) const {
    return options_.scale.size() == 1 ? options_.scale[0] : options_.scale[j];
  }
  std::vector<Vec3> reference_, deformed_;
  PointsOptions options_;                               ///< as given (tangents not normalised)
  std::vector<Vec3> reference_units_, deformed_units_;  ///< unit tangents (empty: none)
  std::shared_ptr<const Index> index_;
  double max_radius_ = 0, tie_ = 0, skip_ = 0;
};

}  // namespace warpkit
