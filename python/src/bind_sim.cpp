// Model and Data for Python (MuJoCo's conventions): tentacle.compile(spec) -> Model; model.make_data() -> Data;
// tentacle.step(model, data, nstep) with the GIL released; read-only NumPy views of the state that a Data keeps
// alive; get_state/set_state; copy and reset; a batch rollout over threads.
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <span>
#include <stdexcept>
#include <thread>

#include "bindings.hpp"
#include "py_controller.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/sim/monitor.hpp"
#include "views.hpp"

namespace tentacle::python {

void bind_readings(py::module_& m);

struct ShapeCache {
  explicit ShapeCache(const Model& m) : monitor(m) {}
  Monitor monitor;
  Eigen::Matrix<double, Eigen::Dynamic, 8> shape;
  std::vector<double> row;
  std::vector<char> present;
};

DataHandle::DataHandle(std::shared_ptr<const Model> m, Data d, std::vector<std::shared_ptr<PyController>> c)
    : model(std::move(m)), data(std::move(d)), controllers(std::move(c)), external(raw(controllers)) {}
DataHandle::~DataHandle() = default;

ExternalControllers raw(const std::vector<std::shared_ptr<PyController>>& c) {
  ExternalControllers out;
  for (const auto& p : c) out.push_back(p.get());
  return out;
}

std::vector<std::shared_ptr<PyController>> controllers_for(const Model& m, const py::object& controller) {
  std::vector<const PhaseSpec*> phases;
  for (const PhaseModel& p : m.phases) phases.push_back(&p.spec);
  return controllers_for(phases, m.plant.n_channels, controller);
}

std::vector<std::shared_ptr<PyController>> controllers_for(const std::vector<const PhaseSpec*>& phase_specs, int nc,
                                                           const py::object& controller) {
  const std::size_t n = phase_specs.size();
  std::vector<bool> ext(n);
  bool any = false;
  for (std::size_t p = 0; p < n; ++p) any |= (ext[p] = phase_specs[p]->controller.kind == ControllerKind::kExternal);
  std::vector<std::shared_ptr<PyController>> out;
  auto phase_list = [&] {
    std::string s;
    for (std::size_t p = 0; p < n; ++p)
      if (ext[p]) s += (s.empty() ? "'" : ", '") + phase_specs[p]->name + "'";
    return s;
  };
  if (controller.is_none()) {
    if (any)
      throw py::value_error("controller: the phases " + phase_list() +
                            " have controller.kind = external: expected a tentacle.Controller for them, got None");
    return out;
  }
  out.resize(n);
  if (py::isinstance<py::dict>(controller)) {
    const py::dict d = controller;
    for (auto item : d) {
      const std::string name = py::str(item.first);
      std::size_t p = 0;
      while (p < n && phase_specs[p]->name != name) ++p;
      if (p == n) throw py::value_error("controller: no phase is named '" + name + "'");
      if (!ext[p])
        throw py::value_error("controller: phase '" + name +
                              "' has a built-in controller: expected controller.kind = external for a Python one");
      out[p] = std::make_shared<PyController>(py::reinterpret_borrow<py::object>(item.second), nc);
    }
  } else if (py::isinstance<py::list>(controller) || py::isinstance<py::tuple>(controller)) {
    const py::sequence s = controller;
    if (s.size() != n)
      throw py::value_error("controller: expected one entry per phase (" + std::to_string(n) + "), got " +
                            std::to_string(s.size()));
    for (std::size_t p = 0; p < n; ++p) {
      if (s[p].is_none()) continue;
      if (!ext[p])
        throw py::value_error("controller[" + std::to_string(p) + "]: phase '" + phase_specs[p]->name +
                              "' has a built-in controller: expected None (or controller.kind = external)");
      out[p] = std::make_shared<PyController>(py::reinterpret_borrow<py::object>(s[p]), nc);
    }
  } else {
    if (!any)
      throw py::value_error("controller: given, but no phase has controller.kind = external (set controller.kind: "
                            "external and controller.rate_hz, the rate it is called at)");
    auto c = std::make_shared<PyController>(controller, nc);
    for (std::size_t p = 0; p < n; ++p)
      if (ext[p]) out[p] = c;
  }
  for (std::size_t p = 0; p < n; ++p)
    if (ext[p] && !out[p])
      throw py::value_error("controller: phase '" + phase_specs[p]->name +
                            "' has controller.kind = external: expected a tentacle.Controller for it, got none");
  return out;
}

namespace {

const Model& model_of(const DataHandle& h) { return *h.model; }

void check_pair(const ModelHandle& m, const DataHandle& d) {
  if (m.model.get() != d.model.get())
    throw py::value_error("data: expected a Data made by this model (model.make_data()), got one made by another "
                          "model");
}

Data make_checked(const Model& m, const ExternalControllers& ext) {
  try {
    return make_data(m, ext);
  } catch (const InputError& e) {
    raise_scenario_error(e.diagnostics(), "make_data");
  }
}

std::shared_ptr<DataHandle> new_data(const ModelHandle& mh, const py::object& controller) {
  auto ctrl = controllers_for(*mh.model, controller);
  Data d = make_checked(*mh.model, raw(ctrl));
  return std::make_shared<DataHandle>(mh.model, std::move(d), std::move(ctrl));
}

// Marks a data busy for one step or rollout: another thread stepping it at the same time raises.
class BusyGuard {
 public:
  explicit BusyGuard(DataHandle& h) : h_(h) {
    if (h_.busy.exchange(true))
      throw std::runtime_error("data: in use by another step or rollout (a Data steps on one thread at a time; "
                               "data.copy() gives another)");
  }
  ~BusyGuard() { h_.busy.store(false); }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  DataHandle& h_;
};

// The data's Python controllers report a KeyboardInterrupt to `ri` while the guard lives.
class InterruptScope {
 public:
  InterruptScope(DataHandle& h, RunInterrupt& ri) : h_(h) {
    for (auto& c : h_.controllers)
      if (c) c->set_interrupt(&ri);
  }
  ~InterruptScope() {
    for (auto& c : h_.controllers)
      if (c) c->set_interrupt(nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  DataHandle& h_;
};

// Lets Python handle signals (the GIL taken for it): a KeyboardInterrupt asks the loop to stop.
void check_signals(RunInterrupt& ri) {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) ri.take_error(py::error_already_set());
}

// steps with the GIL released, letting Python handle signals about every 1024 steps; a KeyboardInterrupt (Ctrl-C,
// or raised in a Python controller) stops between steps and is raised
RunStatus step_n(const Model& m, DataHandle& h, long long nstep) {
  BusyGuard busy(h);
  RunInterrupt ri;
  RunStatus s = h.data.status;
  {
    InterruptScope scope(h, ri);
    py::gil_scoped_release nogil;
    for (long long i = 0; i < nstep && !ri.stop.load(std::memory_order_relaxed); ++i) {
      s = step(m, h.data);
      if (s != RunStatus::kRunning) break;
      if ((i & 1023) == 1023) check_signals(ri);
    }
  }
  ri.rethrow();
  return s;
}

// A chain-only view property: a read-only view of what `part` selects of the chain's data; None on the
// distributed plant.
template <class Part>
auto chain_view(Part part) {
  return [part](py::object self) -> py::object {
    auto& h = self.cast<DataHandle&>();
    if (!h.model->is_chain) return py::none();
    const std::span<const double> v = part(h.data.chain);
    return readonly_view(v.data(), static_cast<py::ssize_t>(v.size()), self);
  };
}

py::array copy_array(const double* p, py::ssize_t n) {
  py::array_t<double> a(n);
  std::copy(p, p + n, a.mutable_data());
  return a;
}

ShapeCache& shape_of(DataHandle& h) {
  if (!h.shape) h.shape = std::make_unique<ShapeCache>(*h.model);
  h.shape->monitor.shape(*h.model, h.data, h.shape->shape);
  return *h.shape;
}

py::array shape_columns(DataHandle& h, int first, int count) {
  ShapeCache& c = shape_of(h);
  const auto rows = static_cast<py::ssize_t>(c.shape.rows());
  py::array_t<double> a({rows, static_cast<py::ssize_t>(count)});
  auto w = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (int j = 0; j < count; ++j) w(i, j) = c.shape(i, first + j);
  return a;
}

}  // namespace

void bind_sim(py::module_& m) {
  bind_readings(m);

  py::enum_<RunStatus> status(m, "Status", "The state of a run (sim/simulation.hpp RunStatus); str() gives the name "
                                    "summary.json uses");
  status.value("running", RunStatus::kRunning)
      .value("finished", RunStatus::kFinished)
      .value("non_finite", RunStatus::kNonFinite)
      .value("diverged", RunStatus::kDiverged)
      .value("design_failed", RunStatus::kDesignFailed)
      .value("solver_failed", RunStatus::kSolverFailed)
      .value("interrupted", RunStatus::kInterrupted)
      .value("controller_failed", RunStatus::kControllerFailed);
  // str(): the name summary.json uses ("finished"), not "Status.finished"
  status.attr("__str__") = py::cpp_function([](RunStatus s) { return std::string(to_string(s)); }, py::is_method(status));

  py::class_<ModelHandle, std::shared_ptr<ModelHandle>>(m, "Model", R"doc(A compiled scenario: immutable.

Made by tentacle.compile(spec); make_data() gives a Data to step. Attributes (all read-only):
  plant         "distributed" (the PDE (3.1)) or "chain" (the vertebra chain)
  dimension     2 (planar, theta only) or 3 (theta and q)
  n_channels    1 (2-D) or 2 (3-D): the torque channels (theta, q)
  n_nodes       grid nodes of the distributed model (the chain's design model on a chain run)
  n_samples     angle samples the sensors read: n_nodes, or the chain's vertebrae
  n_sensors     angle network sensors (0 when disabled)
  n_films       thick-film sensors (chain: one per segment; else 0)
  dt            integrator step, s
  total_steps   steps of the whole run
  t_end         s, end time of the last phase
  state_size    length of get_state() (see Data.get_state)
  phases        list of dicts: name, t_start, t_end [s], first_step, n_steps, controller, locked
  spec_yaml     the resolved scenario the model was compiled from (resolved.yaml)
)doc")
      .def_property_readonly("plant", [](const ModelHandle& h) { return h.model->is_chain ? "chain" : "distributed"; }, "\"distributed\" (the PDE (3.1)) or \"chain\" (the vertebra chain)")
      .def_property_readonly("dimension", [](const ModelHandle& h) { return h.model->spec.plant.dimension; }, "2 (planar, theta only) or 3 (theta and q)")
      .def_property_readonly("n_channels", [](const ModelHandle& h) { return h.model->plant.n_channels; }, "torque channels: 1 (2-D, theta) or 2 (3-D, theta and q)")
      .def_property_readonly("n_nodes", [](const ModelHandle& h) { return h.model->plant.n_nodes; }, "grid nodes of the distributed model (on a chain run, of the controllers' design model)")
      .def_property_readonly("n_samples",
                             [](const ModelHandle& h) { return h.model->is_chain ? h.model->chain.n_links : h.model->plant.n_nodes; }, "angle samples the sensors read: n_nodes, or the chain's vertebrae")
      .def_property_readonly("n_sensors", [](const ModelHandle& h) { return h.model->n_sensors; }, "angle network sensors (0 when disabled)")
      .def_property_readonly("n_films", [](const ModelHandle& h) { return h.model->n_films; }, "thick-film curvature sensors (the chain: one per segment; else 0)")
      .def_property_readonly("dt", [](const ModelHandle& h) { return h.model->spec.integrator.dt; }, "integrator step, s")
      .def_property_readonly("total_steps", [](const ModelHandle& h) { return h.model->total_steps; }, "integrator steps of the whole run")
      .def_property_readonly("t_end", [](const ModelHandle& h) { return h.model->t_end; }, "end time of the last phase, s")
      .def_property_readonly("state_size", [](const ModelHandle& h) { return state_size(*h.model); }, "length of Data.get_state()")
      .def_property_readonly("spec_yaml", [](const ModelHandle& h) { return to_yaml(h.model->spec); }, "the resolved scenario the model was compiled from (resolved.yaml)")
      .def_property_readonly("phases",
                             [](const ModelHandle& h) {
                               py::list l;
                               for (const PhaseModel& p : h.model->phases) {
                                 py::dict d;
                                 d["name"] = p.spec.name;
                                 d["t_start"] = p.t_start;
                                 d["t_end"] = p.t_end;
                                 d["first_step"] = p.first_step;
                                 d["n_steps"] = p.n_steps;
                                 d["controller"] = std::string(enum_name(p.spec.controller.kind));
                                 d["locked"] = p.spec.locked;
                                 l.append(d);
                               }
                               return l;
                             }, "per phase: name, t_start and t_end (s), first_step, n_steps, controller kind, locked segments")
      .def("make_data", &new_data, py::arg("controller") = py::none(), R"doc(A fresh Data at t = 0.

controller: None, a tentacle.Controller used by every phase with controller.kind = external, a list with one
entry per phase (None for the others) or a dict {phase name: controller}. The data keep it and call it at the
phase's controller.rate_hz. Raises ValueError when the controllers do not match the phases.)doc")
      .def("__repr__", [](const ModelHandle& h) {
        return "<tentacle.Model " + std::string(h.model->is_chain ? "chain" : "distributed") + ", " +
               std::to_string(h.model->spec.plant.dimension) + "-D, " + std::to_string(h.model->plant.n_nodes) +
               " nodes, " + std::to_string(h.model->phases.size()) + " phases, t_end " + format_number(h.model->t_end) +
               " s>";
      });

  m.def(
      "compile",
      [](const ScenarioSpec& s) {
        try {
          auto h = std::make_shared<ModelHandle>();
          h->model = std::make_shared<const Model>(compile(s));
          return h;
        } catch (const InputError& e) {
          raise_scenario_error(e.diagnostics(), "compile");
        }
      },
      py::arg("spec"));

  py::class_<DataHandle, std::shared_ptr<DataHandle>>(m, "Data", R"doc(Everything that changes along a run.

Views (read-only NumPy arrays without a copy, live: they follow the data as it steps, and keep it alive):
  theta, q            (n_samples,), rad: the angles the sensors read (distributed: node angles omega(s_i) of
                      (2.1); chain: vertebra angles); q = pi/2 on a 2-D arm
  theta_rate, q_rate  (n_samples,), rad/s: their rates
  tau_cmd             (2,), N m: the held command of the sampled controller (theta, q)
  readings            tentacle.Readings: what the controller sees (delivered, after the sampling model)
  exact               tentacle.Readings: the ideal readings of the current state
  joint_q, joint_v    chain only: joint angles (n_dof,), rad, and rates, rad/s
  pressure            chain only: segment pressures (n_segments,), Pa
Computed when read (a new array each time):
  positions           (n_samples, 3), m: backbone points r(s) in the world frame ((2.2); chain: vertebra points)
  curvature           (n_samples, 2), rad/m: omega_s per channel (theta, q)
  shape               (n_samples, 8): s, theta, q, x, y, z, kappa_theta, kappa_q (a shapes.csv snapshot)
  tau                 (n_channels,), N m: the torque applied at the arm's end now (chain: what the actuator
                      delivers)
  values()            dict: the timeseries.csv columns at the current state (docs/outputs.md)
Scalars: t (s), step (steps taken), phase (index), status (tentacle.Status), message, t_fail (s), warnings.
Writes go through set_state().)doc")
      .def_property_readonly("t", [](const DataHandle& h) { return h.data.t; }, "time of the data, s")
      .def_property_readonly("step", [](const DataHandle& h) { return h.data.step; }, "integrator steps taken")
      .def_property_readonly("phase", [](const DataHandle& h) { return h.data.phase; }, "index of the current phase")
      .def_property_readonly("phase_name",
                             [](const DataHandle& h) {
                               return h.data.phase >= 0 ? h.model->phases[static_cast<std::size_t>(h.data.phase)].spec.name
                                                        : std::string();
                             }, "name of the current phase")
      .def_property_readonly("status", [](const DataHandle& h) { return h.data.status; }, "tentacle.Status of the run (running until it ends or fails)")
      .def_property_readonly("message", [](const DataHandle& h) { return h.data.message; }, "why the run stopped (a failure), else empty")
      .def_property_readonly("t_fail", [](const DataHandle& h) { return h.data.t_fail; }, "time of the failure, s")
      .def_property_readonly("warnings",
                             [](const DataHandle& h) {
                               py::list l;
                               for (int k = 0; k < kWarningKinds; ++k) {
                                 const WarningStat& w = h.data.warnings.stat[static_cast<std::size_t>(k)];
                                 if (w.count > 0) l.append(warning_message(static_cast<WarningKind>(k), w));
                               }
                               return l;
                             }, "runtime warnings so far (sim/warnings.hpp), as messages")
      .def_property_readonly(
          "theta", [](py::object self) { auto& h = self.cast<DataHandle&>(); return readonly_view(sample_angles(model_of(h), h.data, 0), self); }, "(n_samples,) rad, read-only live view: the theta angles the sensors read (node angles of (2.1), or vertebra angles)")
      .def_property_readonly(
          "q", [](py::object self) { auto& h = self.cast<DataHandle&>(); return readonly_view(sample_angles(model_of(h), h.data, 1), self); }, "(n_samples,) rad, read-only live view: the q angles (pi/2 on a 2-D arm)")
      .def_property_readonly(
          "theta_rate", [](py::object self) { auto& h = self.cast<DataHandle&>(); return readonly_view(sample_rates(model_of(h), h.data, 0), self); }, "(n_samples,) rad/s, read-only live view: d theta / dt")
      .def_property_readonly(
          "q_rate", [](py::object self) { auto& h = self.cast<DataHandle&>(); return readonly_view(sample_rates(model_of(h), h.data, 1), self); }, "(n_samples,) rad/s, read-only live view: d q / dt")
      .def_property_readonly("tau_cmd",
                             [](py::object self) {
                               auto& h = self.cast<DataHandle&>();
                               return readonly_view(h.data.tau_cmd.data(), 2, self);
                             }, "(2,) N m, read-only live view: the sampled controller's held command (theta, q)")
      .def_property_readonly("readings",
                             [](py::object self) {
                               auto& h = self.cast<DataHandle&>();
                               return readings_view(h.data.readings, h.model->plant.n_channels, self);
                             }, "tentacle.Readings (live views): what the controller sees, after the sampling model")
      .def_property_readonly("exact",
                             [](py::object self) {
                               auto& h = self.cast<DataHandle&>();
                               return readings_view(h.data.exact, h.model->plant.n_channels, self);
                             }, "tentacle.Readings (live views): the ideal readings of the current state")
      .def_property_readonly("joint_q", chain_view([](const ChainData& c) { return std::span<const double>(c.q.data(), c.q.size()); }), "chain: (n_dof,) rad, read-only live view of the joint angles; None on the distributed plant")
      .def_property_readonly("joint_v", chain_view([](const ChainData& c) { return std::span<const double>(c.v.data(), c.v.size()); }), "chain: (n_dof,) rad/s, read-only live view of the joint rates; None on the distributed plant")
      .def_property_readonly("pressure", chain_view([](const ChainData& c) { return std::span<const double>(c.pressure); }), "chain: (n_segments,) Pa, read-only live view of the lock pressures; None on the distributed plant")
      .def_property_readonly("positions", [](DataHandle& h) { return shape_columns(h, 3, 3); }, "(n_samples, 3) m, a new array: backbone points r(s) of (2.2) in the world frame")
      .def_property_readonly("curvature", [](DataHandle& h) { return shape_columns(h, 6, 2); }, "(n_samples, 2) rad/m, a new array: omega_s per channel (theta, q)")
      .def_property_readonly("shape", [](DataHandle& h) { return shape_columns(h, 0, 8); }, "(n_samples, 8), a new array: s, theta, q, x, y, z, kappa_theta, kappa_q (a shapes.csv snapshot)")
      .def_property_readonly("tau",
                             [](const DataHandle& h) {
                               const Channels c = applied_torque(*h.model, h.data);
                               return copy_array(c.data(), h.model->plant.n_channels);
                             }, "(n_channels,) N m, a new array: the torque applied at the arm's end now (chain: what the tendons deliver)")
      .def("values",
           [](DataHandle& h) {
             if (!h.shape) h.shape = std::make_unique<ShapeCache>(*h.model);
             ShapeCache& c = *h.shape;
             c.monitor.evaluate(*h.model, h.data, c.row, c.present);
             py::dict d;
             for (std::size_t i = 0; i < c.row.size(); ++i)
               d[py::str(c.monitor.names()[i])] = c.present[i] ? c.row[i] : std::nan("");
             return d;
           },
           "The timeseries.csv columns at the current state, {name: value} (NaN where a column does not apply)")
      .def("get_state",
           [](const DataHandle& h) {
             const std::vector<double> s = get_state(*h.model, h.data);
             return copy_array(s.data(), static_cast<py::ssize_t>(s.size()));
           },
           R"doc(The state as a new flat array (sim/simulation.hpp):
distributed: per channel (theta, then q) w (n_nodes, rad) then v (n_nodes, rad/s);
chain: joint angles (n_dof, rad), joint rates (n_dof, rad/s), segment pressures (n_segments, Pa), motor
currents (2, A). Size model.state_size.)doc")
      .def("set_state",
           [](DataHandle& h, const py::object& x) {
             py::array_t<double, py::array::c_style | py::array::forcecast> a;
             try {
               a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
             } catch (...) {
             }
             if (!a) {
               PyErr_Clear();
               throw py::type_error("set_state: expected a float array of shape (" +
                                    std::to_string(state_size(*h.model)) + ",), got " +
                                    py::type::of(x).attr("__name__").cast<std::string>());
             }
             if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != state_size(*h.model)) {
               std::string got = "(";
               for (py::ssize_t i = 0; i < a.ndim(); ++i) {
                 if (i > 0) got += ", ";
                 got += std::to_string(a.shape(i));
               }
               throw py::value_error("set_state: expected shape (" + std::to_string(state_size(*h.model)) +
                                     ",), got " + got + (a.ndim() == 1 ? ",)" : ")"));
             }
             for (py::ssize_t i = 0; i < a.shape(0); ++i)
               if (!std::isfinite(a.at(i)))
                 throw py::value_error("set_state: expected finite values, got " + format_number(a.at(i)) +
                                       " at index " + std::to_string(i));
             set_state(*h.model, h.data, std::span<const double>(a.data(), static_cast<std::size_t>(a.shape(0))));
           },
           py::arg("state"),
           "Sets the state (the layout of get_state); the sensors are re-read, SBDF2 restarts (sim/simulation.hpp)")
      .def("copy",
           [](const DataHandle& h) {
             // the Python controllers are deep-copied with the data: a branch keeps its own controller state
             py::object deepcopy = py::module_::import("copy").attr("deepcopy");
             std::vector<std::shared_ptr<PyController>> ctrl(h.controllers.size());
             py::dict memo;
             for (std::size_t p = 0; p < h.controllers.size(); ++p)
               if (h.controllers[p])
                 ctrl[p] = std::make_shared<PyController>(deepcopy(h.controllers[p]->object(), memo),
                                                          h.model->plant.n_channels);
             auto out = std::make_shared<DataHandle>(h.model, Data(h.data), std::move(ctrl));
             if (!out->controllers.empty()) rebind_external(*out->model, out->data, out->external);
             return out;
           },
           "A deep copy that continues the run on its own (Python controllers deep-copied too)")
      .def("__copy__", [](py::object self) { return self.attr("copy")(); })
      .def("__deepcopy__", [](py::object self, py::object) { return self.attr("copy")(); })
      .def("reset",
           [](DataHandle& h) {
             std::vector<PyObject*> done;  // one controller over several phases is reset once
             for (auto& c : h.controllers)
               if (c && std::find(done.begin(), done.end(), c->object().ptr()) == done.end()) {
                 done.push_back(c->object().ptr());
                 if (py::hasattr(c->object(), "reset")) c->object().attr("reset")();
               }
             const Data fresh = make_checked(*h.model, h.external);
             h.data = fresh;  // a copy into the same buffers: views stay valid
           },
           "Back to t = 0 (controllers' reset() called first, when they have one)")
      .def_property_readonly("model", [](const DataHandle& h) {
        auto mh = std::make_shared<ModelHandle>();
        mh->model = h.model;
        return mh;
      }, "the tentacle.Model this data was made by")
      .def("__repr__", [](const DataHandle& h) {
        return "<tentacle.Data t=" + format_number(h.data.t) + " s, step " + std::to_string(h.data.step) + ", " +
               to_string(h.data.status) + ">";
      });

  m.def(
      "step",
      [](const ModelHandle& mh, DataHandle& h, long long nstep) {
        check_pair(mh, h);
        if (nstep < 1) throw py::value_error("nstep: expected >= 1, got " + std::to_string(nstep));
        return step_n(*mh.model, h, nstep);
      },
      py::arg("model"), py::arg("data"), py::arg("nstep") = 1,
      R"doc(Advances data by nstep integrator steps of model.dt (sense, control on readings, integrate; stops early
when the run ends or fails). Returns the tentacle.Status after the last step. The GIL is released while C++ runs.)doc");

