#pragma once
// `warpkit deform RIG IN.json OUT --mode control|exact|refit [--tessellate N] [--tolerance T]
// [--max-control-points N] [--stats]`:
// the surface-file path of the deform command (docs/representations.md).
#include <CLI/CLI.hpp>
#include <string>

#include "commands.h"
#include "warpkit/surfaces/deform_surface.h"

namespace warpkit::cli {

struct SurfaceDeformArgs {
  std::string mode;      ///< "control", "exact", "refit"; "": exact for a mesh OUT, refit for .json
  int tessellate = 16;   ///< quads per patch side (exact mode, and any mesh OUT)
  double tolerance = 0;  ///< refit, model units; 0: the library default (1e-4 of the diagonal)
  std::size_t max_control_points = SurfaceDeformOptions{}.max_control_points;  ///< refit cap
  CLI::Option* mode_option = nullptr;
  CLI::Option* tessellate_option = nullptr;
  CLI::Option* tolerance_option = nullptr;
  CLI::Option* max_control_points_option = nullptr;
};

/// Registers --mode, --tessellate, --tolerance and --max-control-points on the deform command.
void add_surface_deform_options(CLI::App& cmd, SurfaceDeformArgs& args);

/// \throw CLI::ValidationError (usage, exit 2) if a surface-only option was given.
void refuse_surface_options(const SurfaceDeformArgs& args);

/// Errors (InputError naming the rig file and deformers[i]) where a stage is undefined on the
/// points `mode` warps (control points, or the surface sampled on span_grid(…, intervals)),
/// warnings where it folds; `index` is the surface's place in `input` (surfaces[index]).
void check_surface_domain(const Rig& rig, const Surface& surface, std::size_t index,
                          SurfaceMode mode, int intervals, const std::string& rig_path,
                          const std::string& input, const GlobalOptions& global);

/// Reads the rig and the surfaces, checks the rig's domain, deforms every surface, writes OUT
/// (surfaces for .json, else the tessellation) atomically and prints --stats on stdout.
void deform_surface_file(const std::string& rig_path, const std::string& input,
                         const std::string& output, const SurfaceDeformArgs& args, bool stats,
                         const GlobalOptions& global);

}  // namespace warpkit::cli
