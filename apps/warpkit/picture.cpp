#if WARPKIT_HAS_RENDER
#include "picture.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "warpkit/core/errors.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

namespace {

/// Vertices from which deforming takes about a second or more (wires: closest points per vertex).
constexpr std::size_t kLongDeform = 200000;

bool has_json_extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == "json";
}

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
  if (has_json_extension(input)) {
    // Parametric-surface files are not read yet: every .json input is an implicit scene, and
    // read_scene names the file and the missing "field" when it is not one.
    const Scene scene = read_scene(input);
    const auto shared = std::make_shared<const Rig>(rig);
    object.deformed = polygonize_scene(scene, shared, resolution, progress);
    if (with_undeformed) object.undeformed = polygonize_scene(scene, nullptr, resolution, progress);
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
