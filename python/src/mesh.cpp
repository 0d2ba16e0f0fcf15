// warpkit.Mesh, read_mesh, parse_mesh, write_mesh: thin wrappers of io/mesh_io.h,
// mesh/mesh.h (deform_mesh), mesh/domain_check.h and mesh/refine.h, doing what
// `warpkit deform` does in the same order.
#include <cstring>

#include "rig_handle.h"
#include "support.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/weights.h"
#include "warpkit/mesh/domain_check.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/mesh/refine.h"

namespace warpkit::python {

namespace {

MeshFormat format_arg(const std::string& name) {
  if (name == "obj") return MeshFormat::obj;
  if (name == "ply") return MeshFormat::ply;
  if (name == "stl") return MeshFormat::stl;
  if (name == "off") return MeshFormat::off;
  throw py::value_error("format: expected \"obj\", \"ply\", \"stl\" or \"off\", got \"" + name +
                        "\"");
}

/// As `warpkit deform`: read the rig's per-vertex weights, bind once, check the rig's domain on the vertices (an invalid stage is
/// an InputError naming the rig and the stage, a folding one a Python warning), deform.
void deform(Mesh& mesh, const RigHandle& handle, const py::object& progress) {
  const Rig rig = handle.rig;
  PythonRun run(progress);
  std::vector<DomainFinding> findings;
  RigBinding binding;
  run.call([&] {
    // Per-vertex weights (a PLY vertex property or a weights file beside the rig), as the CLI.
    const VertexWeights weights = read_vertex_weights(rig, mesh, handle.source_name);
    binding = bind(rig, points_view(static_cast<const double*>(mesh.positions.data()),
                                    mesh.vertex_count()),
                   weights, run.options());
    findings = check_domain(rig, binding);
  });
  const PointSetName points{"vertices", "vertex", mesh.source_name};
  for (const DomainFinding& f : findings) {
    if (f.invalid) throw InputError::at_path(handle.source_name, f.path(), describe(f, points));
    const std::string warning = handle.source_name + ": " + f.path() + ": " + describe(f, points);
    if (PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
  }
  run.call([&] { deform_mesh(mesh, rig, binding, run.options()); });
}

std::shared_ptr<Mesh> refine(const Mesh& mesh, const RigHandle& handle, double tolerance,
                             double relative_tolerance, int max_depth,
                             const py::object& progress) {
  auto refined = std::make_shared<Mesh>(mesh);
  const Rig rig = handle.rig;
  PythonRun run(progress);
  RefineOptions options;
  options.tolerance = tolerance;
  options.relative_tolerance = relative_tolerance;
  options.max_depth = max_depth;
  options.run = run.options();
  run.call([&] { refine_for_warp(*refined, rig, options); });
  return refined;
}

py::object triangles(const Mesh& mesh) {
  // Fan triangulation (corner 0, k, k+1) of each polygon, in position indices, as
  // triangulate() and MeshInfo::triangles count it.
  std::size_t count = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::size_t corners = mesh.face_offsets[f + 1] - mesh.face_offsets[f];
    if (corners >= 3) count += corners - 2;
  }
  py::array_t<std::int64_t> out({static_cast<py::ssize_t>(count), py::ssize_t(3)});
  std::int64_t* t = out.mutable_data();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t* c = mesh.corner_positions.data() + mesh.face_offsets[f];
    const std::size_t corners = mesh.face_offsets[f + 1] - mesh.face_offsets[f];
    for (std::size_t k = 1; k + 1 < corners; ++k) {
      *t++ = c[0];
      *t++ = c[k];
      *t++ = c[k + 1];
    }
  }
  return out;
}

}  // namespace

