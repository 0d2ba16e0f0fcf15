#pragma once
/// \file deformer_registry.h
/// The deformer types a rig file may name, each registered once (src/io/deformer_registry.cpp,
/// one line per type) with its parser, its canonical writer and what it draws: the rig reader,
/// the rig writer, `warpkit rig check`, the renderer's overlay and the editor all look types
/// up here, so adding a deformer touches its own files and that one line
/// (docs/architecture.md, "How to add a deformer").

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "warpkit/core/warp.h"
#include "warpkit/curves/curve.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit {

/// What a registered deformer type is.
struct DeformerTypeInfo {
  std::string name;            ///< the rig's `type`: "twist", "wires", …
  bool bound = false;          ///< binds once, deforms many (a BoundDeformer)
  bool exact_inverse = false;  ///< closed-form inverse; otherwise Newton (invert_numerically)
  std::string acts_on;         ///< one line for `warpkit rig check`: what the stage acts on
};

/// The handles of a deformer, for drawing (render/rig_overlay.h, the editor): reference curves,
/// points and surfaces with their deformed copies and radii of influence, and lattice cages.
struct DeformerControls {
  struct CurvePair {
    Curve reference, deformed;
    double radius = 0;  ///< model units
  };
  struct PointSet {
    std::vector<Vec3> reference, deformed;
    std::vector<double> radius;  ///< one, or one per point
  };
  struct SurfacePair {
    Surface reference, deformed;
    double radius = 0;
  };
  struct LatticeCage {
    std::array<int, 3> divisions{};         ///< l, m, n points per axis
    std::vector<Vec3> reference, deformed;  ///< l·m·n points each, i fastest
  };
  /// Frames along a curve (issue 10: `warpkit render --frames`): points with unit N and B,
  /// drawn as short ticks, grey on a reference curve, orange on a deformed one.
  struct FrameTicks {
    std::vector<Vec3> points, normals, binormals;
    bool deformed = false;
  };
  std::vector<CurvePair> curves;
  std::vector<PointSet> points;
  std::vector<SurfacePair> surfaces;
  std::vector<LatticeCage> lattices;
  std::vector<FrameTicks> frames;
};

/// Every registered type, in registration order.
const std::vector<DeformerTypeInfo>& deformer_types();

/// The registered type named `name`, or nullptr.
const DeformerTypeInfo* find_deformer_type(std::string_view name);

/// "twist, taper, bend, shear, lattice, wires, points, surface or path": the registered
/// names for messages.
std::string deformer_type_list();

/// The handles of `warp` (of a registered type, or a Rig: its enabled stages, nested rigs
/// included), appended to `controls`. Types with nothing to draw (the global warps) add none.
void add_controls(const Warp& warp, DeformerControls& controls);

}  // namespace warpkit
