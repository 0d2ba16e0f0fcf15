#pragma once
/// \file atomic_file.h
/// Writing a file so that it is either completely written or not changed at all.

#include <functional>
#include <string>
#include <string_view>

#include "warpkit/core/run_options.h"

namespace warpkit {

/// Writes `bytes` to a temporary file beside `path` (same directory, name `.NAME.warpkit-XXXXXX`)
/// and renames it onto `path` once everything is written and closed. On any failure the
/// temporary file is removed and whatever was at `path` before is left untouched. Writing onto
/// the file a mesh was read from is safe: the reader holds the whole input in memory, and the
/// rename replaces the directory entry, never the old file's contents in place. A new file gets
/// mode 0666 minus the umask; an existing one keeps its mode. (No fsync: a crash of the whole
/// machine may lose the new contents, never leave a half-written file under `path`.)
/// Cancellation (`run.cancel`) is checked between chunks of the write and before the rename; a
/// cancelled write removes the temporary file and throws Cancelled, leaving `path` as it was.
/// \throw Error with the reason ("cannot write out.obj: No space left on device").
void write_file_atomically(const std::string& path, std::string_view bytes,
                           const RunOptions& run = {});

/// Receives a file's bytes piece by piece, in order (the streaming write_file_atomically).
using ByteSink = std::function<void(std::string_view piece)>;

/// write_file_atomically of the bytes `produce` hands to its sink, in order: each piece is
/// written as it comes, so no whole-file buffer is built (the mesh writers stream the records of
/// a deformed mesh straight from the file they read). Same guarantees as above; an exception
/// thrown by `produce` removes the temporary file, leaves `path` untouched and propagates.
void write_file_atomically(const std::string& path, const std::function<void(const ByteSink&)>& produce,
                           const RunOptions& run = {});

/// The whole contents of a file. \throw InputError (in_file) when it cannot be opened or read.
std::string read_file(const std::string& path);

}  // namespace warpkit
