// warpkit.Rig, warpkit.Binding, warpkit.read_rig: thin wrappers of io/rig.h and core/rig.h.
// Stage parameters as Python properties are in python/warpkit/_stages.py, on top of the two
// primitives exposed here: the stage's canonical JSON (serialize_stage) and set_parameter.
#include <algorithm>
#include <chrono>
#include <functional>
#include <mutex>
#include <vector>

#include "rig_handle.h"
#include "support.h"
#include "warpkit/core/binding.h"
#include "warpkit/io/rig.h"

namespace warpkit::python {

namespace {

bool has_bound_stage(const Rig& rig) {
  for (const Stage& s : rig.stages())
    if (s.enabled && dynamic_cast<const BoundDeformer*>(s.warp.get())) return true;
  return false;
}

std::size_t stage_index(const RigHandle& self, py::ssize_t index) {
  const auto n = static_cast<py::ssize_t>(self.rig.size());
  if (index < -n || index >= n)
    throw py::index_error("stage index " + std::to_string(index) + " out of range (the rig has " +
                          std::to_string(n) + " stages)");
  return static_cast<std::size_t>(index < 0 ? index + n : index);
}

/// rig.apply: pure-map rigs through Rig::apply (in place when out is points); rigs with a
/// bound stage through bind + deform, as `warpkit deform` does, so Ctrl-C can stop the bind.
/// A C-contiguous, aligned, writable-if-asked (N, 3) float32 ndarray, or None.
std::optional<py::array_t<float>> contiguous_float32(const py::handle& obj, bool writable) {
  if (!py::isinstance<py::array>(obj)) return std::nullopt;
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (!a.dtype().is(py::dtype::of<float>()) || a.ndim() != 2 || a.shape(1) != 3 ||
      !(a.flags() & py::array::c_style) || (writable && !a.writeable()) ||
      reinterpret_cast<std::uintptr_t>(a.data()) % alignof(float) != 0)
    return std::nullopt;
  return py::reinterpret_borrow<py::array_t<float>>(obj);
}

/// float32 points through a pure-map rig, block by block without the GIL, each block through
/// Rig's float32 apply (a single global warp reads and writes the floats itself, vectorised;
/// other rigs widen each block to float64 once). No whole-array conversion copies.
/// Returns None when the arguments are not plain C-contiguous float32 arrays.
py::object apply_float32_blocks(const Rig& rig, const py::handle& points, const py::object& out,
                                PythonRun& run) {
  const auto in = contiguous_float32(points, false);
  if (!in) return py::none();
  const std::size_t n = static_cast<std::size_t>(in->shape(0));
  py::array_t<float> result;
  if (out.is_none()) {
    result = py::array_t<float>({static_cast<py::ssize_t>(n), py::ssize_t(3)});
  } else {
    const auto o = contiguous_float32(out, true);
    if (!o || static_cast<std::size_t>(o->shape(0)) != n) return py::none();
    result = *o;
    const float* a = in->data();
    const float* b = result.data();
    if (a != b && a < b + 3 * n && b < a + 3 * n) return py::none();  // partly overlapping
  }
  const float* src = in->data();
  float* dst = result.mutable_data();
  run.call([&] {
    constexpr std::size_t kBlock = 1 << 18;  // points per block: 3 MiB of floats
    for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
      const std::size_t m = std::min(kBlock, n - b0);
      rig.apply(points_view(src + 3 * b0, m), points_view(dst + 3 * b0, m));
    }
  });
  return std::move(result);
}

py::object apply(const RigHandle& self, const py::handle& points, const py::object& out,
                 const py::object& progress) {
  if (!has_bound_stage(self.rig)) {
    const Rig rig = self.rig;
    PythonRun run(progress);
    py::object fast = apply_float32_blocks(rig, points, out, run);
    if (!fast.is_none()) return fast;
  }
  PointsArg in = points_arg(points, "points");
  PointsOut result(out, in.count(), in.float32);
  if (result.overlaps_partially(in.data()))
    in.array = in.array.attr("copy")().cast<py::array_t<double, py::array::c_style>>();
  const Rig rig = self.rig;  // a snapshot: another thread may edit the rig meanwhile
  PythonRun run(progress);
  const ConstPointsView p = in.view();
  PointsView o = result.view();
  if (has_bound_stage(rig))
    run.call([&] {
      RigBinding binding = bind(rig, p, run.options());
      deform(rig, binding, o, nullptr, run.options());
    });
  else
    run.call([&] { rig.apply(p, o); });
  return result.finish();
}

/// (N, 3, 3) float64 with J[i, r, c] = ∂D_r/∂p_c from Eigen's column-major Mat3 array.
py::array_t<double> jacobian_array(std::size_t n, const std::function<void(Mat3*)>& fill,
                                   PythonRun& run) {
  py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t(3), py::ssize_t(3)});
  // Mat3 is 9 doubles without padding or alignment demands; fill in place, then transpose
  // each from column-major to the row-major [r, c] numpy indexing.
  static_assert(sizeof(Mat3) == 9 * sizeof(double), "Mat3 must be 9 packed doubles");
  Mat3* j = reinterpret_cast<Mat3*>(out.mutable_data());
  run.call([&] {
    fill(j);
    for (std::size_t i = 0; i < n; ++i) j[i].transposeInPlace();
  });
  return out;
}

