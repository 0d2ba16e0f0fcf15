// warpkit.AnimatedRig, warpkit.MeshAnimator, read_animated_rig, frame_path: thin wrappers of
// io/animation.h (docs/animation.md), doing per frame exactly what `warpkit animate` does
// (MeshAnimator::write_frame, the one function both call).
#include <cmath>
#include <mutex>

#include "rig_handle.h"
#include "support.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::python {

namespace {

/// What warpkit.AnimatedRig holds: the rig and the JSON text it was parsed from, the form in
/// which warpkit.dask sends it to the workers.
struct AnimatedRigHandle {
  AnimatedRig rig;
  std::string text;
};

std::shared_ptr<AnimatedRigHandle> parse_handle(std::string text, const std::string& source_name) {
  auto h = std::make_shared<AnimatedRigHandle>();
  h->rig = parse_animated_rig(text, source_name);
  h->text = std::move(text);
  return h;
}

/// One mesh bound once to an animated rig (MeshAnimator); a mutex serialises calls from
/// several threads, which share the one binding.
struct AnimatorHandle {
  std::unique_ptr<MeshAnimator> animator;
  std::mutex mutex;
};

void check_fps(double fps) {
  if (!(std::isfinite(fps) && fps > 0))
    throw py::value_error("fps: must be a finite number > 0, got " +
                          py::str(py::float_(fps)).cast<std::string>());
}

/// Issues each collected warning line as a RuntimeWarning (needs the GIL).
void issue_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw py::error_already_set();
}

std::string write_frame(AnimatorHandle& self, long long frame, const std::string& pattern,
                        double fps, const py::object& progress) {
  check_fps(fps);
  const FrameRange range{frame, frame, 1, fps};
  std::vector<std::string> warnings;  // collected without the GIL, issued after
  std::string path;
  PythonRun run(progress);
  try {
    run.call([&] {
      std::lock_guard<std::mutex> lock(self.mutex);
      path = self.animator->write_frame(
          frame, range, pattern, [&](const std::string& m) { warnings.push_back(m); },
          run.options());
    });
  } catch (...) {
    try {
      issue_warnings(warnings);  // what came before the error, as the CLI prints it
    } catch (const py::error_already_set&) {
    }
    throw;
  }
  issue_warnings(warnings);
  return path;
}

}  // namespace

