// magadcs._core: the compiled part of the Python module magadcs (docs/python.md). The Python
// package around it (python/magadcs/) adds the docstrings, broadcasting and result objects.
#include "bind.hpp"
#include "magadcs/version.hpp"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "magadcs compiled core (use the package magadcs, not this module)";
  // magadcs::Error as magadcs.Error: its message is the C++ what(), the command line's message
  // without "error: " (FILE:LINE: key: cause where there is one).
  py::register_exception<magadcs::Error>(m, "Error", PyExc_Exception);
  py::module_ field = m.def_submodule("field");
  py::module_ orbit = m.def_submodule("orbit");
  py::module_ attitude = m.def_submodule("attitude");
  magadcs::python::bind_field(field);
  magadcs::python::bind_orbit(orbit);
  magadcs::python::bind_attitude(attitude);
  magadcs::python::bind_scenario(m);
  m.attr("__version__") = magadcs::kVersion;
}
