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
#include "warpkit/io/weights.h"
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

/// The stage `--weights` names: its name, or its index in the rig.
std::size_t weights_stage_index(const Rig& rig, const std::string& stage) {
  if (const std::optional<std::size_t> s = rig.find(stage)) return *s;
  std::size_t index = 0;
  const bool digits = !stage.empty() && stage.size() < 10 &&
                      stage.find_first_not_of("0123456789") == std::string::npos;
  if (digits) index = std::stoul(stage);
  if (!digits || index >= rig.size())
    throw CLI::ValidationError("--weights", "no stage named or numbered \"" + stage +
                                                "\" (the rig has " + std::to_string(rig.size()) +
                                                " stages)");
  return index;
}

std::vector<double> per_triangle_vertex(const std::vector<double>& w,
                                        const std::vector<std::uint32_t>& position_of) {
  std::vector<double> out(position_of.size());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = w[position_of[v]];
  return out;
}

render::SceneMesh heat_mesh(TriangleMesh mesh, const std::vector<double>& weights) {
  render::SceneMesh m{std::move(mesh)};
  for (double w : weights) m.vertex_colours.push_back(render::heat_colour(w));
  return m;
}

}  // namespace

CLI::Validator size_check() { return text_check("WxH", render::parse_size); }
CLI::Validator view_check() { return text_check("VIEW", render::parse_view); }

PictureObject load_picture_object(const Rig& rig, const std::string& rig_path,
                                  const std::string& input, int resolution, bool with_undeformed,
                                  const GlobalOptions& global, ProgressPrinter& progress,
                                  const std::string& weights_stage) {
  PictureObject object;
  if (is_json_path(input)) {  // any .json: an implicit scene or a parametric-surface file
    if (!weights_stage.empty())
      throw CLI::ValidationError("--weights", "applies only to mesh files (weights live on vertices)");
    const std::string text = read_file(input);
    if (json_object_kind(text) == ObjectKind::scene) {
      refuse_vertex_weights(rig, rig_path, input + " (an implicit scene)");
      const Scene scene = parse_scene(text, input);
      const auto shared = std::make_shared<const Rig>(rig);
      object.deformed = polygonize_scene(scene, shared, resolution, progress);
      if (with_undeformed)
        object.undeformed = polygonize_scene(scene, nullptr, resolution, progress);
      return object;
    }
    // A parametric-surface file: the exactly warped tessellation, as `warpkit deform --mode exact`.
    refuse_vertex_weights(rig, rig_path, input + " (a surface file)");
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
  const std::optional<std::size_t> shown =
      weights_stage.empty() ? std::nullopt
                            : std::optional<std::size_t>(weights_stage_index(rig, weights_stage));
  std::vector<std::uint32_t> position_of;
  if (with_undeformed) object.undeformed = triangulate(mesh, &position_of);
  RigBinding binding = bind(rig, points_view(static_cast<const double*>(mesh.positions.data()),
                                             mesh.vertex_count()),
                            read_vertex_weights(rig, mesh, rig_path));
  check_rig_domain(rig, mesh, rig_path, global, &binding);
  std::vector<double> weights;
  if (shown) {
    weights = stage_weights(rig, binding, *shown);
    if (with_undeformed) object.undeformed_weights = per_triangle_vertex(weights, position_of);
  }
  // deform_mesh reports no fractions; name the step where it takes seconds.
  if (mesh.vertex_count() >= kLongDeform)
    progress.stage("deforming " + std::to_string(mesh.vertex_count()) + " vertices");
  deform_mesh(mesh, rig, binding);
  progress.clear();
  object.deformed = triangulate(mesh, &position_of);
  if (shown) object.deformed_weights = per_triangle_vertex(weights, position_of);
  return object;
}

void write_picture(PictureObject object, const Rig& rig, const PictureOptions& options,
                   const std::string& path, ProgressPrinter& progress) {
  if (!object.deformed_weights.empty()) {
    render::Scene right;
    right.meshes.push_back(heat_mesh(std::move(object.deformed), object.deformed_weights));
    render::add_rig_overlay(rig, options.overlay, right);
    if (!options.compare) {
      render::write_png(render::render(right, options.render, progress.callback()), path);
      progress.clear();
      return;
    }
    render::Scene left;
    left.meshes.push_back(heat_mesh(std::move(object.undeformed), object.undeformed_weights));
    render::RigOverlayOptions rest = options.overlay;
    rest.deformed = false;
    render::add_rig_overlay(rig, rest, left);
    render::write_png(render::render_compare(left, right, options.render, progress.callback()),
                      path);
    progress.clear();
    return;
  }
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