void init_animation(py::module_& m) {
  py::class_<AnimatedRigHandle, std::shared_ptr<AnimatedRigHandle>>(m, "AnimatedRig", R"doc(
A keyframed rig (docs/animation.md): a rig file whose real-valued parameters may be tracks
``{"keys": [[time, value], ...], "interp": ...}``. ``at(time)`` gives the static Rig at a time.

Build one with ``warpkit.read_animated_rig(path)`` or ``AnimatedRig.from_json(text)``; a rig
without tracks is an AnimatedRig too (at every time the same rig).)doc")
      .def_static("from_json", &parse_handle, py::arg("text"), py::arg("source_name") = "<rig>",
                  R"doc(
Parses rig JSON text with tracks. ``source_name`` names it in error messages.

:raises InputError: as ``Rig.from_json``; a malformed track; a track where a value cannot be
    animated (a whole number, a knot, a key position, a string), with the parser's message.)doc")
      .def(
          "at",
          [](const AnimatedRigHandle& self, double time) {
            auto h = std::make_shared<RigHandle>();
            h->rig = self.rig.at(time);
            h->source_name = self.rig.source_name();
            return h;
          },
          py::arg("time"), R"doc(
The static Rig at ``time`` (seconds): every track replaced by its value at that time.

:raises InputError: a value at this time is out of its range (a radius keyed through 0),
    naming the file and the JSON path.)doc")
      .def("to_json", [](const AnimatedRigHandle& self) { return self.text; }, R"doc(
The JSON text the rig was parsed from, tracks included (what ``warpkit.dask`` sends to the
workers); ``AnimatedRig.from_json(rig.to_json(), rig.source_name)`` is the same rig.)doc")
      .def_property_readonly(
          "tracks", [](const AnimatedRigHandle& self) { return self.rig.tracks(); },
          "The JSON paths of the tracks (``deformers[0].rate``) in reading order; [] without tracks.")
      .def_property_readonly(
          "animated", [](const AnimatedRigHandle& self) { return self.rig.animated(); },
          "True when the rig has at least one track.")
      .def_property_readonly(
          "first_key_time", [](const AnimatedRigHandle& self) { return self.rig.first_key_time(); },
          "The earliest key time over all tracks, seconds (0 without tracks).")
      .def_property_readonly(
          "last_key_time", [](const AnimatedRigHandle& self) { return self.rig.last_key_time(); },
          "The latest key time over all tracks, seconds (0 without tracks).")
      .def_property_readonly(
          "source_name", [](const AnimatedRigHandle& self) { return self.rig.source_name(); },
          "The file name used in error messages (the path given to read_animated_rig, or "
          "from_json's source_name).");

  m.def(
      "read_animated_rig",
      [](const std::string& path) {
        std::string text;
        {
          py::gil_scoped_release release;
          try {
            text = read_file(path);
          } catch (const InputError&) {
            read_animated_rig(path);  // throws the CLI's message for a file it cannot read
            throw;
          }
        }
        return parse_handle(std::move(text), path);
      },
      py::arg("path"), R"doc(
Reads a rig file with tracks (JSON, docs/animation.md), as ``warpkit animate`` does.

:raises InputError: the file cannot be read or is malformed (the CLI's message).)doc");

  py::class_<AnimatorHandle>(m, "MeshAnimator", R"doc(
A mesh deformed by an animated rig frame after frame, bound once (io/animation.h): each frame
rebinds a stage only when its bind-time parameters or its input points change, and gives bit
for bit what a fresh bind of the rig at that time gives.)doc")
      .def(py::init([](const std::shared_ptr<AnimatedRigHandle>& rig, const Mesh& mesh,
                       double bind_time, const py::object& progress) {
             auto h = std::make_unique<AnimatorHandle>();
             PythonRun run(progress);
             run.call([&] {
               h->animator = std::make_unique<MeshAnimator>(rig->rig, mesh, bind_time,
                                                            run.options());
             });
             return h;
           }),
           py::arg("rig"), py::arg("mesh"), py::arg("bind_time") = 0.0,
           py::arg("progress") = py::none(), R"doc(
Binds ``rig.at(bind_time)`` (seconds) to a copy of ``mesh``'s vertices.

:raises InputError: the rig at ``bind_time`` is out of range.
:raises KeyboardInterrupt: Ctrl-C cancelled the bind.)doc")
      .def("write_frame", &write_frame, py::arg("frame"), py::arg("pattern"),
           py::arg("fps") = 24.0, py::arg("progress") = py::none(), R"doc(
Writes frame ``frame`` exactly as ``warpkit animate RIG IN PATTERN --fps FPS`` writes it: the
rig at time ``frame / fps``, ``warpkit deform``'s domain check, the mesh deformed through the
one binding, written atomically (a complete file or none) to ``frame_path(pattern, frame)``.

:param pattern: a path with one printf-style frame number (``out/frame_%04d.obj``); the
    extension gives the mesh format.
:returns: the path written.
:raises InputError: a stage undefined on the mesh (``... (at frame F)``; nothing is written),
    a bad pattern or extension; a stage folding the mesh gives a RuntimeWarning, the line
    the CLI prints.
:raises ValueError: ``fps`` not a finite number > 0.)doc")
      .def_property_readonly(
          "rest",
          [](AnimatorHandle& self) { return std::make_shared<Mesh>(self.animator->rest()); },
          "A copy of the rest mesh.");

  m.def("frame_path", &frame_path, py::arg("pattern"), py::arg("frame"), R"doc(
``pattern`` with its frame number formatted as printf would (``frame_%04d.obj``, 7 →
``frame_0007.obj``).

:raises InputError: the pattern does not hold exactly one frame number.)doc");
  m.def(
      "_check_frame_path", [](const std::string& path) { format_from_path(path); },
      py::arg("path"));
}

}  // namespace warpkit::python
