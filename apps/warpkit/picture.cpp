#if WARPKIT_HAS_RENDER
#include "picture.h"

#include <stdexcept>
#include <vector>

#include "deform_surfaces.h"
#include "warpkit/core/errors.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/object_kind.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/io/surface_file.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

namespace {

/// Vertices from which deforming takes about a second or more (wires: closest points per vertex).
constexpr std::size_t kLongDeform = 200000;

/// Quads per patch side of a parametric surface's tessellation: smooth shading at picture sizes.
constexpr int kSurfaceTessellation = 24;

TriangleMesh polygonize_scene(const Scene& scene, const std::shared_ptr<const Rig>& rig,
                              int resolution, ProgressPrinter& progress) {
  implicit::PolygonizeOptions options;
  options.resolution = resolution;
  options.mode = implicit::PolygonizeMode::field;
  progress.stage("polygonising (" + std::to_string(resolution) + " cells)");
  implicit::PolygonizeResult result = rig ? implicit::polygonize(scene.field, rig, options)
                                          : implicit::polygonize(*scene.field, options);
  progress.clear();
  return std::move(result.mesh);
}

/// A CLI11 validator from one of render.h's text parsers.
CLI::Validator text_check(const char* name,
                          void (*parse)(const std::string&, render::RenderOptions&)) {
  return CLI::Validator(
      [parse](std::string& text) {
        render::RenderOptions scratch;
        try {
          parse(text, scratch);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      name);
}

}  // namespace

CLI::Validator size_check() { return text_check("WxH", render::parse_size); }
CLI::Validator view_check() { return text_check("VIEW", render::parse_view); }

PictureObject load_picture_object(const Rig& rig, const std::string& rig_path,
                                  const std::string& input, int resolution, bool with_undeformed,
                                  const GlobalOptions& global, ProgressPrinter& progress) {
  PictureObject object;
  if (is_json_path(input)) {  // any .json: an implicit scene or a parametric-surface file
    const std::string text = read_file(input);
    if (json_object_kind(text) == ObjectKind::scene) {
      const Scene scene = parse_scene(text, input);
      const auto shared = std::make_shared<const Rig>(rig);
      object.deformed = polygonize_scene(scene, shared, resolution, progress);
      if (with_undeformed)
        object.undeformed = polygonize_scene(scene, nullptr, resolution, progress);
      return object;
    }
    // A parametric-surface file: the exactly warped tessellation, as `warpkit deform --mode exact`.
    const std::vector<Surface> surfaces = parse_surfaces(text, input);
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
      check_surface_domain(rig, surfaces[i], i, SurfaceMode::exact, kSurfaceTessellation, rig_path,
                           input, global);
      append(object.deformed, tessellate_warped(surfaces[i], rig, kSurfaceTessellation));
      if (with_undeformed) append(object.undeformed, tessellate(surfaces[i], kSurfaceTessellation));
    }
    return object;
  }
  Mesh mesh = read_mesh(input);
  if (with_undeformed) object.undeformed = triangulate(mesh);
  check_rig_domain(rig, mesh, rig_path, global);
  // deform_mesh reports no fractions; name the step where it takes seconds.
  if (mesh.vertex_count() >= kLongDeform)
    progress.stage("deforming " + std::to_string(mesh.vertex_count()) + " vertices");
  deform_mesh(mesh, rig);
  progress.clear();
  object.deformed = triangulate(mesh);
  return object;
}

void write_picture(PictureObject object, const Rig& rig, const PictureOptions& options,
                   const std::string& path, ProgressPrinter& progress) {
  const render::Image image =
      options.compare
          ? render::render_rig_compare(std::move(object.undeformed), std::move(object.deformed),
                                       rig, options.overlay, options.render, progress.callback())
          : render::render_rig(std::move(object.deformed), rig, options.overlay, options.render,
                               progress.callback());
  progress.clear();
  render::write_png(image, path);
}

}  // namespace warpkit::cli
#endif  // WARPKIT_HAS_RENDER
