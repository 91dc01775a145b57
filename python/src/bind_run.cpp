// Whole runs from Python: tentacle.run (in memory, or into a run directory exactly as the CLI writes it),
// run_many over threads, Python observers of recorded rows and snapshots, progress on sys.stderr, Ctrl-C.
//
// GIL: the loop runs with the GIL released. It is taken back for a Python controller's call, for a Python
// observer at each recorded row or snapshot, for the progress line, and about every 1024 steps to let Python
// handle signals (PyErr_CheckSignals: a KeyboardInterrupt stops the loop at the next step boundary, the run
// ends as `interrupted`, its files are published, then the exception is raised).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <iostream>
#include <optional>
#include <streambuf>
#include <thread>

#include "bindings.hpp"
#include "py_controller.hpp"
#include "tentacle/io/output_error.hpp"
#include "tentacle/io/run_summary.hpp"
#include "tentacle/io/run_writer.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/record_schedule.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle::python {

namespace {

// std::ostream onto Python's sys.stderr (so a notebook shows the progress line)
class PyStderrBuf final : public std::streambuf {
 protected:
  int overflow(int c) override {
    if (c != traits_type::eof()) buf_.push_back(static_cast<char>(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    buf_.append(s, static_cast<std::size_t>(n));
    return n;
  }
  int sync() override {
    if (buf_.empty()) return 0;
    py::gil_scoped_acquire gil;
    py::object err = py::module_::import("sys").attr("stderr");
    err.attr("write")(buf_);
    err.attr("flush")();
    buf_.clear();
    return 0;
  }

 private:
  std::string buf_;
};

// Records what the run directory holds (the same rows: RecordSchedule), hands rows and snapshots to Python
// observers, and lets Python handle signals.
class Recorder final : public RunObserver {
 public:
  /// Made with the GIL held.
  Recorder(const ScenarioSpec& spec, bool keep, const py::list& observers, RunInterrupt& ri)
      : spec_(spec), keep_(keep), observers_(observers), ri_(ri) {}
  ~Recorder() override {
    py::gil_scoped_acquire gil;  // may be destroyed while unwinding without it
    observers_.release().dec_ref();
  }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void on_start(const Model& m, const Data& d) override {
    monitor_ = std::make_unique<Monitor>(m);
    schedule_ = std::make_unique<RecordSchedule>(spec_, m);
    ncol_ = monitor_->names().size();
    if (keep_) {
      const double every = spec_.output.sample_every > 0 ? spec_.output.sample_every / spec_.integrator.dt : 1.0;
      rows_.reserve(static_cast<std::size_t>(static_cast<double>(m.total_steps) / std::max(1.0, every) + 2.0) * ncol_);
    }
    if (!observers_.empty()) {
      py::gil_scoped_acquire gil;
      py::list names;
      for (const auto& n : monitor_->names()) names.append(n);
      call_all("on_start", names);
    }
    record(m, d);
  }
  void on_step(const Model& m, const Data& d) override {
    record(m, d);
    if ((d.step & 1023) == 0) check_signals();
  }
  void on_finish(const Model& m, const Data& d, const RunSummary& s) override {
    if (summary_reads_final_state(d.status)) {
      monitor_->evaluate(m, d, row_, present_);
    } else {
      row_ = last_row_;
      present_ = last_present_;
    }
    if (keep_ && monitor_) summary_json_ = run_summary_json(spec_, m, d, s, monitor_->names(), row_, present_, s.wall_seconds);
  }

  [[nodiscard]] const std::vector<std::string>& names() const { return monitor_->names(); }
  std::vector<double> rows_, shapes_;
  std::size_t ncol_ = 0;
  std::string summary_json_;

 private:
  void check_signals() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) ri_.take_error(py::error_already_set());
  }
  template <class... A>
  void call_all(const char* method, A&&... args) {
    for (py::handle o : observers_) {
      if (!py::hasattr(o, method)) continue;
      try {
        o.attr(method)(std::forward<A>(args)...);
      } catch (py::error_already_set& e) {
        ri_.take_error(std::move(e));  // the run stops at the next step boundary; raised after it
        return;
      }
    }
  }
  void record(const Model& m, const Data& d) {
    if (!keep_ && observers_.empty()) return;  // a run directory without Python observers: the writer records
    const long long k = d.step;
    if (schedule_->row_due(k)) {
      monitor_->evaluate(m, d, row_, present_);
      last_row_ = row_;
      last_present_ = present_;
      for (std::size_t i = 0; i < ncol_; ++i)
        if (!present_[i]) row_[i] = std::nan("");
      if (keep_) rows_.insert(rows_.end(), row_.begin(), row_.end());
      if (!observers_.empty()) {
        py::gil_scoped_acquire gil;
        py::array_t<double> a(static_cast<py::ssize_t>(ncol_));
        std::copy(row_.begin(), row_.end(), a.mutable_data());
        call_all("on_row", d.t, a);
      }
    }
    if (schedule_->snapshot_due(k)) {
      monitor_->shape(m, d, shape_);
      if (keep_)
        for (int i = 0; i < shape_.rows(); ++i) {
          shapes_.push_back(d.t);
          for (int c = 0; c < 8; ++c) shapes_.push_back(shape_(i, c));
        }
      if (!observers_.empty()) {
        py::gil_scoped_acquire gil;
        py::array_t<double> a({static_cast<py::ssize_t>(shape_.rows()), static_cast<py::ssize_t>(8)});
        auto w = a.mutable_unchecked<2>();
        for (int i = 0; i < shape_.rows(); ++i)
          for (int c = 0; c < 8; ++c) w(i, c) = shape_(i, c);
        call_all("on_snapshot", d.t, a);
      }
    }
  }

