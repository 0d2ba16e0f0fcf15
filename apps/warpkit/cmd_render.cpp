// `warpkit render RIG IN OUT.png [--size WxH] [--view V] [--wire-frame] [--no-rig] [--compare]
// [--influence] [--frames] [--resolution N] [--weights STAGE]`: a headless picture of IN deformed by RIG, the rig drawn over
// it (docs/rendering.md). OUT is written atomically; nothing is written on any error.
#if WARPKIT_HAS_RENDER
#include <memory>
#include <stdexcept>

#include "commands.h"
#include "picture.h"
#include "warpkit/io/rig.h"

namespace warpkit::cli {

namespace {

struct RenderArgs {
  std::string rig, input, output;
  std::string size = "640x480";
  std::string view = "iso";
  bool wire_frame = false, no_rig = false, compare = false, influence = false;
  bool frames = false;  // issue 10: frame ticks along wires and paths
  int resolution = 96;
  std::string weights;  ///< --weights STAGE: a stage name or index
};

void run_render(const RenderArgs& args, const GlobalOptions& global) {
  refuse_to_overwrite_inputs(args.output, {args.input, args.rig});
  PictureOptions options;
  render::parse_size(args.size, options.render);
  render::parse_view(args.view, options.render);
  options.render.wire_frame = args.wire_frame;
  options.compare = args.compare;
  options.overlay.reference = options.overlay.deformed = !args.no_rig;
  options.overlay.influence = args.influence && !args.no_rig;
  options.overlay.frames = args.frames && !args.no_rig;
  render::check_renderer();  // fail before reading and deforming a big object
  const Rig rig = read_rig(args.rig);
  ProgressPrinter progress(global);
  PictureObject object = load_picture_object(rig, args.rig, args.input, args.resolution,
                                             args.compare, global, progress, args.weights);
  write_picture(std::move(object), rig, options, args.output, progress);
}

}  // namespace

void add_render_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render",
                                     "Render IN deformed by RIG to a PNG, the rig drawn over it "
                                     "(reference grey, deformed orange)");
  cmd->add_option("RIG", args->rig, "Rig file (JSON, docs/rig-format.md)")->required();
  cmd->add_option("IN", args->input,
                  "Input: mesh (.obj .ply .stl .off), surface file or implicit scene (.json)")
      ->required();
  cmd->add_option("OUT", args->output, "Output picture (.png)")->required();
  cmd->add_option("--size", args->size, "Picture size WxH in pixels (--compare: each half)")
      ->capture_default_str()
      ->check(size_check());
  cmd->add_option("--view", args->view,
                  "Camera direction: iso, front, side, top or AZ,EL in degrees")
      ->capture_default_str()
      ->check(view_check());
  cmd->add_flag("--wire-frame", args->wire_frame, "Draw the mesh edges");
  cmd->add_flag("--no-rig", args->no_rig, "Draw the object only");
  cmd->add_flag("--compare", args->compare, "Undeformed (left) and deformed (right) side by side");
  cmd->add_flag("--influence", args->influence,
                "Draw each radius of influence as a faint tube or sphere");
  cmd->add_option("--weights", args->weights,
                  "Colour the mesh by stage STAGE's weight (name or index): blue 0, grey 0.5, "
                  "red 1");
  cmd->add_flag("--frames", args->frames,
                "Draw the frames along wires and paths as short N and B ticks");
  cmd->add_option("--resolution", args->resolution,
                  "Implicit scenes: grid cells along the longest side")
      ->capture_default_str()
      ->check(CLI::Range(2, 512));
  cmd->callback([args, &global] { run_render(*args, global); });
}

}  // namespace warpkit::cli
#endif  // WARPKIT_HAS_RENDER
