// warpkit command line: a thin layer over the library; see commands.h for the exit-code contract.
#include <iostream>

#include "commands.h"
#include "core/memory_advice.h"
#include "interrupt.h"
#include "warpkit/core/errors.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {
void warn(const GlobalOptions& global, const std::string& message) {
  if (!global.quiet) std::cerr << "warpkit: warning: " << message << "\n";
}
void warn_if_empty(const Mesh& mesh, const GlobalOptions& global) {
  if (mesh.vertex_count() == 0) warn(global, mesh.source_name + ": the mesh has no vertices");
}
}  // namespace warpkit::cli

// Mesa's OSMesa keeps allocations for the life of the process (docs/rendering.md); under
// AddressSanitizer, LeakSanitizer would report them at exit. Harmless without ASan.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

int main(int argc, char** argv) {
  using namespace warpkit::cli;
  warpkit::memory::keep_freed_memory();  // process policy of the CLI (core/memory_advice.h)
  CLI::App app{"warpkit: space warps (Barr, Wires, point and surface warps) for polygon meshes, "
               "parametric and implicit surfaces"};
  app.set_version_flag("--version", std::string("warpkit ") + WARPKIT_VERSION);
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "No progress indicator or warnings on stderr");
  add_deform_command(app, global);
  add_info_command(app, global);
  add_animate_command(app, global);
  add_bind_command(app, global);
  add_polygonize_command(app, global);
  add_bench_command(app, global);
  add_rig_command(app, global);
#if WARPKIT_HAS_RENDER
  add_render_command(app, global);
  add_demo_command(app, global);
#endif
  install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const warpkit::Cancelled&) {
    std::cerr << "warpkit: interrupted\n";
    return 130;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
