// `warpkit bench RIG IN [--repeat N] [--threads N] [--float32] [--simd TARGET]`: times bind and
// deform of the rig on the mesh's vertices (no file I/O timed; bind a fresh binding each repeat,
// deform a re-deform through one binding: warps/timing.h) and prints one JSON object on stdout:
//   {"vertices": V, "repeat": N, "bind_ms": median, "deform_ms": median, "median_ms": median of bind+deform}
// --float32 times the rig's float32 apply on the vertices rounded to float (time_apply_float32)
// and adds "precision": "float32" and "simd": the instruction set used, after "repeat".
// --simd selects the global warps' instruction set (warps/simd.h; "scalar" for the per-point
// loops), for same-run ratios.
#include <iostream>
#include <nlohmann/json.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "commands.h"
#include "interrupt.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/warps/simd.h"
#include "warpkit/warps/timing.h"

namespace warpkit::cli {

namespace {
struct BenchArgs {
  std::string rig, input;
  int repeat = 5;
  int threads = 0;  ///< 0: OpenMP's default (all cores)
  bool float32 = false;
  std::string simd;  ///< "" = the best instruction set this CPU has
};
}  // namespace

void add_bench_command(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Time bind and deform of a rig on a mesh (JSON on stdout)");
  cmd->add_option("RIG", args->rig, "Rig file (JSON)")->required();
  cmd->add_option("IN", args->input, "Mesh file whose vertices are deformed")->required();
  cmd->add_option("--repeat", args->repeat, "Repeats; medians are reported")->check(CLI::Range(1, 1000));
  cmd->add_option("--threads", args->threads, "Threads (0 = all cores)")->check(CLI::Range(0, 1024));
  cmd->add_flag("--float32", args->float32, "Time the float32 apply (positions rounded to float)");
  cmd->add_option("--simd", args->simd, "Instruction set of the global warps (AVX3, AVX2, SSE4, SSSE3, SSE2, scalar)")
      ->check(CLI::IsMember(simd_targets()));
  cmd->callback([args]() {
    const Rig rig = read_rig(args->rig);
    const Mesh mesh = read_mesh(args->input);
#ifdef _OPENMP
    if (args->threads > 0) omp_set_num_threads(args->threads);
#endif
    set_simd_target(args->simd);
    if (args->float32) {
      const PointMatrixF points = points_view(mesh.positions.data(), mesh.vertex_count()).cast<float>();
      const DeformTiming t = time_apply_float32(rig, ConstPointsViewF(points.data(), points.rows(), 3), args->repeat);
      nlohmann::ordered_json out;
      out["vertices"] = t.vertices;
      out["repeat"] = t.repeat;
      out["precision"] = "float32";
      out["simd"] = simd_target();
      out["bind_ms"] = t.bind_ms;
      out["deform_ms"] = t.deform_ms;
      out["median_ms"] = t.total_ms;
      std::cout << out.dump() << "\n";
      return;
    }
    const DeformTiming t =
        time_deform(rig, points_view(mesh.positions.data(), mesh.vertex_count()), args->repeat,
                    run_options());
    nlohmann::ordered_json out;
    out["vertices"] = t.vertices;
    out["repeat"] = t.repeat;
    out["bind_ms"] = t.bind_ms;
    out["deform_ms"] = t.deform_ms;
    out["median_ms"] = t.total_ms;
    std::cout << out.dump() << "\n";
  });
}

}  // namespace warpkit::cli
