// warpkit.polygonize, warpkit.render, warpkit.Scene: thin wrappers of implicit/polygonize.h,
// io/scene_json.h and render/rig_overlay.h (render_rig, render_rig_compare), turning the
// object into triangle meshes as `warpkit render` does.
#ifdef WARPKIT_PYTHON_RENDER
#include <memory>

#include "rig_handle.h"
#include "support.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/object_kind.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/io/surface_file.h"
#include "warpkit/mesh/domain_check.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/render/rig_overlay.h"
#include "warpkit/surfaces/deform_surface.h"

namespace warpkit::python {

namespace {

/// Quads per patch side of a parametric surface's tessellation (as `warpkit render`).
constexpr int kSurfaceTessellation = 24;

implicit::PolygonizeMode mode_arg(const std::string& mode) {
  if (mode == "field") return implicit::PolygonizeMode::field;
  if (mode == "mesh") return implicit::PolygonizeMode::mesh;
  throw py::value_error("mode: expected \"field\" or \"mesh\", got \"" + mode + "\"");
}

Scene scene_arg(const py::handle& scene) {
  if (py::isinstance<Scene>(scene)) return scene.cast<Scene>();
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(scene));
    return read_scene(path);
  }
  throw py::type_error("scene: expected a warpkit.Scene or a scene file path");
}

implicit::PolygonizeResult run_polygonize(const Scene& scene, const std::shared_ptr<const Rig>& rig,
                                          implicit::PolygonizeOptions options, PythonRun& run) {
  options.run = run.options();
  implicit::PolygonizeResult result;
  run.call([&] {
    result = rig ? implicit::polygonize(scene.field, rig, options)
                 : implicit::polygonize(*scene.field, options);
  });
  return result;
}

py::tuple mesh_arrays(const TriangleMesh& mesh) {
  py::array_t<double> v({static_cast<py::ssize_t>(mesh.vertex_count()), py::ssize_t(3)});
  std::copy(mesh.positions.data(), mesh.positions.data() + 3 * mesh.vertex_count(),
            v.mutable_data());
  py::array_t<std::int64_t> f({static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t(3)});
  std::int64_t* t = f.mutable_data();
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t k : tri) *t++ = k;
  return py::make_tuple(v, f);
}

struct RenderObject {
  TriangleMesh undeformed, deformed;
};

/// The object before and after the rig, as `warpkit render` makes it (apps/warpkit/picture.cpp):
/// a mesh deformed as `warpkit deform` does, an implicit scene polygonised in field mode, a
/// parametric-surface file tessellated and exactly warped.
RenderObject render_object(const RigHandle& handle, const py::handle& obj, int resolution,
                           bool compare, PythonRun& run) {
  RenderObject object;
  const Rig& rig = handle.rig;
  std::shared_ptr<const Mesh> mesh;
  std::optional<Scene> scene;
  if (py::isinstance<Mesh>(obj)) {
    mesh = obj.cast<std::shared_ptr<Mesh>>();
  } else if (py::isinstance<Scene>(obj)) {
    scene = obj.cast<Scene>();
  } else if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(obj));
    if (!is_json_path(path)) {
      std::shared_ptr<Mesh> read;
      run.call([&] { read = std::make_shared<Mesh>(read_mesh(path)); });
      mesh = read;
    } else {
      std::string text;
      ObjectKind kind{};
      run.call([&] {
        text = read_file(path);
        kind = json_object_kind(text);
      });
      if (kind == ObjectKind::scene) {
        scene = parse_scene(text, path);
      } else {
        run.call([&] {
          for (const Surface& s : parse_surfaces(text, path)) {
            append(object.deformed, tessellate_warped(s, rig, kSurfaceTessellation));
            if (compare) append(object.undeformed, tessellate(s, kSurfaceTessellation));
          }
        });
        return object;
      }
    }
  } else {
    throw py::type_error("obj: expected a warpkit.Mesh, a warpkit.Scene or a file path");
  }
  if (scene) {
    implicit::PolygonizeOptions options;
    options.resolution = resolution;
    object.deformed =
        run_polygonize(*scene, std::make_shared<const Rig>(rig), options, run).mesh;
    if (compare) object.undeformed = run_polygonize(*scene, nullptr, options, run).mesh;
    return object;
  }
  Mesh deformed = *mesh;
  std::vector<DomainFinding> findings;
  RigBinding binding;
  run.call([&] {
    if (compare) object.undeformed = triangulate(deformed);
    binding = bind(rig, points_view(static_cast<const double*>(deformed.positions.data()),
                                    deformed.vertex_count()),
                   run.options());
    findings = check_domain(rig, binding);
  });
  const PointSetName points{"vertices", "vertex", deformed.source_name};
  for (const DomainFinding& f : findings)
    if (f.invalid) throw InputError::at_path(handle.source_name, f.path(), describe(f, points));
  run.call([&] {
    deform_mesh(deformed, rig, binding, run.options());
    object.deformed = triangulate(deformed);
  });
  return object;
}

