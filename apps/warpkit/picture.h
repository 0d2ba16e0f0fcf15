#pragma once
// What `warpkit render` and `warpkit demo` share: turning a rig and an input (a mesh file or an
// implicit scene) into the undeformed and deformed triangle meshes, and writing the picture.
// Only built with the renderer (WARPKIT_HAS_RENDER).

#include <CLI/CLI.hpp>
#include <string>

#include "progress_printer.h"
#include "warpkit/core/rig.h"
#include "warpkit/mesh/triangle_mesh.h"
#include "warpkit/render/rig_overlay.h"

namespace warpkit::cli {

/// CLI11 checks of --size (WxH) and --view (iso|front|side|top|AZ,EL) by render.h's parsers,
/// so a bad value is a usage error (exit 2) naming the accepted forms.
CLI::Validator size_check();
CLI::Validator view_check();

/// The object before and after the rig.
struct PictureObject {
  TriangleMesh undeformed;  ///< left empty unless asked for (--compare)
  TriangleMesh deformed;
  /// --weights STAGE: that stage's w per vertex of `undeformed` / `deformed` (else empty).
  std::vector<double> undeformed_weights = {}, deformed_weights = {};
};

/// Reads `input`: a mesh (.obj .ply .stl .off), deformed by `rig` as `warpkit deform` does
/// (domain errors and fold warnings included); an implicit scene (.json whose top-level object
/// has "field"), polygonised in field mode at `resolution` cells along its longest side; or a
/// parametric-surface file (any other .json), tessellated and exactly warped.
/// With `weights_stage` (a stage name or index, `--weights`), the weights of that stage at each
/// vertex (stage_weights in core/rig.h), for a heat map; meshes only.
/// \throw InputError / Error as read_mesh, parse_scene, parse_surfaces, polygonize; InputError
/// for per-vertex weights on a scene or surface file, --weights on one, or an unknown stage.
PictureObject load_picture_object(const Rig& rig, const std::string& rig_path,
                                  const std::string& input, int resolution, bool with_undeformed,
                                  const GlobalOptions& global, ProgressPrinter& progress,
                                  const std::string& weights_stage = {});

struct PictureOptions {
  render::RenderOptions render;
  render::RigOverlayOptions overlay;
  bool compare = false;  ///< undeformed left, deformed right
};

/// Renders the picture and writes it to `path` as PNG, atomically (nothing written on error);
/// with weights, the mesh coloured by render::heat_colour instead of its clay colour.
void write_picture(PictureObject object, const Rig& rig, const PictureOptions& options,
                   const std::string& path, ProgressPrinter& progress);

}  // namespace warpkit::cli
