// _pmbc: the compiled part of the Python package pmbc (python/pmbc/__init__.py wraps it).
// No state is kept between calls: every run builds its own scenario, engine and random
// stream, so runs in two threads do not interfere, and the GIL is released while they run.
#include "bindings.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"

PYBIND11_MODULE(_pmbc, m) {
  m.doc() = "pmbc's libraries from Python (the compiled part; use the package pmbc).";
  m.attr("__version__") = PMBC_VERSION;
  // The code revision the module was built from (`pmbc --version`'s revision line).
  m.attr("__revision__") = std::string(pmbc::io::Revision());
  pmbc::python::BindErrors(m);
  pmbc::python::BindChemistry(m);
  pmbc::python::BindRun(m);
  pmbc::python::BindEstimation(m);
  pmbc::python::BindStudy(m);
}