/// The bound state of a rig on points: the rig (shared with the Rig object, so edits show)
/// and core/rig.h's RigBinding. A mutex serialises deform calls from several threads.
struct BindingHandle {
  std::shared_ptr<RigHandle> rig;
  RigBinding binding;
  bool float32 = false;  ///< the bound points were float32: deform() returns float32
  std::mutex mutex;
};

py::object binding_deform(BindingHandle& self, const py::object& out, const py::object& progress) {
  PointsOut result(out, self.binding.point_count(), self.float32);
  const Rig rig = self.rig->rig;
  PythonRun run(progress);
  PointsView o = result.view();
  run.call([&] {
    std::lock_guard<std::mutex> lock(self.mutex);
    deform(rig, self.binding, o, nullptr, run.options());
  });
  return result.finish();
}

/// Median milliseconds of `repeat` calls of what rig.apply(points, out) runs in C++ (no
/// numpy checks, no conversion): for bench/python_bench.py, rig.apply's overhead.
double time_apply(const RigHandle& self, const py::handle& points, int repeat) {
  if (repeat < 1) throw py::value_error("repeat: must be >= 1, got " + std::to_string(repeat));
  PointsArg in = points_arg(points, "points");
  if (in.float32) throw py::type_error("points: the C++ timing takes float64 points");
  const Rig rig = self.rig;
  PointMatrix out(in.count(), 3);
  std::vector<double> ms;
  const ConstPointsView p = in.view();
  PythonRun run;
  run.call([&] {
    for (int k = 0; k < repeat; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      PointsView o(out.data(), out.rows(), 3);
      if (has_bound_stage(rig)) {
        RigBinding binding = bind(rig, p, run.options());
        deform(rig, binding, o, nullptr, run.options());
      } else {
        rig.apply(p, o);
      }
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                       .count());
    }
  });
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

void init_rig(py::module_& m) {
  py::class_<RigHandle, std::shared_ptr<RigHandle>> rig(m, "Rig", R"doc(
A rig: an ordered stack of deformer stages applied one after another (docs/rig-format.md).

Build one with ``warpkit.read_rig(path)`` or ``Rig.from_json(text)``; ``len(rig)`` stages,
``rig[i]`` or ``rig["name"]`` a stage whose parameters are properties (``rig["w"].wires[0].radius
= 0.2``), each change validated by the rig parser.)doc");
  rig.def(py::init<>(), "An empty rig (the identity).")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source_name) {
            auto h = std::make_shared<RigHandle>();
            h->rig = parse_rig(text, source_name);
            h->source_name = source_name;
            return h;
          },
          py::arg("text"), py::arg("source_name") = "<rig>", R"doc(
Parses rig JSON text. ``source_name`` names it in error messages.

