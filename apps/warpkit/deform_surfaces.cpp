// The surface-file path of `warpkit deform` (deform_surfaces.h, docs/representations.md).
#include "deform_surfaces.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_conversion.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/object_kind.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/weights.h"
#include "warpkit/io/surface_file.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/surfaces/deform_surface.h"

namespace warpkit::cli {

namespace {

SurfaceMode mode_of(const std::string& name) {
  if (name == "control") return SurfaceMode::control;
  if (name == "exact") return SurfaceMode::exact;
  return SurfaceMode::refit;
}

}  // namespace

void check_surface_domain(const Rig& rig, const Surface& surface, std::size_t index,
                          SurfaceMode mode, int intervals, const std::string& rig_path,
                          const std::string& input, const GlobalOptions& global) {
  PointMatrix points;
  if (mode == SurfaceMode::control) {
    points.resize(static_cast<Eigen::Index>(surface.points().size()), 3);
    for (std::size_t i = 0; i < surface.points().size(); ++i)
      points.row(static_cast<Eigen::Index>(i)) = surface.points()[i].transpose();
  } else {
    points = sample_grid(surface, intervals);
  }
  check_rig_domain(check_domain(rig, points_view(static_cast<const double*>(points.data()),
                                                 static_cast<std::size_t>(points.rows()))),
                   {mode == SurfaceMode::control ? "control points" : "surface samples", "",
                    input + " surfaces[" + std::to_string(index) + "]"},
                   rig_path, global);
}

void add_surface_deform_options(CLI::App& cmd, SurfaceDeformArgs& args) {
  args.mode_option =
      cmd.add_option(
             "--mode", args.mode,
             "Surface files: control (warp the control points), exact (tessellate and warp: a "
             "mesh), refit (fit a surface to the warped samples); default exact for a mesh "
             "OUT, refit for a .json OUT")
          ->check(CLI::IsMember({"control", "exact", "refit"}));
  args.tessellate_option =
      cmd.add_option("--tessellate", args.tessellate,
                     "Surface files: quads per patch side of a mesh OUT (default 16)")
          ->check(CLI::Range(1, 1024));
  args.tolerance_option = cmd.add_option("--tolerance", args.tolerance,
                                         "Surface files, refit: largest deviation from the exact "
                                         "warp, model units (default 1e-4 of the "
                                         "bounding-box diagonal)")
                              ->check(CLI::PositiveNumber);
  args.max_control_points_option = cmd.add_option("--max-control-points", args.max_control_points,
                                                  "Surface files, refit: never refine a surface "
                                                  "beyond this many control points (default 40000)")
                                       ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}));
}

void refuse_surface_options(const SurfaceDeformArgs& args) {
  for (const CLI::Option* o : {args.mode_option, args.tessellate_option, args.tolerance_option,
                               args.max_control_points_option})
    if (o && o->count() > 0)
      throw CLI::ValidationError(o->get_name(),
                                 "applies only to surface files (IN ending in .json)");
}

void deform_surface_file(const std::string& rig_path, const std::string& input,
                         const std::string& output, const SurfaceDeformArgs& args, bool stats,
                         const GlobalOptions& global) {
  const bool surface_out = is_json_path(output);
  const std::string mode_name = !args.mode.empty() ? args.mode : surface_out ? "refit" : "exact";
  const SurfaceMode mode = mode_of(mode_name);
  if (mode == SurfaceMode::exact && surface_out)
    throw CLI::ValidationError(
        "--mode",
        "exact makes a triangle mesh, not a surface: give a mesh OUT (.obj .ply .stl "
        ".off), or --mode control or refit for " +
            output);
  if (!surface_out) format_from_path(output);  // an unknown extension fails before any work
  for (const CLI::Option* o : {args.tolerance_option, args.max_control_points_option})
    if (o && o->count() > 0 && mode != SurfaceMode::refit)
      throw CLI::ValidationError(o->get_name(), "applies only to --mode refit");

  const Rig rig = read_rig(rig_path);
  refuse_vertex_weights(rig, rig_path, input + " (a surface file)");
  const std::vector<Surface> surfaces = read_surfaces(input);
  SurfaceDeformOptions options;
  options.mode = mode;
  options.tessellation = args.tessellate;
  options.tolerance = args.tolerance;
  options.max_control_points = args.max_control_points;
  options.measure_deviation = stats;
  const int intervals = std::max(options.deviation_samples, 2 * options.tessellation);
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    check_surface_domain(rig, surfaces[i], i, mode, intervals, rig_path, input, global);

  std::vector<Surface> deformed;
  TriangleMesh mesh;
  SurfaceDeformStats total;
  std::size_t input_points = 0, samples = 0;
  double tessellation_seconds = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    SurfaceDeformResult r = deform_surface(surfaces[i], rig, options);
    const SurfaceDeformStats& s = r.stats;
    if (!s.tolerance_met) {
      char numbers[96];
      std::snprintf(numbers, sizeof numbers, "deviation %.3g above the tolerance %.3g",
                    s.fit_deviation, s.tolerance);
      warn(global, "refit of " + input + " surfaces[" + std::to_string(i) + "] stopped at " +
                       std::to_string(s.control_points) + " control points (the cap) with " +
                       numbers);
    }
    total.seconds += s.seconds;
    total.deviation_seconds += s.deviation_seconds;
    total.max_deviation = std::max(total.max_deviation, s.max_deviation);
    total.diagonal = std::max(total.diagonal, s.diagonal);
    total.control_points += s.control_points;
    total.refinements = std::max(total.refinements, s.refinements);
    total.tolerance = std::max(total.tolerance, s.tolerance);
    total.tolerance_met = total.tolerance_met && s.tolerance_met;
    input_points += surfaces[i].points().size();
    samples += s.grid_u * s.grid_v;
    if (r.surface) {
      if (!surface_out) {
        const auto start = std::chrono::steady_clock::now();
        append(mesh, tessellate(*r.surface, options.tessellation));
        tessellation_seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
      deformed.push_back(std::move(*r.surface));
    } else {
      append(mesh, r.mesh);
    }
  }

  if (surface_out) {
    write_surfaces(deformed, output);
  } else {
    drop_unsupported_attributes(mesh, format_from_path(output));
    write_mesh(mesh_from_triangles(mesh), output);
  }
  if (!stats) return;
  std::printf("mode: %s\n", mode_name.c_str());
  std::printf("surfaces: %zu\n", surfaces.size());
  if (mode != SurfaceMode::exact) {
    std::printf("control points: %zu -> %zu", input_points, total.control_points);
    if (mode == SurfaceMode::refit) std::printf(" (%d knot refinements)", total.refinements);
    std::printf("\n");
  }
  if (!surface_out)
    std::printf("vertices: %zu, triangles: %zu\n", mesh.vertex_count(), mesh.triangles.size());
  std::printf("time: %.3g s (deviation measured in %.3g s", total.seconds, total.deviation_seconds);
  if (mode != SurfaceMode::exact && !surface_out)
    std::printf(", tessellated in %.3g s", tessellation_seconds);
  std::printf(")\n");
  const double diagonal = total.diagonal > 0 ? total.diagonal : 1.0;
  std::printf("max deviation: %.3g (%.3g of the diagonal) from D(S(u,v)) at %zu (u,v) samples\n",
              total.max_deviation, total.max_deviation / diagonal, samples);
  if (mode == SurfaceMode::refit)
    std::printf("tolerance: %.3g, %s\n", total.tolerance,
                total.tolerance_met ? "met" : "not met (control-point cap)");
}

}  // namespace warpkit::cli