py::array_t<std::uint8_t> render(const RigHandle& handle, const py::handle& obj,
                                 const std::pair<int, int>& size, const py::object& view,
                                 bool compare, bool draw_rig, bool influence, bool wire_frame,
                                 int resolution, const py::object& progress) {
  render::RenderOptions options;
  options.width = size.first;
  options.height = size.second;
  std::string view_text;
  if (py::isinstance<py::str>(view)) {
    view_text = view.cast<std::string>();
  } else {
    const auto angles = view.cast<std::pair<double, double>>();
    view_text = py::str("{!r},{!r}").format(angles.first, angles.second);
  }
  render::parse_view(view_text, options);
  options.wire_frame = wire_frame;
  render::RigOverlayOptions overlay;
  overlay.reference = overlay.deformed = draw_rig;
  overlay.influence = influence && draw_rig;
  if (resolution < 2) throw py::value_error("resolution: must be >= 2, got " + std::to_string(resolution));
  PythonRun run(progress);
  run.call([] { render::check_renderer(); });  // fail before deforming a big object
  RenderObject object = render_object(handle, obj, resolution, compare, run);
  render::Image image;
  const Rig rig = handle.rig;
  run.call([&] {
    image = compare ? render::render_rig_compare(std::move(object.undeformed),
                                                 std::move(object.deformed), rig, overlay,
                                                 options, run.options().progress)
                    : render::render_rig(std::move(object.deformed), rig, overlay, options,
                                         run.options().progress);
  });
  py::array_t<std::uint8_t> rgb({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(3)});
  std::uint8_t* out = rgb.mutable_data();
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = image.rgba[4 * i + c];
  return rgb;
}

}  // namespace

void init_render(py::module_& m) {
  py::class_<Scene>(m, "Scene", "An implicit scene: a field f whose surface is f = 0 (docs/implicit.md).")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source_name) {
            return parse_scene(text, source_name);
          },
          py::arg("text"), py::arg("source_name") = "<scene>", "Parses scene JSON text.");
  m.def("read_scene", &read_scene, py::arg("path"), "Reads an implicit scene file (JSON).");
  m.def(
      "polygonize",
      [](const RigHandle& handle, const py::handle& scene, int resolution, const std::string& mode,
         const py::object& progress) {
        implicit::PolygonizeOptions options;
        options.resolution = resolution;
        options.mode = mode_arg(mode);
        const Scene s = scene_arg(scene);
        PythonRun run(progress);
        return mesh_arrays(run_polygonize(s, std::make_shared<const Rig>(handle.rig), options, run).mesh);
      },
      py::arg("rig"), py::arg("scene"), py::arg("resolution") = 64, py::arg("mode") = "field",
      py::arg("progress") = py::none(), R"doc(
The triangle mesh of an implicit scene warped by ``rig`` (``warpkit polygonize``).

:param scene: a Scene or a scene file path.
:param resolution: grid cells along the longest side of the bounds.
:param mode: "field" (the exactly warped surface, f(D^-1(x)) = 0) or "mesh" (polygonise, then warp).
:returns: (V, F): (V, 3) float64 vertices, (F, 3) int64 triangles, counter-clockwise from outside.)doc");
  m.def("render", &render, py::arg("rig"), py::arg("obj"),
        py::arg("size") = std::pair<int, int>(800, 600), py::arg("view") = py::str("iso"),
        py::arg("compare") = false, py::arg("draw_rig") = true, py::arg("influence") = false,
        py::arg("wire_frame") = false, py::arg("resolution") = 96, py::arg("progress") = py::none(),
        R"doc(
A picture of ``obj`` deformed by ``rig``, the rig drawn over it (``warpkit render``).

:param obj: a Mesh, a Scene, or a file path (mesh, implicit scene or parametric surface file).
:param size: (width, height) in pixels (with ``compare`` each half).
:param view: "iso", "front", "side", "top" or (azimuth, elevation) in degrees.
:param compare: undeformed (left) and deformed (right) side by side, one camera.
:returns: (H, W, 3) uint8 RGB (W = 2 × width with ``compare``).)doc");
}

}  // namespace warpkit::python
#endif  // WARPKIT_PYTHON_RENDER