:raises InputError: malformed JSON, unknown types or fields, bad values (the CLI's message).)doc")
      .def("to_json", [](const RigHandle& self) { return serialize_rig(self.rig); }, R"doc(
The rig as canonical JSON text (docs/rig-format.md, "Canonical form"): read back it deforms bit
for bit as this rig does.)doc")
      .def("__len__", [](const RigHandle& self) { return self.rig.size(); })
      .def_property_readonly(
          "source_name", [](const RigHandle& self) { return self.source_name; },
          "The file name used in error messages (the path given to read_rig, or \"<rig>\").")
      .def(
          "copy",
          [](const RigHandle& self) { return std::make_shared<RigHandle>(self); },
          "An independent copy (editing one leaves the other as it is).")
      .def("_stage_json",
           [](const RigHandle& self, py::ssize_t i) {
             return serialize_stage(self.rig, stage_index(self, i));
           })
      .def("_stage_type",
           [](const RigHandle& self, py::ssize_t i) {
             return self.rig.stage(stage_index(self, i)).warp->type();
           })
      .def("_stage_name",
           [](const RigHandle& self, py::ssize_t i) {
             return self.rig.stage(stage_index(self, i)).name;
           })
      .def("_stage_index",
           [](const RigHandle& self, const std::string& name) -> py::object {
             if (const auto s = self.rig.find(name)) return py::int_(*s);
             return py::none();
           })
      .def(
          "_set_parameter",
          [](RigHandle& self, py::ssize_t i, const std::string& path, const std::string& value) {
            set_parameter(self.rig, stage_index(self, i), path, value, self.source_name);
          },
          py::arg("stage"), py::arg("path"), py::arg("value"))
      .def("apply", &apply, py::arg("points"), py::arg("out") = py::none(),
           py::arg("progress") = py::none(), R"doc(
Deforms points: ``out[i] = D(points[i])``.

:param points: (N, 3) float64 or float32 array, any strides.
:param out: None, or a writable (N, 3) float64/float32 array to write (it may be ``points``);
    no copy is made when it is C-contiguous float64.
:param progress: None or ``callable(fraction, stage)``, called from this thread during binds.
:returns: ``out``, or a new (N, 3) array of the dtype of ``points``.
:raises KeyboardInterrupt: Ctrl-C cancelled it (``out`` then unspecified).)doc")
      .def(
          "jacobian",
          [](const RigHandle& self, const py::handle& points) {
            PointsArg in = points_arg(points, "points");
            const Rig rig = self.rig;
            PythonRun run;
            return jacobian_array(
                in.count(), [&](Mat3* j) { rig.jacobian(in.view(), j); }, run);
          },
          py::arg("points"), R"doc(
Jacobians of the rig: (N, 3, 3) float64 with ``J[i, r, c] = dD_r/dp_c`` at ``points[i]``.

:param points: (N, 3) float64 or float32 array.)doc")
      .def(
          "inverse",
          [](const RigHandle& self, const py::handle& points) {
            PointsArg in = points_arg(points, "points");
            PointsOut out(py::none(), in.count(), in.float32);
            py::array_t<bool> mask(static_cast<py::ssize_t>(in.count()));
            static_assert(sizeof(bool) == sizeof(std::uint8_t), "bool must be one byte");
            auto* has = reinterpret_cast<std::uint8_t*>(mask.mutable_data());
            const Rig rig = self.rig;
            PythonRun run;
            PointsView o = out.view();
            run.call([&] { rig.inverse(in.view(), o, has); });
            return py::make_tuple(out.finish(), mask);
          },
          py::arg("points"), R"doc(
Inverse of the rig: ``(q, has_preimage)`` with q (N, 3) of the dtype of ``points`` and
``has_preimage`` (N,) bool; where False, no preimage exists and the row of q is NaN.)doc")
      .def(
          "bind",
          [](const std::shared_ptr<RigHandle>& self, const py::handle& points,
             const py::object& progress) {
            PointsArg in = points_arg(points, "points");
            auto b = std::make_unique<BindingHandle>();
            b->rig = self;
            b->float32 = in.float32;
            const Rig rig = self->rig;
            PythonRun run(progress);
            run.call([&] { b->binding = bind(rig, in.view(), run.options()); });
            return b;
          },
          py::arg("points"), py::arg("progress") = py::none(), R"doc(
Binds every bound stage (wires, points, surface) once on ``points`` (N, 3) float64/float32.

Returns a Binding whose ``deform()`` re-evaluates the rig after any edit, rebinding only the
stages whose bind-time parameters or input changed. Releases the GIL; Ctrl-C cancels it
(KeyboardInterrupt) within a block of points.)doc");

  py::class_<BindingHandle>(m, "Binding", R"doc(
The bound state of a rig on a set of points (``rig.bind(points)``): bind once, deform many.)doc")
      .def("deform", &binding_deform, py::arg("out") = py::none(), py::arg("progress") = py::none(),
           R"doc(
The rig's current deformation of the bound points.

:param out: None, or a writable (N, 3) float64/float32 array (no copy when C-contiguous float64).
:returns: ``out``, or a new (N, 3) array of the dtype of the bound points.)doc")
      .def(
          "jacobian",
          [](BindingHandle& self) {
            const Rig rig = self.rig->rig;
            PythonRun run;
            PointMatrix moved(self.binding.point_count(), 3);
            return jacobian_array(
                self.binding.point_count(),
                [&](Mat3* j) {
                  std::lock_guard<std::mutex> lock(self.mutex);
                  deform(rig, self.binding, PointsView(moved.data(), moved.rows(), 3), j);
                },
                run);
          },
          "Jacobians of the rig at the bound points: (N, 3, 3) float64, J[i, r, c] = dD_r/dp_c.")
      .def_property_readonly(
          "rebound_stages",
          [](const BindingHandle& self) { return self.binding.rebound; },
          "Indices of the stages bound or rebound by the last bind() or deform() call.")
      .def_property_readonly(
          "rest",
          [](const BindingHandle& self) {
            py::array_t<double> a({static_cast<py::ssize_t>(self.binding.point_count()),
                                   py::ssize_t(3)});
            std::copy(self.binding.rest.data(),
                      self.binding.rest.data() + 3 * self.binding.point_count(), a.mutable_data());
            return a;
          },
          "A copy of the bound points, (N, 3) float64.")
      .def_property_readonly(
          "rig", [](const BindingHandle& self) { return self.rig; }, "The rig it deforms by.")
      .def("__len__", [](const BindingHandle& self) { return self.binding.point_count(); });

  m.def(
      "read_rig",
      [](const std::string& path) {
        auto h = std::make_shared<RigHandle>();
        h->rig = read_rig(path);
        h->source_name = path;
        return h;
      },
      py::arg("path"), R"doc(
Reads a rig file (JSON, docs/rig-format.md).

:raises InputError: the file cannot be read or is malformed (the CLI's message).)doc");
  m.def("_time_apply", &time_apply, py::arg("rig"), py::arg("points"), py::arg("repeat") = 5);
}

}  // namespace warpkit::python
