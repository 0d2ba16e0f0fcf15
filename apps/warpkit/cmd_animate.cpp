// `warpkit animate RIG IN OUT --frames START:END[:STEP]` (docs/animation.md): the rig's tracks
// read at each frame's time, the mesh deformed through one binding, one file per frame
// (OUT a %04d-style pattern, each exactly `warpkit deform` with the rig at that time) or one
// glTF file with a morph target per frame (OUT ending in .glb or .gltf). Every file is written
// atomically, so Ctrl-C leaves only complete frames.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "commands.h"
#include "interrupt.h"
#include "progress_printer.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/binding_file.h"
#include "warpkit/io/gltf.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::cli {

namespace {

struct AnimateArgs {
  std::string rig, input, output, frames;
  std::string binding;  ///< --binding: a file from `warpkit bind`, reused instead of binding
  double fps = 24;
  unsigned jobs = 1;
  long long sample_every = 1;
};

/// The frame loop: frame `index` of `frames` made by `make(animator, index, run)` on `jobs`
/// threads, each with its own copy of the bound animator; progress "frames" reported from this
/// thread after each completed frame. The first error stops the others and is rethrown.
template <class Make>
void run_frames(MeshAnimator& animator, std::size_t count, unsigned jobs, const RunOptions& run,
                const Make& make) {
  std::atomic<bool> stop{false};
  const RunOptions frame_run{{}, &stop};
  if (jobs <= 1 || count <= 1) {
    const RunOptions one{{}, run.cancel};
    for (std::size_t i = 0; i < count; ++i) {
      run.check_cancel();
      make(animator, i, one);
      run.report(static_cast<double>(i + 1) / static_cast<double>(count), "frames");
    }
    run.check_cancel();
    return;
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t done = 0;
  std::exception_ptr error;
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  const unsigned n = static_cast<unsigned>(std::min<std::size_t>(jobs, count));
  // The cores are shared out between the jobs: each job's own loops (deform, writing) get
  // threads / n of them, so that n jobs never run n full OpenMP teams on the same cores (the
  // teams' waiting threads spin, and on two cores two jobs of two threads each were slower
  // than one job).
  int inner = 1;
#ifdef _OPENMP
  inner = std::max(1, omp_get_max_threads() / static_cast<int>(n));
#endif
  for (unsigned w = 0; w < n; ++w)
    workers.emplace_back([&, inner, copy = animator]() mutable {
#ifdef _OPENMP
      omp_set_num_threads(inner);
#endif
      (void)inner;
      for (std::size_t i; !stop.load() && (i = next.fetch_add(1)) < count;) {
        try {
          make(copy, i, frame_run);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error && !stop.load()) error = std::current_exception();
          stop.store(true);
        }
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        changed.notify_all();
      }
    });
  std::size_t reported = 0;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait_for(lock, std::chrono::milliseconds(50));
    if (run.cancelled()) stop.store(true);
    const std::size_t now = done;
    const bool finished = now == count || stop.load();
    lock.unlock();
    if (now > reported && !stop.load()) {
      reported = now;
      run.report(static_cast<double>(now) / static_cast<double>(count), "frames");
    }
    if (finished) break;
  }
  for (std::thread& t : workers) t.join();
  run.check_cancel();
  if (error) std::rethrow_exception(error);
}

}  // namespace

