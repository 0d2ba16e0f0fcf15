#pragma once
/// \file surface_file.h
/// Surface files: `{"surfaces": [SURFACE, ...]}` with one or more B-spline / Bézier / NURBS
/// surfaces in the SURFACE format of rig files (docs/representations.md, "Surface files"); a
/// bare SURFACE object at the top level is accepted too. Same error rules as rigs: every error
/// names the file and the JSON path (`surf.json: surfaces[1].points: ...`), unknown fields are
/// errors, numbers must be finite.

#include <string>
#include <string_view>
#include <vector>

#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit {

/// Parses surface-file JSON text; `source_name` is the file name used in error messages.
/// \throw InputError for bad JSON, an empty `surfaces` array or any bad SURFACE field.
std::vector<Surface> parse_surfaces(std::string_view text, const std::string& source_name);

/// Reads and parses a surface file. \throw InputError (including when it cannot be read).
std::vector<Surface> read_surfaces(const std::string& path);

/// The surfaces as a surface file `{"surfaces": [...]}` with every field explicit (degree and
/// knots of B-splines, weights of rational surfaces) and shortest round-trip numbers, so that
/// parse_surfaces(serialize_surfaces(s)) has exactly the same points, knots and weights and
/// serialising it again gives the same text.
std::string serialize_surfaces(const std::vector<Surface>& surfaces);

/// Writes serialize_surfaces(surfaces) to `path` atomically (io/atomic_file.h): on failure the
/// previous file is left as it was. \throw Error when the file cannot be written.
void write_surfaces(const std::vector<Surface>& surfaces, const std::string& path);

}  // namespace warpkit