  m.def(
      "rollout",
      [](const ModelHandle& mh, const std::vector<std::shared_ptr<DataHandle>>& datas, long long nstep, int threads) {
        for (const auto& d : datas) {
          if (!d) throw py::type_error("rollout: expected Data entries, got None");
          check_pair(mh, *d);
        }
        if (nstep < 1) throw py::value_error("nstep: expected >= 1, got " + std::to_string(nstep));
        for (std::size_t i = 0; i < datas.size(); ++i)
          for (std::size_t j = 0; j < i; ++j)
            if (datas[i].get() == datas[j].get())
              throw py::value_error("rollout: datas[" + std::to_string(j) + "] and datas[" + std::to_string(i) +
                                    "] are the same Data: expected distinct ones (data.copy())");
        if (threads < 1) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        std::vector<std::unique_ptr<BusyGuard>> busy;
        for (const auto& d : datas) busy.push_back(std::make_unique<BusyGuard>(*d));
        RunInterrupt ri;
        std::vector<std::unique_ptr<InterruptScope>> scopes;
        for (const auto& d : datas) scopes.push_back(std::make_unique<InterruptScope>(*d, ri));
        std::vector<RunStatus> out(datas.size());
        {
          py::gil_scoped_release nogil;
          std::atomic<std::size_t> next{0};
          std::size_t done = 0;  // guarded by mu
          std::mutex mu;
          std::condition_variable cv;
          auto work = [&] {
            for (std::size_t i; (i = next.fetch_add(1)) < datas.size();) {
              RunStatus s = datas[i]->data.status;
              for (long long k = 0; k < nstep && !ri.stop.load(std::memory_order_relaxed); ++k)
                if ((s = step(*mh.model, datas[i]->data)) != RunStatus::kRunning) break;
              out[i] = s;
              const std::lock_guard<std::mutex> lock(mu);
              if (++done == datas.size()) cv.notify_all();
            }
          };
          std::vector<std::thread> pool;
          const int n = std::max(1, std::min<int>(threads, static_cast<int>(datas.size())));
          for (int t = 0; t < n && !datas.empty(); ++t) pool.emplace_back(work);
          // the main thread handles signals meanwhile (a Ctrl-C stops every data between steps)
          for (;;) {
            {
              std::unique_lock<std::mutex> lock(mu);
              if (cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return done == datas.size(); })) break;
            }
            check_signals(ri);
          }
          for (auto& t : pool) t.join();
        }
        scopes.clear();
        ri.rethrow();
        return out;
      },
      py::arg("model"), py::arg("datas"), py::arg("nstep"), py::arg("threads") = 0,
      "Steps every data nstep steps on `threads` threads (0: one per core), the GIL released; returns their statuses");
}

}  // namespace tentacle::python
