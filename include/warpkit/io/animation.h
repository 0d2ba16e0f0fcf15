#pragma once
/// \file animation.h
/// Keyframed rigs (docs/animation.md): any real-valued parameter of a rig file — a rate, a
/// radius, one coordinate of a point, a whole point — may be a track over time,
/// `{"keys": [[time, value], ...], "interp": "linear" | "smooth" | "step"}` (times in seconds,
/// strictly increasing; constant before the first and after the last key). An AnimatedRig keeps
/// the rig file's JSON tree; at(time) reads it with the ordinary rig parser, which takes each
/// track's value at that time where it reads a real number or a point. So every message is
/// the parser's, and every real-valued field of every deformer is animatable, while integer
/// counts, knots, key positions and anything not a number refuse a track with a located error.
///
/// Deforming frame after frame binds once: MeshAnimator keeps one RigBinding and deform()
/// (core/rig.h) rebinds a stage only when its bind fingerprint or its input changes.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "warpkit/core/rig.h"
#include "warpkit/core/run_options.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {

class AnimatedRig {
 public:
  /// A rig with no stages and no tracks.
  AnimatedRig();

  /// The static rig at `time` (seconds): every track replaced by its value at that time.
  /// \throw InputError as parse_rig when a value at this time is out of its range (e.g. a
  /// radius keyed through 0), naming the file and the JSON path.
  Rig at(double time) const;

  /// The JSON paths of the tracks (`deformers[0].rate`), in reading order; empty for a rig
  /// without tracks, which behaves exactly as read_rig's.
  const std::vector<std::string>& tracks() const { return tracks_; }
  bool animated() const { return !tracks_.empty(); }
  /// The earliest and latest key time over all tracks (0 and 0 without tracks), seconds.
  double first_key_time() const { return first_key_; }
  double last_key_time() const { return last_key_; }
  const std::string& source_name() const;

 private:
  friend AnimatedRig parse_animated_rig(std::string_view, const std::string&);
  friend AnimatedRig read_animated_rig(const std::string&);
  struct Tree;
  static AnimatedRig from_tree(std::shared_ptr<Tree> tree);
  std::shared_ptr<const Tree> tree_;
  std::vector<std::string> tracks_;
  double first_key_ = 0, last_key_ = 0;
};

/// Parses rig JSON text with tracks. Every track is checked here (at its first key's time and
/// its last), so at() fails only for values out of range between them.
/// \throw InputError as parse_rig; for a malformed track; and "cannot be animated (...)" for a
/// track on an integer, a knot, a key position or a field that is not a number.
AnimatedRig parse_animated_rig(std::string_view text, const std::string& source_name);
/// Reads and parses a rig file with tracks. \throw InputError as parse_animated_rig.
AnimatedRig read_animated_rig(const std::string& path);

/// Frames START..END (END inclusive) every STEP, at time frame / fps.
struct FrameRange {
  long long start = 0;
  long long end = 0;
  long long step = 1;  ///< > 0
  double fps = 24;     ///< frames per second, > 0

  std::vector<long long> frames() const;
  double time(long long frame) const { return static_cast<double>(frame) / fps; }
};

/// Parses `START:END[:STEP]` (integers, START ≤ END, STEP ≥ 1). `option` names the option in
/// messages (`--frames`). \throw InputError `--frames: ...`.
FrameRange parse_frame_range(std::string_view text, double fps, const std::string& option);

/// True when `pattern` holds a printf-style frame number (`%d`, `%4d`, `%04d`; `%%` is a `%`).
bool has_frame_pattern(const std::string& pattern);
/// `pattern` with its frame number formatted as printf would (`frame_%04d.obj`, 7 →
/// `frame_0007.obj`). \throw InputError naming the pattern unless it holds exactly one.
std::string frame_path(const std::string& pattern, long long frame);

/// Receives a frame's warning line (a stage folding the mesh), from the calling thread.
using FrameWarning = std::function<void(const std::string& message)>;

/// One mesh deformed by an animated rig frame after frame, bound once.
class MeshAnimator {
 public:
  /// Binds the rig at `bind_time` to the mesh's positions (bind(), core/rig.h).
  MeshAnimator(AnimatedRig rig, Mesh rest, double bind_time, const RunOptions& run = {});
  /// With a binding made before (io/binding_file.h reuse_binding: a stored one), not bound here.
  MeshAnimator(AnimatedRig rig, Mesh rest, RigBinding binding)
      : rig_(std::move(rig)), rest_(std::move(rest)), binding_(std::move(binding)) {}

  /// The static rig at `time` (AnimatedRig::at).
  Rig rig_at(double time) const { return rig_.at(time); }
  /// The binding, rebound stage by stage by deform() as the rig changes.
  RigBinding& binding() { return binding_; }
  const Mesh& rest() const { return rest_; }

  /// The rest mesh deformed by `rig` (one frame's rig_at), positions and normals exactly as
  /// deform_mesh with a fresh bind gives them (deform_mesh through the one binding).
  /// \throw Cancelled through `run`.
  Mesh deform(const Rig& rig, const RunOptions& run = {});

  /// A frame's domain check, as `warpkit deform`'s (mesh/domain_check.h) on the rest mesh
  /// through the binding: each stage that folds the mesh passed to `warn` as the line the CLI
  /// prints (`rig.json: deformers[0]: bend folds ... of mesh.obj (first: vertex 3)`).
  /// \throw InputError at the rig file and `deformers[i]` for the first stage undefined on the
  /// mesh, or the InputError of a stored binding (io/binding_file.h) this frame cannot reuse;
  /// either message ends in `(at frame F)`.
  void check_frame(const Rig& rig, long long frame, const FrameWarning& warn = {});

  /// One file of a frame sequence exactly as `warpkit animate RIG IN PATTERN` writes it, the one
  /// function both use: the rig at range.time(frame), check_frame, the rest mesh deformed
  /// through the binding and written atomically (write_mesh, io/atomic_file.h) to
  /// frame_path(pattern, frame) in the format of its extension. Returns that path.
  /// \throw InputError from rig_at, check_frame (nothing is written), frame_path, write_mesh;
  /// Cancelled through `run` (nothing is written).
  std::string write_frame(long long frame, const FrameRange& range, const std::string& pattern,
                          const FrameWarning& warn = {}, const RunOptions& run = {});

 private:
  AnimatedRig rig_;
  Mesh rest_;
  RigBinding binding_;
};

}  // namespace warpkit
