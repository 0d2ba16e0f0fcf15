#pragma once
/// \file rig_overlay.h
/// Drawing a rig over the object it deforms: the reference (bind-time) curves, points and
/// surfaces of every local deformer in thin grey, their deformed copies in orange, and, on
/// request, the radius of influence as a faint tube (curves) or sphere (points) around the
/// reference; a lattice as its cage of lines between its points, undeformed grey and deformed
/// orange. Global warps (twist, taper, bend, shear) have nothing to draw. See
/// docs/rendering.md ("Rigs").

#include "warpkit/core/progress.h"
#include "warpkit/core/rig.h"
#include "warpkit/curves/curve.h"
#include "warpkit/render/render.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit::render {

struct RigOverlayOptions {
  bool reference = true;  ///< draw the reference curves, points and surface lines (grey)
  bool deformed = true;   ///< draw the deformed ones (orange)
  bool influence =
      false;  ///< faint tubes / spheres of each radius of influence around the reference
  /// `--frames` (issue 10): the frames along wires (R's grey, their image on W orange) and paths
  /// (orange) as short ticks: N 6% of the curve's length, B half that.
  bool frames = false;
  int samples_per_span = 32;  ///< polyline points per curved Bézier span, ≥ 2 (straight spans: 2)
  int surface_lines = 3;  ///< iso-parameter lines per patch and direction between its edges, ≥ 0
};

/// `samples_per_span` points per Bézier span of `curve` (2 for degree-1 spans), spans joined
/// without repeating their shared end, from begin() to end() (a closed curve ends where it
/// begins). Returns N×3 model coordinates. \pre samples_per_span ≥ 2.
PointMatrix sample_curve(const Curve& curve, int samples_per_span);

/// Polylines along the edges of every patch of `surface` and `lines` iso-parameter lines
/// inside it in each direction, each sampled at `samples` points (≥ 2).
std::vector<PointMatrix> sample_surface_lines(const Surface& surface, int lines, int samples);

/// Appends the overlay of every enabled stage of `rig` (its handles from the deformer registry,
/// io/deformer_registry.h add_controls, nested rigs included) to `scene`: influence regions,
/// reference curves and points, then deformed ones, so the deformed rig is drawn on top. \throw
/// std::invalid_argument when samples_per_span < 2 or surface_lines < 0.
void add_rig_overlay(const Rig& rig, const RigOverlayOptions& options, Scene& scene);

/// The picture `warpkit render` makes: `deformed` (the object after the rig) with the rig drawn
/// over it (no overlay when options has neither reference nor deformed nor influence).
/// \throw as render() and add_rig_overlay().
Image render_rig(TriangleMesh deformed, const Rig& rig, const RigOverlayOptions& overlay,
                 const RenderOptions& options, const Progress& progress = {});

/// `warpkit render --compare`: `undeformed` with the reference rig on the left, `deformed` with
/// the overlay of `overlay` on the right, one camera for both; (2·width) × height pixels.
/// \throw as render_compare() and add_rig_overlay().
Image render_rig_compare(TriangleMesh undeformed, TriangleMesh deformed, const Rig& rig,
                         const RigOverlayOptions& overlay, const RenderOptions& options,
                         const Progress& progress = {});

}  // namespace warpkit::render
