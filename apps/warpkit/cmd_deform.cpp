// `warpkit deform RIG IN OUT`: read the rig and the object, check the warp's domain on the
// object, deform, write OUT atomically (io/atomic_file.h) - nothing is written on any error.
// IN ending in .json is a surface file, deformed by deform_surfaces.cpp.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "interrupt.h"
#include "progress_printer.h"
#include "deform_surfaces.h"
#include "refine_options.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/binding_file.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/object_kind.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/weights.h"
#include "warpkit/mesh/domain_check.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

namespace {

struct DeformArgs {
  std::string rig, input, output;
  std::string binding;  ///< --binding: a file from `warpkit bind`, reused instead of binding
  bool stats = false;
  SurfaceDeformArgs surface;
};

/// `rig` with its per-vertex weights taken away (w ≡ 1 on those stages).
Rig full_strength(const Rig& rig) {
  Rig full = rig;
  for (std::size_t s = 0; s < full.size(); ++s)
    if (full.stage(s).weight && full.stage(s).weight->per_vertex()) full.set_weight(s, std::nullopt);
  return full;
}

}  // namespace

PointSetName vertices_of(const Mesh& mesh) { return {"vertices", "vertex", mesh.source_name}; }

void check_rig_domain(const std::vector<DomainFinding>& findings, const PointSetName& points,
                      const std::string& rig_path, const GlobalOptions& global) {
  for (const DomainFinding& f : findings) {
    if (f.invalid) throw InputError::at_path(rig_path, f.path(), describe(f, points));
    warn(global, rig_path + ": " + f.path() + ": " + describe(f, points));
  }
}

void check_rig_domain(const Rig& rig, const Mesh& mesh, const std::string& rig_path,
                      const GlobalOptions& global, RigBinding* binding) {
  check_rig_domain(binding ? check_domain(rig, *binding) : check_domain(rig, mesh),
                   vertices_of(mesh), rig_path, global);
}

void refuse_to_overwrite_inputs(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (std::filesystem::equivalent(output, in, ec))
      throw InputError::in_file(
          output, "is also an input (" + in +
                      "); warpkit never overwrites its inputs, write to another file");
  }
}

void add_deform_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<DeformArgs>();
  CLI::App* cmd =
      app.add_subcommand("deform", "Deform a mesh or surface file by a rig; formats by extension");
  cmd->add_option("RIG", args->rig, "Rig file (JSON, docs/rig-format.md)")->required();
  cmd->add_option("IN", args->input, "Input mesh (.obj .ply .stl .off) or surface file (.json)")
      ->required();
  cmd->add_option("OUT", args->output, "Output mesh (.obj .ply .stl .off) or, for surfaces, .json")
      ->required();
  cmd->add_flag(
      "--stats", args->stats,
      "Print the deviation from the exactly warped surface (surface files: and time; meshes: and "
      "vertices added by --refine)");
  add_surface_deform_options(*cmd, args->surface);
  auto refine = std::make_shared<RefineArgs>();
  add_refine_options(cmd, *refine);  // after --stats, which it shares
  // A stored binding is of the unrefined vertices: refinement would need another.
  cmd->add_option("--binding", args->binding,
                  "Reuse this binding (from `warpkit bind RIG IN BINDING`) instead of binding; "
                  "any mismatch with RIG or IN is an error")
      ->excludes(refine->absolute_option)
      ->excludes(refine->relative_option);
  cmd->callback([args, refine, &global]() {
    refuse_to_overwrite_inputs(args->output, {args->input, args->rig, args->binding});
    if (is_json_path(args->input)) {
      if (!args->binding.empty())
        throw CLI::ValidationError("--binding", "applies only to mesh files");
      refuse_refine_options(*refine);
      return deform_surface_file(args->rig, args->input, args->output, args->surface, args->stats,
                                 global);
    }
    refuse_surface_options(args->surface);
    const Rig rig = read_rig(args->rig);
    Mesh mesh = read_mesh(args->input);
    warn_if_empty(mesh, global);
    // One bind of the vertices serves the domain check, the positions and the normals; a
    // refined mesh is bound again (its new vertices need it).
    const auto vertices = [&] {
      return points_view(static_cast<const double*>(mesh.positions.data()), mesh.vertex_count());
    };
    ProgressPrinter printer(global);
    const RunOptions run = run_options(&printer);
    VertexWeights weights = read_vertex_weights(rig, mesh, args->rig);
    // A rig that binds nothing (global warps, lattices, weights) is deformed once in place: no
    // binding, so no copy of the positions (docs/performance.md, "Mesh I/O near memory speed").
    const bool once = args->binding.empty() && binds_nothing(rig);
    RigBinding binding;
    if (once) {
      check_rig_domain(check_domain(rig, vertices(), weights), vertices_of(mesh), args->rig, global);
    } else {
      binding = args->binding.empty()
                    ? bind(rig, vertices(), weights, run)
                    : reuse_binding(read_binding(args->binding), rig, vertices(), weights);
      check_rig_domain(rig, mesh, args->rig, global, &binding);
    }
    const std::size_t before = mesh.vertex_count();
    // Refinement keeps the vertices and appends new ones, their weights interpolated linearly;
    // it measures the rig with per-vertex weights at full strength (w ≡ 1 there: a point
    // between vertices has no weight of its own), which refines at least where the stage bends.
    refine_for_deform(mesh, full_strength(rig), *refine, global, &weights.stages);
    if (once) {
      deform_mesh_once(mesh, rig, std::move(weights), run);
    } else {
      if (mesh.vertex_count() != before) binding = bind(rig, vertices(), weights, run);
      deform_mesh(mesh, rig, binding, run);
      binding = RigBinding{};  // its memory (the rest points, a copy) serves the writer instead
    }
    printer.clear();
    write_mesh(mesh, args->output, run);
  });
}

}  // namespace warpkit::cli
