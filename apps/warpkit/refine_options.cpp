// --refine / --refine-rel / --stats of `warpkit deform` (refine_options.h, docs/refinement.md).
#include "refine_options.h"

#include "interrupt.h"

#include <cmath>
#include <iostream>

#include "core/number_text.h"
#include "warpkit/core/errors.h"
#include "warpkit/mesh/refine.h"

namespace warpkit::cli {
namespace {

/// A usage error unless the text is a number > 0 and finite.
CLI::Validator positive_finite(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        double v = 0.0;
        if (!parse_number(text, v) || !(v > 0.0) || !std::isfinite(v))
          return what + " must be a number > 0, got \"" + text + "\"";
        return std::string();
      },
      "> 0");
}

}  // namespace

void add_refine_options(CLI::App* cmd, RefineArgs& args) {
  args.absolute_option =
      cmd->add_option("--refine", args.tolerance,
                      "Refine the input first so the output stays within TOL (model units) "
                      "of the exactly warped surface (docs/refinement.md)")
          ->type_name("TOL")
          ->check(positive_finite("--refine TOL"));
  args.relative_option = cmd->add_option("--refine-rel", args.relative,
                                         "As --refine, TOL = T x the input's bounding-box diagonal")
                             ->type_name("T")
                             ->check(positive_finite("--refine-rel T"))
                             ->excludes(args.absolute_option);
  args.stats_option = cmd->get_option_no_throw("--stats");
  if (!args.stats_option)
    args.stats_option = cmd->add_flag(
        "--stats", "Print added vertices and the largest measured deviation on stdout");
}

void refuse_refine_options(const RefineArgs& args) {
  for (CLI::Option* option : {args.absolute_option, args.relative_option})
    if (option && option->count() > 0)
      throw CLI::ValidationError(option->get_name(),
                                 "applies only to mesh files (surface files: --tessellate N)");
}

void refine_for_deform(Mesh& mesh, const Warp& warp, const RefineArgs& args,
                       const GlobalOptions& global,
                       std::vector<std::vector<double>>* vertex_values) {
  const bool absolute = args.absolute_option && args.absolute_option->count() > 0;
  const bool relative = args.relative_option && args.relative_option->count() > 0;
  const bool stats = args.stats_option && args.stats_option->count() > 0;
  if (!absolute && !relative) {
    if (stats) {
      const RefineStats s = measure_deviation(mesh, warp);
      std::cout << "added vertices: 0\nmax deviation: " << number_text(s.max_deviation)
                << " (edges " << number_text(s.max_edge_deviation) << ", triangle centroids "
                << number_text(s.max_centroid_deviation) << ")\n";
    }
    return;
  }
  RefineOptions options;
  if (relative)
    options.relative_tolerance = args.relative;
  else
    options.tolerance = args.tolerance;
  options.run = run_options();
  options.vertex_values = vertex_values;
  RefineStats s;
  try {
    s = refine_for_warp(mesh, warp, options);
  } catch (const InputError&) {  // refine_for_warp's only InputError: a zero-size bounding box
    throw InputError::in_file(
        mesh.source_name,
        "--refine-rel needs a mesh with a bounding box of non-zero size; use --refine TOL");
  }
  if (stats) {
    std::cout << "tolerance: " << number_text(s.tolerance) << "\nadded vertices: " << s.added_vertices
              << "\nsplit edges: " << s.split_edges << "\nrefined faces: " << s.triangulated_faces
              << " (faces " << s.faces_before << " -> " << s.faces_after
              << ")\nmax deviation: " << number_text(s.max_deviation) << " (edges "
              << number_text(s.max_edge_deviation) << ", triangle centroids "
              << number_text(s.max_centroid_deviation) << ")\n";
  }
  if (s.depth_limited)
    warn(global, mesh.source_name + ": refinement stopped at its depth limit; max deviation " +
                     number_text(s.max_deviation) + " > tolerance " + number_text(s.tolerance));
  if (!global.quiet)
    std::cerr << "warpkit: refine " << mesh.source_name << ": " << s.added_vertices
              << " vertices added, max deviation " << number_text(s.max_deviation) << " (tolerance "
              << number_text(s.tolerance) << ")\n";
}

}  // namespace warpkit::cli
