// Sweeps for Python (sweep/*.hpp, docs/sweeps.md): a checked plan and its tasks (each run with the GIL released,
// so threads run tasks in parallel), the CLI's process pool into a sweep directory, the merge of its shards, and
// a journal through which the Python runners write the same directory files as the CLI.
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "tentacle/io/output_error.hpp"
#include "tentacle/sweep/results_table.hpp"
#include "tentacle/sweep/sweep_plan.hpp"
#include "tentacle/sweep/sweep_pool.hpp"
#include "tentacle/sweep/task_runner.hpp"

namespace tentacle::python {

namespace {

using sweep::SweepPlan;

/// A plan as Python holds it: shared (a running task keeps it alive) and with where it came from, so that it
/// pickles (to Dask workers and process pools) as its source, re-read and re-checked there.
struct PlanHandle {
  std::shared_ptr<const SweepPlan> plan;
  bool from_file = true;
  std::string path;                    ///< from_file: the sweep file, absolute
  std::string text, base_dir, stem;    ///< from text: the text, its folder (absolute) and its stem
};

std::string absolute(const std::string& p) {
  return std::filesystem::absolute(p.empty() ? std::filesystem::path(".") : std::filesystem::path(p))
      .lexically_normal()
      .string();
}

// InputError -> ScenarioError (every problem), OutputError -> OSError; anything else as pybind11 translates it
template <class F>
auto translating(const std::string& context, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    raise_scenario_error(e.diagnostics(), context);
  } catch (const OutputError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

PlanHandle load_handle(const std::string& path) {
  PlanHandle h;
  h.path = absolute(path);
  h.plan = translating(path, [&] { return std::make_shared<const SweepPlan>(sweep::load_plan(h.path)); });
  return h;
}

PlanHandle text_handle(const std::string& text, const std::string& base_dir, const std::string& stem) {
  PlanHandle h;
  h.from_file = false;
  h.text = text;
  h.base_dir = absolute(base_dir);
  h.stem = stem;
  h.plan = translating(stem.empty() ? std::string("sweep") : stem, [&] {
    return std::make_shared<const SweepPlan>(sweep::plan_from_text(h.text, h.base_dir, h.stem));
  });
  return h;
}

std::string task_line(const SweepPlan& plan, std::size_t i) {
  if (i >= plan.n_tasks)
    throw py::index_error("task = " + std::to_string(i) + ": must be < n_tasks = " + std::to_string(plan.n_tasks));
  sweep::TaskResult r;
  {
    py::gil_scoped_release nogil;
    r = sweep::run_task(plan, i);
  }
  return sweep::csv_line(r.cells);
}

// the cells of one CSV line (with or without its final LF); ValueError when malformed
std::vector<std::string> cells_of(const std::string& line) {
  std::string_view body(line);
  if (!body.empty() && body.back() == '\n') body.remove_suffix(1);
  std::vector<std::string> cells;
  if (!sweep::parse_csv_line(body, cells)) throw py::value_error("line = " + line + ": not one CSV line");
  return cells;
}

/// The journal of shard 0/1 of a sweep directory, for the Python runners (tentacle/_sweep.py): the directory
/// prepared as the CLI does (sweep.yaml, base.yaml, manifest.json), the tasks already done, and one append per
/// finished task; the merge then writes results.csv.
class PyJournal {
 public:
  PyJournal(const PlanHandle& h, const std::string& dir) : plan_(h.plan) {
    translating(dir, [&] {
      sweep::prepare_directory(dir, *plan_);
      journal_ = std::make_unique<sweep::Journal>(dir, *plan_, sweep::Shard{0, 1});
    });
    for (std::size_t c = 0; c < plan_->columns.size(); ++c)
      if (plan_->columns[c].kind == sweep::Column::Kind::kStatus) status_column_ = static_cast<int>(c);
  }
  py::dict done() const {
    py::dict d;
    if (journal_)
      for (const auto& [task, status] : journal_->done()) d[py::int_(task)] = status;
    return d;
  }
  void append(std::size_t index, const std::string& line, double wall_seconds) {
    if (!journal_) throw py::value_error("the journal is closed");
    if (index >= plan_->n_tasks)
      throw py::index_error("task = " + std::to_string(index) + ": must be < n_tasks = " +
                            std::to_string(plan_->n_tasks));
    sweep::TaskResult r;
    r.index = index;
    r.cells = cells_of(line);
    if (r.cells.size() != plan_->columns.size())
      throw py::value_error("line = " + line + ": " + std::to_string(r.cells.size()) + " cells, the plan has " +
                            std::to_string(plan_->columns.size()) + " columns");
    if (status_column_ >= 0) r.status = r.cells[static_cast<std::size_t>(status_column_)];
    r.wall_seconds = wall_seconds;
    translating("journal", [&] { journal_->append(r); });
  }
  void close() { journal_.reset(); }

 private:
  std::shared_ptr<const SweepPlan> plan_;
  std::unique_ptr<sweep::Journal> journal_;
  int status_column_ = -1;
};

py::dict merge_outcome(const sweep::MergeOutcome& o) {
  py::dict d;
  d["n_tasks"] = o.n_tasks;
  d["present"] = o.present;
  d["missing"] = o.missing;
  d["statuses"] = o.statuses;
  d["written"] = o.written;
  return d;
}

py::dict merge(const std::string& dir) {
  Diagnostics diags;
  sweep::MergeOutcome o;
  translating(dir, [&] {
    py::gil_scoped_release nogil;
    o = sweep::merge_results(dir, diags);
  });
  if (!diags.ok()) raise_scenario_error(diags, "merge " + dir);
  return merge_outcome(o);
}

// The CLI's pool (sweep_pool.hpp) on a thread of its own, the GIL released: the calling thread waits and turns
// Ctrl-C into a stop request (the running tasks finish, the journal stays consistent), then raises it.
py::dict run_pool(const PlanHandle& h, const std::string& out, int jobs, std::pair<std::size_t, std::size_t> shard,
                  bool keep_runs, bool progress) {
  if (jobs < 1) throw py::value_error("jobs = " + std::to_string(jobs) + ": must be >= 1");
  if (shard.second < 1 || shard.first >= shard.second)
    throw py::value_error("shard = (" + std::to_string(shard.first) + ", " + std::to_string(shard.second) +
                          "): must be (i, n) with 0 <= i < n");
  std::atomic<bool> stop{false};
  sweep::SweepOptions options;
  options.out_dir = out;
  options.jobs = jobs;
  options.shard = sweep::Shard{shard.first, shard.second};
  options.keep_runs = keep_runs;
  options.progress = progress;
  options.stop = &stop;
  sweep::SweepOutcome o;
  std::exception_ptr error;
  std::optional<py::error_already_set> interrupt;
  {
    py::gil_scoped_release nogil;
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    std::thread worker([&] {
      try {
        o = sweep::run_sweep(*h.plan, options, std::cerr);
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mu);
      done = true;
      cv.notify_all();
    });
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mu);
        if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
      }
      py::gil_scoped_acquire gil;
      if (!interrupt && PyErr_CheckSignals() != 0) {
        interrupt.emplace();  // fetches the pending exception (KeyboardInterrupt)
        stop.store(true);
      }
    }
    worker.join();
  }
  if (error) translating(out, [&] { std::rethrow_exception(error); });
  if (interrupt) {
    interrupt->restore();
    throw py::error_already_set();
  }
  py::dict d;
  d["shard_tasks"] = o.shard_tasks;
  d["skipped"] = o.skipped;
  d["ran"] = o.ran;
  d["not_finished"] = o.not_finished;
  d["crashed"] = o.crashed;
  d["interrupted"] = o.interrupted;
  d["merged"] = o.merged;
  d["wall_seconds"] = o.wall_seconds;
  return d;
}

}  // namespace

