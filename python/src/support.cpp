#include "support.h"

#include <cstring>
#include <string>

#include "warpkit/core/errors.h"

namespace warpkit::python {

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d) s += ", ";
    s += std::to_string(a.shape(d));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

/// 0 for float64, 1 for float32; throws TypeError naming `name` otherwise.
bool is_float32(const py::array& a, const char* name) {
  if (a.dtype().is(py::dtype::of<double>())) return false;
  if (a.dtype().is(py::dtype::of<float>())) return true;
  // dtype equality beyond identity (e.g. a non-native byte order '>f8' is not accepted).
  if (a.dtype().equal(py::dtype::of<double>())) return false;
  if (a.dtype().equal(py::dtype::of<float>())) return true;
  throw py::type_error(std::string(name) + ": expected a float64 or float32 array, got dtype " +
                       dtype_text(a));
}

void check_shape(const py::array& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(name) + ": expected an (N, 3) array, got shape " +
                          shape_text(a));
}

}  // namespace

PointsArg points_arg(const py::handle& obj, const char* name) {
  if (obj.is_none()) throw py::type_error(std::string(name) + ": expected an (N, 3) array, got None");
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + ": expected an (N, 3) array, got " +
                         py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  }
  PointsArg arg;
  arg.float32 = is_float32(a, name);
  check_shape(a, name);
  // A view of a C-contiguous float64 array, a converted copy otherwise (any strides, float32).
  arg.array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!arg.array) throw py::error_already_set();
  return arg;
}

PointsOut::PointsOut(const py::object& out, std::size_t count, bool float32) : count_(count) {
  const auto n = static_cast<py::ssize_t>(count);
  if (out.is_none()) {
    if (float32) {
      result_ = py::array_t<float>({n, py::ssize_t(3)});
      buffer_ = py::array_t<double>({n, py::ssize_t(3)});
      data_ = buffer_.mutable_data();
    } else {
      auto a = py::array_t<double>({n, py::ssize_t(3)});
      data_ = a.mutable_data();
      result_ = std::move(a);
      direct_ = true;
    }
    return;
  }
  if (!py::isinstance<py::array>(out))
    throw py::type_error("out: expected a numpy array, got " +
                         py::str(py::type::handle_of(out).attr("__name__")).cast<std::string>());
  py::array a = py::reinterpret_borrow<py::array>(out);
  const bool out32 = is_float32(a, "out");
  check_shape(a, "out");
  if (a.shape(0) != n)
    throw py::value_error("out: expected " + std::to_string(count) + " rows (one per point), got " +
                          std::to_string(a.shape(0)));
  if (!a.writeable()) throw py::value_error("out: the array is read-only");
  result_ = a;
  const bool contiguous = (a.flags() & py::array::c_style) != 0;
  if (!out32 && contiguous && (reinterpret_cast<std::uintptr_t>(a.data()) % alignof(double)) == 0) {
    data_ = static_cast<double*>(a.mutable_data());
    direct_ = true;
  } else {
    buffer_ = py::array_t<double>({n, py::ssize_t(3)});
    data_ = buffer_.mutable_data();
  }
}

bool PointsOut::overlaps_partially(const double* begin) const {
  const double* end = begin + 3 * count_;
  const double* mine_end = data_ + 3 * count_;
  return begin != data_ && begin < mine_end && data_ < end;
}

py::object PointsOut::finish() {
  if (!direct_) py::module_::import("numpy").attr("copyto")(result_, buffer_, "same_kind");
  return result_;
}

PythonRun::PythonRun(py::object progress) : progress_(std::move(progress)) {
  options_.cancel = &cancel_;
  options_.progress = [this](double fraction, const char* stage) {
    if (caught_) return;
    py::gil_scoped_acquire gil;
    try {
      if (!progress_.is_none()) progress_(fraction, stage);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      caught_ = std::make_shared<py::error_already_set>(std::move(e));
      cancel_.store(true);
    }
  };
}

void PythonRun::rethrow_caught() {
  if (caught_) {
    std::shared_ptr<py::error_already_set> e = std::move(caught_);
    throw py::error_already_set(std::move(*e));
  }
}

void register_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object errors = py::module_::import("warpkit._errors");
      // location(): "12" (a line), "byte 40", a JSON path, or "" (the whole file).
      const std::string& where = e.location();
      py::object line = py::none(), byte = py::none(), path = py::none();
      if (!where.empty() && where.find_first_not_of("0123456789") == std::string::npos)
        line = py::int_(std::stoull(where));
      else if (where.rfind("byte ", 0) == 0)
        byte = py::int_(std::stoull(where.substr(5)));
      else if (!where.empty())
        path = py::str(where);
      py::object error = errors.attr("InputError")(e.what(), py::arg("file") = e.file(),
                                                   py::arg("line") = line, py::arg("path") = path,
                                                   py::arg("byte") = byte,
                                                   py::arg("reason") = e.message());
      PyErr_SetObject(error.get_type().ptr(), error.ptr());
    } catch (const LossError& e) {
      PyErr_SetString(py::module_::import("warpkit._errors").attr("LossError").ptr(), e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(py::module_::import("warpkit._errors").attr("Cancelled").ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(py::module_::import("warpkit._errors").attr("Error").ptr(), e.what());
    }
  });
}

}  // namespace warpkit::python