void init_mesh(py::module_& m) {
  py::class_<Mesh, std::shared_ptr<Mesh>>(m, "Mesh", R"doc(
A polygon mesh as read from an OBJ, PLY, STL or OFF file, kept losslessly (docs/mesh-formats.md):
writing it back rewrites only the numbers that changed.)doc")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            Mesh& mesh = self.cast<Mesh&>();
            // A view of the mesh's own storage; `self` as its base keeps the mesh alive. Nothing
            // reallocates positions (deform writes in place, refine returns a new Mesh).
            return py::array_t<double>({static_cast<py::ssize_t>(mesh.vertex_count()), py::ssize_t(3)},
                                       {py::ssize_t(3 * sizeof(double)), py::ssize_t(sizeof(double))},
                                       mesh.positions.data(), self);
          },
          "Vertex positions: a writable (V, 3) float64 view of the mesh's storage.")
      .def_property_readonly(
          "normals",
          [](const Mesh& mesh) -> py::object {
            if (mesh.normal_binding == AttributeBinding::none) return py::none();
            py::array_t<double> a({static_cast<py::ssize_t>(mesh.normal_count()), py::ssize_t(3)});
            std::copy(mesh.normals.begin(), mesh.normals.end(), a.mutable_data());
            return a;
          },
          "The file's normals as a (M, 3) float64 copy, or None (per vertex for PLY/OFF, M = V; "
          "indexed by face corners for OBJ).")
      .def("triangles", &triangles, R"doc(
The faces fan-triangulated (corners 0, k, k+1): (M, 3) int64 indices into ``positions``.)doc")
      .def_property_readonly("vertex_count", &Mesh::vertex_count, "V, the number of vertices.")
      .def_property_readonly("face_count", &Mesh::face_count, "The number of polygons as read.")
      .def_property_readonly(
          "format", [](const Mesh& mesh) { return std::string(format_name(mesh.format)); },
          "\"obj\", \"ply\", \"stl\" or \"off\": the format it was read from.")
      .def_readonly("encoding", &Mesh::encoding,
                    "\"ascii\", \"binary_little_endian\" or \"binary_big_endian\".")
      .def_readonly("source_name", &Mesh::source_name, "The file it was read from.")
      .def("copy", [](const Mesh& mesh) { return std::make_shared<Mesh>(mesh); },
           "An independent copy.")
      .def("deform", &deform, py::arg("rig"), py::arg("progress") = py::none(), R"doc(
Deforms the mesh in place by ``rig`` exactly as ``warpkit deform`` does: positions moved,
normals transformed by the cofactor of the Jacobian (split where needed).

:raises InputError: a stage is undefined on some vertices (nothing is changed); a stage that
    folds space gives a RuntimeWarning.
:raises KeyboardInterrupt: Ctrl-C cancelled it (the mesh is then unchanged).)doc")
      .def("refine", &refine, py::arg("rig"), py::arg("tolerance") = 0.0,
           py::arg("relative_tolerance") = 0.0, py::arg("max_depth") = 16,
           py::arg("progress") = py::none(), R"doc(
A new Mesh refined for ``rig`` before deforming (docs/refinement.md): after ``deform(rig)`` it is
within ``tolerance`` (model units; or ``relative_tolerance`` × the bounding-box diagonal) of the
exactly warped surface. Exactly one of the two must be given.)doc")
      .def(
          "to_bytes",
          [](const Mesh& mesh, const py::object& format) {
            const MeshFormat f = format.is_none() ? mesh.format : format_arg(format.cast<std::string>());
            std::string bytes;
            {
              py::gil_scoped_release release;
              bytes = serialize_mesh(mesh, f);
            }
            return py::bytes(bytes);
          },
          py::arg("format") = py::none(),
          "The file's bytes in ``format`` (default: the format it was read from), as write_mesh "
          "writes them.");

  m.def(
      "read_mesh",
      [](const std::string& path) {
        std::shared_ptr<Mesh> mesh;
        {
          py::gil_scoped_release release;
          mesh = std::make_shared<Mesh>(read_mesh(path));
        }
        return mesh;
      },
      py::arg("path"), R"doc(
Reads an OBJ, PLY, STL or OFF file (by its extension) into a Mesh.

:raises InputError: the file cannot be read or is malformed (``.file``, ``.line`` or ``.byte``).)doc");
  m.def(
      "parse_mesh",
      [](const py::bytes& data, const std::string& format, const std::string& source_name) {
        const std::string bytes = data;
        auto mesh = std::make_shared<Mesh>(parse_mesh(bytes, format_arg(format), source_name));
        return mesh;
      },
      py::arg("data"), py::arg("format"), py::arg("source_name") = "<mesh>",
      "Parses a mesh file held in memory (bytes) in ``format`` (\"obj\", \"ply\", \"stl\", \"off\").");
  m.def(
      "write_mesh",
      [](const Mesh& mesh, const std::string& path, const py::object& progress) {
        PythonRun run(progress);
        run.call([&] { write_mesh(mesh, path, run.options()); });
      },
      py::arg("mesh"), py::arg("path"), py::arg("progress") = py::none(), R"doc(
Writes ``mesh`` to ``path`` in the format of its extension, atomically, losslessly as the CLI
does: a mesh read, deformed and written is byte-identical to ``warpkit deform``'s output.

:raises LossError: the format cannot hold something the mesh has.)doc");
}

}  // namespace warpkit::python
