// `warpkit polygonize RIG SCENE OUT [--resolution N | --cell H] [--bounds ...] [--mode field|mesh]
// [--dense] [--threads N] [--stats]`: triangle mesh of a warped implicit surface (docs/implicit.md).
#include <omp.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "interrupt.h"
#include "progress_printer.h"
#include "warpkit/core/rig.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/weights.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

namespace {

struct PolygonizeArgs {
  std::string rig, scene, out;
  int resolution = 0;          // 0: the library default
  double cell = 0.0;           // 0: use resolution
  std::vector<double> bounds;  // xmin,ymin,zmin,xmax,ymax,zmax or empty
  std::string mode = "field";
  bool stats = false;
  bool dense = false;
  int threads = 0;  // 0: OpenMP's default (all cores)
};

void print_stats(const std::string& mode, const implicit::PolygonizeResult& r) {
  const implicit::PolygonizeStats& s = r.stats;
  std::printf("mode: %s\n", mode.c_str());
  std::printf("grid: %d x %d x %d cells of %.6g\n", s.cells[0], s.cells[1], s.cells[2], s.cell);
  std::printf("vertices: %zu, triangles: %zu\n", r.mesh.vertex_count(), r.mesh.triangles.size());
  std::printf("time: %.3f s (deviation measured in %.3f s)\n", s.seconds, s.deviation_seconds);
  const double cell = s.cell > 0 ? s.cell : 1.0;
  std::printf("max vertex deviation: %.3g (%.3g cells)\n", s.max_deviation, s.max_deviation / cell);
  std::printf("max face-centroid deviation: %.3g (%.3g cells)\n", s.max_centroid_deviation,
              s.max_centroid_deviation / cell);
  std::printf("evaluation: %s, %zu of %lld grid samples (%zu blocks tested)\n", s.sparse ? "sparse" : "dense",
              s.evaluated_samples,
              static_cast<long long>(s.cells[0] + 1) * (s.cells[1] + 1) * (s.cells[2] + 1), s.tested_blocks);
  std::printf("samples without preimage: %zu\n", s.no_preimage);
  std::printf("unconverged vertices: %zu\n", s.unconverged);
  std::printf("boundary edges: %zu\n", s.boundary_edges);
}

void run_polygonize(const PolygonizeArgs& args, const GlobalOptions& global) {
  implicit::PolygonizeOptions options;
  if (args.resolution > 0) options.resolution = args.resolution;
  options.cell = args.cell;
  if (!args.bounds.empty()) {
    const Vec3 lo(args.bounds[0], args.bounds[1], args.bounds[2]);
    const Vec3 hi(args.bounds[3], args.bounds[4], args.bounds[5]);
    if (!(lo.array() < hi.array()).all())
      throw CLI::ValidationError("--bounds", "every minimum must be below its maximum");
    options.bounds = implicit::Bounds{lo, hi};
  }
  // The mode string is mapped once, here.
  options.mode = args.mode == "mesh" ? implicit::PolygonizeMode::mesh : implicit::PolygonizeMode::field;
  options.dense = args.dense;
  options.measure_deviation = args.stats;  // printed only with --stats
  if (args.threads > 0) omp_set_num_threads(args.threads);

  const auto rig = std::make_shared<const Rig>(read_rig(args.rig));
  refuse_vertex_weights(*rig, args.rig, args.scene + " (an implicit scene)");
  const Scene scene = read_scene(args.scene);
  ProgressPrinter printer(global);
  options.run = run_options(&printer);
  const implicit::PolygonizeResult result = implicit::polygonize(scene.field, rig, options);
  printer.clear();

  if (result.stats.no_preimage > 0)
    warn(global, std::to_string(result.stats.no_preimage) +
                     " grid samples have no preimage under the rig; no surface was made next to them");
  if (result.stats.unconverged > 0)
    warn(global, std::to_string(result.stats.unconverged) + " vertices did not converge onto the surface");
  if (result.stats.boundary_edges > 0)
    warn(global, "the mesh is open (" + std::to_string(result.stats.boundary_edges) +
                     " boundary edges): the surface leaves the bounds or lost its preimage");
  if (result.mesh.triangles.empty()) warn(global, "the surface is empty: nothing inside the bounds");

  write_mesh(mesh_from_triangles(result.mesh), args.out, options.run);
  if (args.stats) print_stats(args.mode, result);
}

}  // namespace

void add_polygonize_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<PolygonizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "polygonize", "Triangle mesh of an implicit scene deformed by a rig (exact warp f(D^-1(x)) = 0 by default)");
  cmd->add_option("RIG", args->rig, "Rig file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("SCENE", args->scene, "Implicit scene file (JSON, docs/implicit.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("OUT", args->out, "Output mesh file")->required();
  CLI::Option* resolution =
      cmd->add_option("--resolution", args->resolution, "Grid cells along the longest side of the bounds (default 64)")
          ->check(CLI::PositiveNumber);
  CLI::Option* cell = cmd->add_option("--cell", args->cell, "Grid cell edge length, model units")->check(CLI::PositiveNumber);
  resolution->excludes(cell);
  cmd->add_option("--bounds", args->bounds,
                  "xmin,ymin,zmin,xmax,ymax,zmax of the grid (deformed space in field mode, rest space in mesh "
                  "mode); default: the scene's bounds, warped forward and padded")
      ->delimiter(',')
      ->expected(6);
  cmd->add_option("--mode", args->mode, "field: polygonise the warped field (exact); mesh: polygonise, then warp")
      ->check(CLI::IsMember({"field", "mesh"}));
  cmd->add_flag("--stats", args->stats, "Print time and the deviation from the exactly warped surface");
  cmd->add_flag("--dense", args->dense,
                "Evaluate every grid sample (default: skip the blocks the field's Lipschitz bound rules out; the "
                "same mesh)");
  cmd->add_option("--threads", args->threads, "Threads (0 = all cores)")->check(CLI::Range(0, 1024));
  cmd->callback([args, &global] { run_polygonize(*args, global); });
}

}  // namespace warpkit::cli
