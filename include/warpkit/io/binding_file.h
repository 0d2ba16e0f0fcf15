#pragma once
/// \file binding_file.h
/// Bindings on disk (issue 15 §3, docs/binding-format.md): the RigBinding of a rig on a mesh
/// (core/rig.h bind) written once (`warpkit bind`) and reused by `warpkit deform|animate
/// --binding` instead of binding again. The file is versioned, checksummed and holds, per
/// bound stage, the stage's bind fingerprint (BoundDeformer::bind_fingerprint) and a hash of
/// its input points, and a hash of the mesh positions; reuse_binding checks all of them
/// against the rig and mesh at hand, and a binding it returns is reused as it is (never
/// silently rebound: RigBinding::reuse_only). So a stale file is one clear error naming the
/// file, the stage and the hash that differs — never a wrong result.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "warpkit/core/rig.h"
#include "warpkit/core/run_options.h"
#include "warpkit/core/types.h"

namespace warpkit {

class AnimatedRig;

/// The format version write_binding writes and the only one read_binding accepts.
inline constexpr std::uint32_t binding_format_version = 1;

/// 64-bit FNV-1a over the IEEE-754 bytes of the points, little-endian, x y z of point 0 first
/// (the hash binding files store for positions and stage inputs; docs/binding-format.md).
std::uint64_t points_hash(ConstPointsView points);

/// What a binding file holds: the binding and, per rig stage, what it was made for.
struct StoredBinding {
  struct Stage {
    std::string type;    ///< Warp::type() of the stage at bind time ("twist", "wires", …)
    std::string name;    ///< the stage's name ("" = unnamed)
    bool bound = false;  ///< true: binding.stages[s] holds the stage's binding
  };
  /// rest: the mesh positions (N×3); stages: one per rig stage, bound ones with their rest
  /// (the stage's input), offsets, influences and fingerprint; no weights, rebound empty.
  RigBinding binding;
  std::vector<Stage> stages;
  std::string source_name;  ///< the file (or buffer name) it was read from
};

/// The bytes of a binding file for `binding`, a bind(rig, …) of `rig` (docs/binding-format.md).
/// \throw std::invalid_argument when `binding` has another stage count than `rig`, a bound
/// stage's binding is malformed (offsets), or a count exceeds the format's 32-bit fields.
std::string serialize_binding(const Rig& rig, const RigBinding& binding);
/// serialize_binding written atomically to `path` (io/atomic_file.h).
/// \throw as serialize_binding; Error when the file cannot be written; Cancelled.
void write_binding(const Rig& rig, const RigBinding& binding, const std::string& path,
                   const RunOptions& run = {});

/// Reads a binding file's bytes; `source_name` names it in messages.
/// \throw InputError `NAME: byte N: ...` for a wrong magic, an unknown version, a truncated
/// file, a checksum mismatch, trailing bytes, or a structure that cannot be a binding
/// (offsets out of order, a hash that does not match the points it covers, a non-finite
/// value). Never reads past the buffer, never allocates more than the buffer's size allows.
StoredBinding parse_binding(std::string_view bytes, const std::string& source_name);
/// Reads and parses a binding file. \throw InputError as parse_binding or when it cannot be read.
StoredBinding read_binding(const std::string& path);

/// Checks that `stored` was made for `rig` — the same stage count, stage types and names in
/// the same order, the same stages bound, each bound stage with the same bind fingerprint.
/// Looks at no points and no influences (cheap: animate checks every frame's rig).
/// \throw InputError `FILE: message` or `FILE: deformers[s] ("name"): message` naming what
/// differs (and "bind fingerprint" for an edited bind-time field).
void check_binding(const StoredBinding& stored, const Rig& rig);

/// check_binding, that every influence fits its stage's reference set (a wire, span,
/// reference point or patch that exists), then the mesh: the same point count and the same
/// positions hash. Returns
/// the binding ready for deform() with `weights` (bind's per-vertex weights) and
/// RigBinding::reuse_only set to the file's name, so deform() throws InputError naming the file,
/// the stage and "input points hash" where a stage's input differs from what it was bound on,
/// instead of rebinding it.
/// \throw InputError as check_binding; naming "input positions hash" for another mesh.
RigBinding reuse_binding(const StoredBinding& stored, const Rig& rig, ConstPointsView positions,
                         VertexWeights weights = {});

/// For `warpkit animate --binding`: check_binding for the rig at every time in `times`, and
/// that the stages before each bound stage are the same at every time as at times[0] (their
/// canonical rig text, io/rig.h serialize_stage), so every frame's stage inputs are the first
/// frame's. `frames[i]` names times[i] in messages. All this before any frame is deformed.
/// \throw InputError naming the file, the stage and the first frame where it differs.
void check_binding_frames(const StoredBinding& stored, const AnimatedRig& rig,
                          const std::vector<double>& times, const std::vector<long long>& frames);

}  // namespace warpkit