  const ScenarioSpec& spec_;
  bool keep_;
  py::list observers_;
  RunInterrupt& ri_;
  std::unique_ptr<Monitor> monitor_;
  std::unique_ptr<RecordSchedule> schedule_;
  std::vector<double> row_, last_row_;
  std::vector<char> present_, last_present_;
  Eigen::Matrix<double, Eigen::Dynamic, 8> shape_;
};

// what one run gives back, before Python objects are made (built without the GIL)
struct Outcome {
  RunStatus status = RunStatus::kRunning;
  std::string message, summary_json;
  double t_end = 0.0, wall_seconds = 0.0;
  long long steps = 0;
  std::vector<std::string> columns;
  std::vector<double> rows, shapes;
  bool in_memory = false;
};

// One run, the GIL released by the caller. `controllers` are made from the compiled model with the GIL held.
Outcome run_one(const ScenarioSpec& spec, const std::optional<std::string>& out, bool force, bool progress,
                const py::object& controller, const py::list& observers, RunInterrupt& ri, std::exception_ptr& error) {
  Outcome o;
  try {
    std::shared_ptr<const Model> model;
    std::vector<std::shared_ptr<PyController>> ctrl;
    model = std::make_shared<const Model>(compile(spec));  // C++ only: other threads run meanwhile
    {
      py::gil_scoped_acquire gil;
      ctrl = controllers_for(*model, controller);
      for (auto& c : ctrl)
        if (c) c->set_interrupt(&ri);
    }
    // the recorder: keeps the rows of a run in memory, feeds Python observers, lets Python handle signals
    const bool keep = !out.has_value();
    std::unique_ptr<Recorder> rec;
    {
      py::gil_scoped_acquire gil;
      rec = std::make_unique<Recorder>(spec, keep, observers, ri);
    }
    PyStderrBuf errbuf;
    std::ostream log(&errbuf);
    if (out) {
      RunOptions opts;
      opts.out_dir = *out;
      opts.force = force;
      opts.progress = progress;
      opts.stop = &ri.stop;
      opts.model = model;
      opts.external = raw(ctrl);
      opts.observers.push_back(rec.get());
      const RunOutcome r = run_to_directory(spec, opts, log);
      o.status = r.status;
      o.message = r.message;
      o.t_end = r.t_end;
      o.steps = r.steps;
      o.wall_seconds = r.wall_seconds;
      o.summary_json = r.summary_json;
    } else {
      Data data = make_data(*model, raw(ctrl));
      RunObserver* obs[] = {rec.get()};
      RunControl control;
      control.stop = &ri.stop;
      bool printed = false;
      if (progress)
        control.progress = [&](double t, double t_end) {
          log << "\rtentacle: t = " << format_number(std::round(t * 1000) / 1000) << " / " << format_number(t_end)
              << " s (" << static_cast<int>(100.0 * t / t_end) << "%)" << std::flush;
          printed = true;
        };
      const RunSummary s = run(*model, data, obs, control);
      if (printed) log << "\n" << std::flush;
      o.status = s.status;
      o.message = s.message;
      o.t_end = s.t_end;
      o.steps = s.steps;
      o.wall_seconds = s.wall_seconds;
      o.summary_json = rec->summary_json_;
      o.in_memory = true;
    }
    if (rec) {
      o.columns = rec->names();
      o.rows = std::move(rec->rows_);
      o.shapes = std::move(rec->shapes_);
    }
    py::gil_scoped_acquire gil;
    for (auto& c : ctrl)
      if (c) c->set_interrupt(nullptr);
    ctrl.clear();
    rec.reset();
  } catch (...) {
    error = std::current_exception();
  }
  return o;
}

py::array to_numpy(std::vector<double>&& v, std::size_t ncol) {
  auto* heap = new std::vector<double>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  const auto n = static_cast<py::ssize_t>(ncol == 0 ? 0 : heap->size() / ncol);
  return py::array_t<double>({n, static_cast<py::ssize_t>(ncol)},
                             {static_cast<py::ssize_t>(ncol * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                             heap->data(), owner);
}

py::dict to_python(Outcome&& o) {
  py::dict d;
  d["status"] = o.status;
  d["message"] = o.message;
  d["t_end"] = o.t_end;
  d["steps"] = o.steps;
  d["wall_seconds"] = o.wall_seconds;
  d["summary_json"] = o.summary_json;
  d["columns"] = o.columns;
  d["in_memory"] = o.in_memory;
  const std::size_t nc = o.columns.size();
  d["rows"] = o.in_memory ? py::object(to_numpy(std::move(o.rows), nc)) : py::object(py::none());
  d["shapes"] = o.in_memory ? py::object(to_numpy(std::move(o.shapes), 9)) : py::object(py::none());
  return d;
}

// raises what a worker threw, as Python exceptions (the GIL held)
void rethrow(std::exception_ptr e, const std::string& context) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& ie) {
    raise_scenario_error(ie.diagnostics(), context);
  } catch (const OutputError& oe) {
    std::string msg = oe.what();  // the messages name the command line's option
    if (const auto at = msg.find("use --force"); at != std::string::npos) msg.replace(at, 11, "use force=True");
    PyErr_SetString(PyExc_OSError, msg.c_str());
    throw py::error_already_set();
  }
}

}  // namespace

