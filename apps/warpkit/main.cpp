// warpkit command line: a thin layer over the library; see commands.h for the exit-code contract.
#include <iostream>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "commands.h"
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

namespace {
/// Keeps freed memory in the process (docs/performance.md, "Allocation in the frame loop"):
/// glibc hands a freed buffer of megabytes back to the kernel when its heuristics say so, and
/// the next frame's, repeat's or file's buffer of the same size then faults every page in
/// again — on these VMs several microseconds a page, more than the warp itself. A command
/// runs once and exits, so holding on to its peak is what it wants. Process policy of the CLI,
/// not of the library: Python, Blender and the browser keep their own allocators' settings.
void keep_freed_memory() {
#if defined(__GLIBC__)
  constexpr int kThreshold = 256 << 20;   // 256 MiB: larger buffers still come from mmap
  mallopt(M_MMAP_THRESHOLD, kThreshold);  // (fixes it, so glibc no longer adapts it)
  mallopt(M_TRIM_THRESHOLD, kThreshold);
#endif
}
}  // namespace

int main(int argc, char** argv) {
  using namespace warpkit::cli;
  keep_freed_memory();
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
