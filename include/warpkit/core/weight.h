#pragma once
/// \file weight.h
/// Weights and masks on rig stages (issue 14 §2): a stage with weight w moves a point by w times
/// its displacement,
///   D'(p) = p + w(p)·(D(p) − p),   w ∈ [0, 1],
/// with w = 0 returning p and w = 1 returning D(p) exactly (special-cased: p + 1·(D(p) − p) is
/// not D(p) in floating point). Jacobians (docs/jacobians.md, "Weighted stages"):
///   J' = I + w(J − I) + (D(p) − p)·∇wᵀ   (procedural masks, w a function of the stage's input)
///   J' = I + w(J − I)                    (per-vertex weights: w belongs to the vertex, ∇w = 0)
///
/// Where w comes from (rig field `weight`, docs/rig-format.md "Weights and masks"):
///  - a constant (`"weight": 0.5`);
///  - per-vertex weights (`{"vertex_property": "w"}`, `{"file": "w.txt"}`): one value per rest
///    point of the binding, attached to the point by its index; every stage keeps a point's
///    index, so a point carries its weight through every stage before and after this one
///    (RigBinding::weights);
///  - a procedural mask (sphere, box, gradient, curve: warps/mask.h), evaluated on the points
///    the stage receives (the output of the stages before it).
/// The weight never enters a stage's bind: changing it rebinds nothing.

#include <memory>
#include <string>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

/// A procedural mask w: R³ → [0, 1] with its exact gradient (warps/mask.h holds the kinds).
class Mask {
 public:
  virtual ~Mask() = default;
  /// The rig's `mask` name: "sphere", "box", "gradient", "curve".
  virtual std::string type() const = 0;
  /// weights[i] = w(in.row(i)) ∈ [0, 1] and, when `gradients` is not null, gradients[i] = ∇w
  /// there (1/model units). \pre weights (and gradients) have in.rows() entries.
  virtual void weights(ConstPointsView in, double* weights, Vec3* gradients) const = 0;
};

/// Where a stage's weight comes from.
enum class WeightSource {
  constant,         ///< `"weight": w`, the same w everywhere
  vertex_property,  ///< `{"vertex_property": NAME}`: a PLY vertex property of the input mesh
  file,             ///< `{"file": PATH}`: one number per vertex, whitespace separated
  mask,             ///< `{"mask": …}`: a procedural mask of the stage's input points
};

/// The rig field `weight` of a stage (a stage without one has w ≡ 1 and runs as before,
/// bit for bit).
struct StageWeight {
  WeightSource source = WeightSource::constant;
  double value = 1.0;  ///< constant: w ∈ [0, 1]
  /// vertex_property: the property's name; file: the path as written in the rig, relative to
  /// `directory` unless absolute.
  std::string name;
  std::string directory;             ///< file: the rig file's directory ("" = the working one)
  std::shared_ptr<const Mask> mask;  ///< mask: the mask (not null)

  /// True for weights that belong to the rest points (vertex_property, file).
  bool per_vertex() const {
    return source == WeightSource::vertex_property || source == WeightSource::file;
  }
  /// The path to open for a file source: `directory`/`name`, or `name` when it is absolute or
  /// there is no directory.
  std::string file_path() const;
};

/// Per-vertex weights of a rig's stages for one set of rest points. (A struct, not a bare
/// vector, so that `bind(rig, rest, weights)` never finds std::bind by argument lookup.)
struct VertexWeights {
  /// Entry s: one w ∈ [0, 1] per point for stage s when that stage's weight is per-vertex,
  /// empty otherwise (or missing past the last such stage).
  std::vector<std::vector<double>> stages;
};

/// The weighted displacement in place: out_i ← p_i + w_i (out_i − p_i), out_i unchanged where
/// w_i = 1 and p_i exactly where w_i = 0. \pre out holds D(p) for the rows of `in`.
void apply_weights(ConstPointsView in, const double* weights, PointsView out);

/// The weighted Jacobians in place: J_i ← I + w_i (J_i − I) + (D_i − p_i)·∇w_iᵀ (the gradient
/// term only when `gradients` is not null), J_i unchanged where w_i = 1 and ∇w_i = 0, I where
/// w_i = 0 and ∇w_i = 0. `deformed` holds D(p_i) (unweighted).
void apply_weight_jacobians(ConstPointsView in, ConstPointsView deformed, const double* weights,
                            const Vec3* gradients, Mat3* jacobians);

}  // namespace warpkit
