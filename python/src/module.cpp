// tentacle._tentacle: the C++ core for Python (pybind11). The public API is the pure-Python package
// python/tentacle/ (docs/python.md); this module holds the bindings it wraps (bindings.hpp lists the files).
#include "bindings.hpp"

PYBIND11_MODULE(_tentacle, m) {
  m.doc() = "tentacle's C++ core (internal: use the tentacle package)";
  m.attr("__version__") = TENTACLE_VERSION;
  tentacle::python::bind_scenario(m);
  tentacle::python::bind_sim(m);
  tentacle::python::bind_run(m);
  tentacle::python::bind_sweep(m);
}
