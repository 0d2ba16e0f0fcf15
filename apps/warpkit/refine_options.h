#pragma once
// `--refine TOL`, `--refine-rel T` and `--stats` of `warpkit deform` (docs/refinement.md): the
// option wiring and the report, kept apart from cmd_deform.cpp.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

struct RefineArgs {
  double tolerance = 0.0;  ///< --refine, model units
  double relative = 0.0;   ///< --refine-rel, fraction of the input's bounding-box diagonal
  CLI::Option* absolute_option = nullptr;
  CLI::Option* relative_option = nullptr;
  CLI::Option* stats_option = nullptr;  ///< --stats (shared with other uses of the flag)
};

/// Adds --refine, --refine-rel (mutually exclusive, each > 0 and finite: a usage error otherwise)
/// and --stats (unless the command already has it) to `cmd`.
void add_refine_options(CLI::App* cmd, RefineArgs& args);

/// \throw CLI::ValidationError (a usage error) if --refine or --refine-rel was given: for
///        surface files, which are tessellated by --tessellate instead.
void refuse_refine_options(const RefineArgs& args);

/// Before deforming: refines `mesh` for `warp` when --refine or --refine-rel was given (one line
/// on stderr unless --quiet, a warning when the depth limit stopped it) and prints the stats on
/// stdout with --stats (the deviation of the unrefined mesh without --refine).
/// `vertex_values` (per-vertex weights, RefineOptions::vertex_values) are interpolated at the
/// vertices refinement adds.
/// \throw InputError for --refine-rel on a mesh with a zero bounding box; Error as refine_for_warp.
void refine_for_deform(Mesh& mesh, const Warp& warp, const RefineArgs& args,
                       const GlobalOptions& global,
                       std::vector<std::vector<double>>* vertex_values = nullptr);

}  // namespace warpkit::cli
