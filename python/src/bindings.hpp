#pragma once
// Shared declarations of the tentacle._tentacle extension (pybind11). One binding concept per file:
//   bind_scenario.cpp  scenario specs: parse, --set, to_yaml/to_dict, the field tree, validate, check-gains
//   bind_sim.cpp       Model, Data (NumPy views), step, rollout
//   py_controller.*    a Python object as a tentacle::Controller (the seam of control/controller.hpp)
//   bind_run.cpp       run (in memory or into a run directory), run_many, Python observers
//   bind_sweep.cpp     sweeps: the plan and its tasks, the CLI's pool, the merge, the journal of the Python runners
// The public API is the pure-Python package python/tentacle/ (docs/python.md).
#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::python {

namespace py = pybind11;

void bind_scenario(py::module_& m);
void bind_sim(py::module_& m);
void bind_run(py::module_& m);
void bind_sweep(py::module_& m);

/// Problems as a Python list of (field, value, rule) tuples.
py::list problems_list(const std::vector<Diagnostic>& items);

class PyController;

/// A compiled model as Python holds it: shared, so every Data keeps its model alive.
struct ModelHandle {
  std::shared_ptr<const Model> model;
};

/// A Data with the model it was made for and the Python controllers it calls (kept alive here).
struct DataHandle {
  std::shared_ptr<const Model> model;
  Data data;
  std::vector<std::shared_ptr<PyController>> controllers;  ///< one per phase (null where not external)
  ExternalControllers external;                           ///< raw pointers of `controllers`
  /// Buffers of the quantities computed when read (positions, curvature): (n_samples x 8), see Monitor::shape
  std::unique_ptr<struct ShapeCache> shape;
  /// Set while a step or rollout advances the data (the GIL released): a second one at the same time raises.
  std::atomic<bool> busy{false};
  DataHandle(std::shared_ptr<const Model> m, Data d, std::vector<std::shared_ptr<PyController>> c);
  DataHandle(const DataHandle&) = delete;
  DataHandle& operator=(const DataHandle&) = delete;
  ~DataHandle();
};

/// The controllers argument (None, one controller for every external phase, a list per phase, or a dict by phase
/// name) as one adapter per phase; raises ValueError/TypeError with expected vs got.
std::vector<std::shared_ptr<PyController>> controllers_for(const Model& m, const py::object& controller);
/// The same on a scenario's phases (before compiling: run_many checks every spec first); n_channels 1 or 2.
std::vector<std::shared_ptr<PyController>> controllers_for(const std::vector<const PhaseSpec*>& phases, int n_channels,
                                                           const py::object& controller);
ExternalControllers raw(const std::vector<std::shared_ptr<PyController>>& c);

/// Raises tentacle.ScenarioError (python/tentacle/_errors.py) carrying `d`'s problems.
[[noreturn]] void raise_scenario_error(const Diagnostics& d, const std::string& context);

}  // namespace tentacle::python
