// The extension wam._wam: the core at the top level (bind_core.cpp), the simulator as _wam.sim
// (bind_sim.cpp), the puck protocol as _wam.can (bind_can.cpp). The package wam (wam/*.py)
// puts them together.
#include <pybind11/pybind11.h>

namespace wam::python {
void bind_core(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
void bind_can(pybind11::module_& m);
}  // namespace wam::python

PYBIND11_MODULE(_wam, m) {
  m.doc() = "The WAM-4 hybrid motion/force control core, its simulator and its CAN protocol (use the package wam)";
  wam::python::bind_core(m);
  pybind11::module_ sim = m.def_submodule("sim", "wam-sim in-process");
  wam::python::bind_sim(sim);
  pybind11::module_ can = m.def_submodule("can", "the Barrett puck protocol");
  wam::python::bind_can(can);
}
