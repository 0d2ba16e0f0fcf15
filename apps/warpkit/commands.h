#pragma once
// The subcommands of `warpkit`. Each add_*_command registers one subcommand whose callback does
// the work by calling library functions; errors are thrown and mapped to exit codes by main.cpp:
//   warpkit::InputError, warpkit::Error, std::exception -> one line on stderr, exit 1
//   CLI11 usage errors                                  -> usage message, exit 2

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "warpkit/core/types.h"
#include "warpkit/mesh/domain_check.h"

namespace warpkit {
class Rig;
struct Mesh;
struct RigBinding;
}  // namespace warpkit

namespace warpkit::cli {

/// Options every subcommand shares.
struct GlobalOptions {
  bool quiet = false;  ///< no progress or warnings on stderr
};

void add_deform_command(CLI::App& app, const GlobalOptions& global);
void add_info_command(CLI::App& app, const GlobalOptions& global);
/// `warpkit animate RIG IN OUT --frames START:END[:STEP]` (cmd_animate.cpp): docs/animation.md.
void add_animate_command(CLI::App& app, const GlobalOptions& global);
/// `warpkit bind RIG IN BINDING.wkb` (cmd_bind.cpp): a binding on disk, docs/binding-format.md.
void add_bind_command(CLI::App& app, const GlobalOptions& global);
/// `warpkit polygonize RIG SCENE OUT` (cmd_polygonize.cpp): implicit surfaces, docs/implicit.md.
void add_polygonize_command(CLI::App& app, const GlobalOptions& global);
void add_bench_command(CLI::App& app, const GlobalOptions& global);
/// `warpkit rig check RIG`, `warpkit rig format RIG [OUT]` (cmd_rig.cpp): docs/rig-format.md.
void add_rig_command(CLI::App& app, const GlobalOptions& global);
/// `warpkit render RIG IN OUT.png` (cmd_render.cpp): a picture of the deformed object and its
/// rig, docs/rendering.md. Registered only when built with the renderer.
void add_render_command(CLI::App& app, const GlobalOptions& global);
/// `warpkit demo [DIR]` (cmd_demo.cpp): the built-in demo pictures, meshes and rigs (make run).
void add_demo_command(CLI::App& app, const GlobalOptions& global);

/// What every command does with a rig's domain check (cmd_deform.cpp, mesh/domain_check.h):
/// InputError naming the rig file and `deformers[i]` at the first stage undefined on the points,
/// a warning line for each stage before it that folds them.
void check_rig_domain(const std::vector<DomainFinding>& findings, const PointSetName& points,
                      const std::string& rig_path, const GlobalOptions& global);
/// How messages name a mesh's vertices: "vertices of <file> (first: vertex K)".
PointSetName vertices_of(const Mesh& mesh);
/// check_rig_domain on a mesh's vertices (through `binding`, bind(rig, vertices), if given).
void check_rig_domain(const Rig& rig, const Mesh& mesh, const std::string& rig_path,
                      const GlobalOptions& global, RigBinding* binding = nullptr);

/// \throw InputError if `output` names the same file as one of `inputs` (also via links).
void refuse_to_overwrite_inputs(const std::string& output, const std::vector<std::string>& inputs);

/// Prints a warning line on stderr unless --quiet.
void warn(const GlobalOptions& global, const std::string& message);
/// Warns `FILE: the mesh has no vertices` for a mesh without vertices (docs/errors.md).
void warn_if_empty(const Mesh& mesh, const GlobalOptions& global);

}  // namespace warpkit::cli