void bind_run(py::module_& m) {
  m.def(
      "run",
      [](const ScenarioSpec& spec, const std::optional<std::string>& out, bool force, bool progress,
         const py::object& controller, const py::list& observers) {
        RunInterrupt ri;
        std::exception_ptr error;
        Outcome o;
        {
          py::gil_scoped_release nogil;
          o = run_one(spec, out, force, progress, controller, observers, ri, error);
        }
        if (error) {
          ri.rethrow();  // a KeyboardInterrupt that arrived first wins
          rethrow(error, "run");
        }
        py::dict d = to_python(std::move(o));
        if (ri.pending) {
          // the run ended cleanly (interrupted): attach what it produced to the exception
          py::object r = d;
          ri.pending->restore();
          PyObject *type, *value, *tb;
          PyErr_Fetch(&type, &value, &tb);
          PyErr_NormalizeException(&type, &value, &tb);
          if (value) PyObject_SetAttrString(value, "tentacle_result", r.ptr());
          PyErr_Restore(type, value, tb);
          ri.pending.reset();
          throw py::error_already_set();
        }
        return d;
      },
      py::arg("spec"), py::arg("out") = py::none(), py::arg("force") = false, py::arg("progress") = true,
      py::arg("controller") = py::none(), py::arg("observers") = py::list());

  m.def(
      "run_many",
      [](const std::vector<ScenarioSpec>& specs, int threads, std::vector<std::optional<std::string>> outs,
         bool force, py::list controllers) {
        const std::size_t n = specs.size();
        if (!outs.empty() && outs.size() != n)
          throw py::value_error("out: expected one directory per spec (" + std::to_string(n) + "), got " +
                                std::to_string(outs.size()));
        if (!controllers.empty() && controllers.size() != n)
          throw py::value_error("controllers: expected one entry per spec (" + std::to_string(n) + "), got " +
                                std::to_string(controllers.size()));
        for (std::size_t i = 0; i < n; ++i) {  // bad input first, all of a spec's problems at once
          ValidateOptions vo;
          vo.external_controllers = true;
          const Diagnostics d = validate(specs[i], vo);
          if (!d.ok()) raise_scenario_error(d, "specs[" + std::to_string(i) + "]");
        }
        if (threads < 1) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        RunInterrupt ri;
        std::vector<Outcome> res(n);
        std::vector<std::exception_ptr> errors(n);
        std::vector<py::object> ctrl(n);
        for (std::size_t i = 0; i < n; ++i) {
          ctrl[i] = controllers.empty() ? py::none() : py::object(controllers[i]);
          // every spec's controllers match its phases before any run starts
          std::vector<const PhaseSpec*> phases;
          for (const PhaseSpec& p : specs[i].phases) phases.push_back(&p);
          try {
            (void)controllers_for(phases, specs[i].plant.dimension == 3 ? 2 : 1, ctrl[i]);
          } catch (const py::type_error& e) {
            throw py::type_error("specs[" + std::to_string(i) + "]: " + e.what());
          } catch (const py::value_error& e) {
            throw py::value_error("specs[" + std::to_string(i) + "]: " + e.what());
          }
        }
        const py::list no_observers;
        std::atomic<std::size_t> next{0};
        std::size_t done = 0;  // guarded by mu
        std::mutex mu;
        std::condition_variable cv;
        const int nt = std::max(1, std::min<int>(threads, static_cast<int>(n)));
        {
          py::gil_scoped_release nogil;
          auto work = [&] {
            for (std::size_t i; (i = next.fetch_add(1)) < n;) {
              if (!ri.stop.load())
                res[i] = run_one(specs[i], outs.empty() ? std::nullopt : outs[i], force, false, ctrl[i], no_observers,
                                 ri, errors[i]);
              const std::lock_guard<std::mutex> lock(mu);
              if (++done == n) cv.notify_all();
            }
          };
          std::vector<std::thread> pool;
          for (int t = 0; t < nt; ++t) pool.emplace_back(work);
          // the main thread handles signals while the workers run (woken at once when they are done)
          for (;;) {
            {
              std::unique_lock<std::mutex> lock(mu);
              if (cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return done == n; })) break;
            }
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) ri.take_error(py::error_already_set());
          }
          for (auto& t : pool) t.join();
        }
        ri.rethrow();
        for (std::size_t i = 0; i < n; ++i)
          if (errors[i]) rethrow(errors[i], "specs[" + std::to_string(i) + "]");
        py::list out;
        for (auto& o : res) out.append(to_python(std::move(o)));
        return out;
      },
      py::arg("specs"), py::arg("threads") = 0, py::arg("out") = std::vector<std::optional<std::string>>{},
      py::arg("force") = false, py::arg("controllers") = py::list());
}

}  // namespace tentacle::python
