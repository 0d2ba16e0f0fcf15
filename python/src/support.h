#pragma once
// Shared pieces of the binding (python/src): numpy point arrays in and out, the RunOptions
// through which Ctrl-C and a Python progress callback cancel a long call, and the Python
// exceptions warpkit's C++ errors become. No geometry here: every call goes to the library.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <optional>

#include "warpkit/core/run_options.h"
#include "warpkit/core/types.h"

namespace warpkit::python {

namespace py = pybind11;

/// An (N, 3) float64 or float32 argument as contiguous float64 points: a view of the caller's
/// array when it is C-contiguous float64, else a converted copy (held here).
struct PointsArg {
  py::array_t<double, py::array::c_style> array;  ///< the caller's array or the copy
  bool float32 = false;                           ///< the caller's dtype was float32
  std::size_t count() const { return static_cast<std::size_t>(array.shape(0)); }
  const double* data() const { return array.data(); }
  ConstPointsView view() const { return points_view(data(), count()); }
};

/// Checks and converts `obj`, named `name` in messages.
/// \throw py::type_error for a dtype other than float64/float32; py::value_error for a shape
/// other than (N, 3).
PointsArg points_arg(const py::handle& obj, const char* name);

/// Where a call writes N points: straight into `out` when it is C-contiguous float64 (the
/// result then is `out` itself), else into a float64 buffer copied into `out` (or into a new
/// array of the input's dtype) by finish().
class PointsOut {
 public:
  /// `out` None: a new array of dtype float32 when `float32`, else float64.
  /// \throw py::type_error / py::value_error naming "out" for a wrong dtype, shape or a
  /// read-only array.
  PointsOut(const py::object& out, std::size_t count, bool float32);
  /// The float64 buffer to write (may be the caller's `out`).
  PointsView view() { return points_view(data_, count_); }
  double* data() { return data_; }
  /// Whether the buffer overlaps [begin, begin + 3·count doubles) without being it exactly.
  bool overlaps_partially(const double* begin) const;
  /// Copies the buffer where it belongs and returns the result array. Needs the GIL.
  py::object finish();

 private:
  py::object result_;                   ///< the array handed back
  py::array_t<double> buffer_;          ///< float64 work buffer when result_ cannot be written
  double* data_ = nullptr;
  std::size_t count_ = 0;
  bool direct_ = false;
};

/// RunOptions for one long call made without the GIL: its progress callback (called by the
/// library from the calling thread only, progress.h) takes the GIL, calls the user's progress
/// callable if any and PyErr_CheckSignals(); a raised exception (KeyboardInterrupt from Ctrl-C,
/// or the callable's own) sets the cancel flag, and call() rethrows it once the library has
/// stopped with Cancelled.
class PythonRun {
 public:
  explicit PythonRun(py::object progress = py::none());
  const RunOptions& options() const { return options_; }
  /// Runs f() without the GIL; rethrows a Python exception caught by the progress callback.
  template <class F>
  void call(F&& f) {
    try {
      py::gil_scoped_release release;
      f();
    } catch (const Cancelled&) {
      rethrow_caught();
      throw;
    }
    rethrow_caught();
  }

 private:
  void rethrow_caught();
  std::atomic<bool> cancel_{false};
  py::object progress_;
  std::shared_ptr<py::error_already_set> caught_;
  RunOptions options_;
};

/// Registers the exception translation (InputError → warpkit.InputError and so on).
void register_errors(py::module_& m);

void init_rig(py::module_& m);
void init_mesh(py::module_& m);
void init_animation(py::module_& m);
void init_render(py::module_& m);

}  // namespace warpkit::python