void bind_sweep(py::module_& m) {
  py::class_<PlanHandle>(m, "SweepPlan",
                         "A checked sweep file, expanded into its tasks (docs/sweeps.md). SweepPlan.load(path) or "
                         "SweepPlan.from_text(text, base_dir, stem); raises ScenarioError listing every problem.")
      .def_static("load", &load_handle, py::arg("path"), "Reads and checks a sweep file")
      .def_static("from_text", &text_handle, py::arg("text"), py::arg("base_dir") = "", py::arg("stem") = "sweep",
                  "A sweep from its YAML text: base_dir resolves `base:` (default: the current directory), stem "
                  "names an unnamed sweep")
      .def_property_readonly("n_tasks", [](const PlanHandle& h) { return h.plan->n_tasks; })
      .def_property_readonly("n_grid", [](const PlanHandle& h) { return h.plan->n_grid; })
      .def_property_readonly("n_samples", [](const PlanHandle& h) { return h.plan->n_samples; })
      .def_property_readonly("name", [](const PlanHandle& h) { return h.plan->spec.name; })
      .def_property_readonly("fingerprint", [](const PlanHandle& h) { return h.plan->fingerprint; })
      .def_property_readonly("header", [](const PlanHandle& h) { return h.plan->header(); },
                             "The columns of the results table, in order")
      .def_property_readonly("sweep_text", [](const PlanHandle& h) { return h.plan->sweep_text; })
      .def_property_readonly("path", [](const PlanHandle& h) -> py::object {
        return h.from_file ? py::object(py::str(h.path)) : py::object(py::none());
      }, "The sweep file (absolute), None for a plan from text")
      .def(
          "overrides", [](const PlanHandle& h, std::size_t i) { return h.plan->overrides(i); }, py::arg("task"),
          "Task i's --set overrides over the base scenario, in the order they apply (IndexError past n_tasks)")
      .def(
          "run_task", [](const PlanHandle& h, std::size_t i) { return task_line(*h.plan, i); }, py::arg("task"),
          "Runs task i (the GIL released) and returns its line of results.csv (with its final LF)")
      .def("__len__", [](const PlanHandle& h) { return h.plan->n_tasks; })
      .def("__repr__",
           [](const PlanHandle& h) {
             return "<tentacle.SweepPlan " + h.plan->spec.name + ": " + std::to_string(h.plan->n_tasks) +
                    " tasks, fingerprint " + h.plan->fingerprint + ">";
           })
      .def(py::pickle(
          [](const PlanHandle& h) {
            return h.from_file ? py::make_tuple(true, h.path, h.plan->fingerprint)
                               : py::make_tuple(false, py::make_tuple(h.text, h.base_dir, h.stem),
                                                h.plan->fingerprint);
          },
          [](const py::tuple& t) {
            if (t.size() != 3) throw py::value_error("SweepPlan: bad pickle");
            PlanHandle h = t[0].cast<bool>()
                               ? load_handle(t[1].cast<std::string>())
                               : text_handle(t[1].cast<py::tuple>()[0].cast<std::string>(),
                                             t[1].cast<py::tuple>()[1].cast<std::string>(),
                                             t[1].cast<py::tuple>()[2].cast<std::string>());
            const auto fp = t[2].cast<std::string>();
            if (h.plan->fingerprint != fp)
              throw py::value_error("SweepPlan: the sweep changed since it was pickled (fingerprint " + fp +
                                    ", now " + h.plan->fingerprint + ")");
            return h;
          }));

  py::class_<PyJournal>(m, "SweepJournal", "Shard 0/1's journal of a sweep directory (internal: tentacle.sweep)")
      .def(py::init<const PlanHandle&, const std::string&>(), py::arg("plan"), py::arg("dir"))
      .def("done", &PyJournal::done, "{task: status} of the tasks with a line already")
      .def("append", &PyJournal::append, py::arg("task"), py::arg("line"), py::arg("wall_seconds") = 0.0)
      .def("close", &PyJournal::close);

  m.def("run_sweep", &run_pool, py::arg("plan"), py::arg("out"), py::arg("jobs") = 1,
        py::arg("shard") = std::make_pair<std::size_t, std::size_t>(0, 1), py::arg("keep_runs") = false,
        py::arg("progress") = false, "`tentacle sweep`: shard `shard` of the plan on `jobs` worker processes");
  m.def("merge_sweep", &merge, py::arg("dir"), "`tentacle sweep merge DIR`");
  m.def(
      "csv_line", [](const std::vector<std::string>& cells) { return sweep::csv_line(cells); }, py::arg("cells"),
      "One RFC 4180 line of results.csv (with its final LF)");
}

}  // namespace tentacle::python
