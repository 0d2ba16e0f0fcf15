// `warpkit bind RIG IN BINDING.wkb` (docs/binding-format.md): binds every bound stage of the rig
// on the mesh IN and writes the binding atomically, for `warpkit deform|animate --binding`.
// A rig with tracks (docs/animation.md) is bound as it is at --time (default 0).
#include "commands.h"
#include "interrupt.h"
#include "progress_printer.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/binding_file.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/object_kind.h"
#include "warpkit/io/weights.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

namespace {

struct BindArgs {
  std::string rig, input, output;
  double time = 0;
};

}  // namespace

void add_bind_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<BindArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bind", "Bind a rig to a mesh once and write the binding, for deform/animate --binding");
  cmd->add_option("RIG", args->rig, "Rig file (JSON, docs/rig-format.md; tracks allowed)")
      ->required();
  cmd->add_option("IN", args->input, "Input mesh (.obj .ply .stl .off .gltf .glb)")->required();
  cmd->add_option("BINDING", args->output, "Binding file to write (docs/binding-format.md)")
      ->required();
  cmd->add_option("--time", args->time, "Seconds: a rig with tracks is bound as it is then")
      ->check(CLI::Range(-1e300, 1e300));
  cmd->callback([args, &global]() {
    refuse_to_overwrite_inputs(args->output, {args->input, args->rig});
    if (is_json_path(args->input))
      throw InputError::in_file(args->input,
                                "bindings on disk are for meshes (a surface file is bound by "
                                "`warpkit deform` itself)");
    const Rig rig = read_animated_rig(args->rig).at(args->time);
    const Mesh mesh = read_mesh(args->input);
    warn_if_empty(mesh, global);
    ProgressPrinter printer(global);
    const RunOptions run = run_options(&printer);
    const RigBinding binding = bind(
        rig, points_view(static_cast<const double*>(mesh.positions.data()), mesh.vertex_count()),
        read_vertex_weights(rig, mesh, args->rig), run);
    printer.clear();
    write_binding(rig, binding, args->output, run);
  });
}

}  // namespace warpkit::cli