void add_animate_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "animate", "Deform a mesh by a keyframed rig, frame after frame (docs/animation.md)");
  cmd->add_option("RIG", args->rig, "Rig file with tracks (JSON, docs/rig-format.md)")->required();
  cmd->add_option("IN", args->input, "Input mesh (.obj .ply .stl .off .gltf .glb)")->required();
  cmd->add_option("OUT", args->output,
                  "A pattern with the frame number (out/frame_%04d.obj), one mesh per frame; or "
                  "a .glb/.gltf file with one morph target per frame")
      ->required();
  cmd->add_option("--frames", args->frames, "START:END[:STEP], whole frame numbers, END inclusive")
      ->required();
  cmd->add_option("--fps", args->fps, "Frames per second: frame F is at time F / fps seconds")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--jobs", args->jobs, "Frames deformed on N threads at once")
      ->check(CLI::Range(1u, 256u));
  cmd->add_option("--sample-every", args->sample_every,
                  "glTF only: a morph target every K frames (and at the last), weights "
                  "interpolated between them")
      ->check(CLI::Range(1LL, 1000000LL));
  cmd->add_option("--binding", args->binding,
                  "Reuse this binding (from `warpkit bind RIG IN BINDING`) instead of binding; "
                  "every frame must be able to reuse it (docs/binding-format.md)");
  cmd->callback([args, cmd, &global]() {
    const FrameRange range = parse_frame_range(args->frames, args->fps, "--frames");
    const std::vector<long long> frames = range.frames();
    const bool pattern = has_frame_pattern(args->output);
    if (!pattern && !is_gltf_path(args->output))
      throw InputError::in_file(args->output,
                                "OUT must hold a frame number (out/frame_%04d.obj) or end in "
                                ".glb or .gltf");
    if (pattern && cmd->count("--sample-every") > 0)
      throw CLI::ValidationError("--sample-every", "is for glTF output (OUT ending in .glb or .gltf)");
    if (pattern)
      for (long long f : frames) {
        const std::string path = frame_path(args->output, f);
        format_from_path(path);  // an unknown extension fails before any work
        refuse_to_overwrite_inputs(path, {args->input, args->rig, args->binding});
      }
    else
      refuse_to_overwrite_inputs(args->output, {args->input, args->rig, args->binding});

    const AnimatedRig rig = read_animated_rig(args->rig);
    Mesh mesh = read_mesh(args->input);
    warn_if_empty(mesh, global);
    ProgressPrinter printer(global);
    const RunOptions run = run_options(&printer);
    std::optional<MeshAnimator> made;
    if (args->binding.empty()) {
      made.emplace(rig, std::move(mesh), range.time(frames.front()), run);
    } else {
      // Every frame's rig checked against the stored binding before any frame is deformed.
      const StoredBinding stored = read_binding(args->binding);
      std::vector<double> times;
      for (long long f : frames) times.push_back(range.time(f));
      check_binding_frames(stored, rig, times, frames);
      RigBinding binding = reuse_binding(
          stored, rig.at(times.front()),
          points_view(static_cast<const double*>(mesh.positions.data()), mesh.vertex_count()));
      made.emplace(rig, std::move(mesh), std::move(binding));
    }
    MeshAnimator& animator = *made;

    const FrameWarning warning = [&](const std::string& message) { warn(global, message); };
    if (pattern) {
      run_frames(animator, frames.size(), args->jobs, run,
                 [&](MeshAnimator& a, std::size_t i, const RunOptions& frame_run) {
                   a.write_frame(frames[i], range, args->output, warning, frame_run);
                 });
      printer.clear();
      return;
    }
    // glTF: the frames that become morph targets, every K-th and the last.
    std::vector<std::size_t> targets;
    for (std::size_t i = 0; i < frames.size(); i += static_cast<std::size_t>(args->sample_every))
      targets.push_back(i);
    if (targets.back() != frames.size() - 1) targets.push_back(frames.size() - 1);
    std::vector<MorphFrame> morphs(targets.size());
    run_frames(animator, targets.size(), args->jobs, run,
               [&](MeshAnimator& a, std::size_t k, const RunOptions& frame_run) {
                 const long long frame = frames[targets[k]];
                 const Rig at = a.rig_at(range.time(frame));
                 a.check_frame(at, frame, warning);
                 Mesh deformed = a.deform(at, frame_run);
                 morphs[k] = {range.time(frame), std::move(deformed.positions),
                              std::move(deformed.normals)};
               });
    printer.clear();
    write_gltf_animation(animator.rest(), morphs, args->output, run);
  });
}

}  // namespace warpkit::cli
