// The extension wam._wam: the core at the top level (bind_core.cpp). The package wam
// (wam/*.py) puts it together.
#include <pybind11/pybind11.h>

namespace wam::python {
void bind_core(pybind11::module_& m);
}  // namespace wam::python

PYBIND11_MODULE(_wam, m) {
  m.doc() = "The WAM-4 hybrid motion/force control core (use the package wam)";
  wam::python::bind_core(m);
}
