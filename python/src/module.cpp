// The compiled part of the Python package `warpkit` (python/warpkit/__init__.py re-exports it).
#include "support.h"

PYBIND11_MODULE(_warpkit, m) {
  m.doc() = "warpkit's C++ library (space warps, rigs, lossless meshes) for Python and numpy";
  m.attr("__version__") = WARPKIT_VERSION;
  warpkit::python::register_errors(m);
  warpkit::python::init_rig(m);
  warpkit::python::init_mesh(m);
  warpkit::python::init_animation(m);
#ifdef WARPKIT_PYTHON_RENDER
  warpkit::python::init_render(m);
#endif
}
