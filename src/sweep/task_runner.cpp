#include "tentacle/sweep/task_runner.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "tentacle/control/check_gains.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/io/run_summary.hpp"
#include "tentacle/io/run_writer.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle::sweep {

namespace {

using Kind = Column::Kind;

bool certificate(Kind k) {
  return k == Kind::kCertPrinted || k == Kind::kCertCorrected || k == Kind::kCertGamma || k == Kind::kCertMargin;
}

/// A number cell: shortest round trip, never "-0".
std::string num(double x) { return format_number(x + 0.0); }

/// The status cell of a run's status: "finished" for a run to the end (sim/simulation.hpp calls it "ok").
std::string status_cell(RunStatus s) { return s == RunStatus::kFinished ? std::string("finished") : to_string(s); }

/// What the task needs from the run loop besides its summary: the phases the loop reached, the controller error
/// per step (for `unmodelled`; storage reserved before the first step) and the final Monitor row.
class TaskObserver final : public RunObserver {
 public:
  TaskObserver(bool want_error, std::vector<std::string> final_columns)
      : want_error_(want_error), final_columns_(std::move(final_columns)) {}

  void on_start(const Model& m, const Data& d) override {
    seen_.assign(m.phases.size(), 0);
    if (want_error_) samples_.reserve(static_cast<std::size_t>(m.total_steps) + 2);
    record(m, d);
  }
  void on_step(const Model& m, const Data& d) override { record(m, d); }
  void on_finish(const Model& m, const Data& d, const RunSummary& s) override {
    (void)s;
    if (final_columns_.empty() || !summary_reads_final_state(d.status)) return;
    Monitor monitor(m);
    std::vector<double> row;
    std::vector<char> present;
    monitor.evaluate(m, d, row, present);
    const auto& names = monitor.names();
    for (const auto& c : final_columns_)
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == c && present[i]) final_[c] = num(row[i]);
  }

  struct Sample {
    int phase;
    double t, e;
  };
  [[nodiscard]] bool seen(std::size_t p) const { return p < seen_.size() && seen_[p] != 0; }
  [[nodiscard]] const std::vector<Sample>& samples() const { return samples_; }
  [[nodiscard]] const std::map<std::string, std::string>& final_cells() const { return final_; }

 private:
  void record(const Model& m, const Data& d) {
    if (d.phase >= 0 && static_cast<std::size_t>(d.phase) < seen_.size()) seen_[static_cast<std::size_t>(d.phase)] = 1;
    if (!want_error_) return;
    double e = 0.0;
    if (controller_error(m, d, e)) samples_.push_back({d.phase, d.t, e});
  }
  bool want_error_;
  std::vector<std::string> final_columns_;
  std::vector<char> seen_;
  std::vector<Sample> samples_;
  std::map<std::string, std::string> final_;
};

/// `unmodelled` of phase p (task_runner.hpp): max |dh| / (|e| + |e'|) over the interior steps where |e| + |e'| is at
/// least 1 % of its largest value; false with fewer than 5 steps.
bool unmodelled_bound(const std::vector<TaskObserver::Sample>& all, int p, const ReducedPoles& poles, double& out) {
  std::vector<const TaskObserver::Sample*> s;
  for (const auto& x : all)
    if (x.phase == p) s.push_back(&x);
  if (s.size() < 5) return false;
  std::vector<std::pair<double, double>> sd;  // (|e| + |e'|, |dh|)
  sd.reserve(s.size());
  double smax = 0.0;
  for (std::size_t k = 1; k + 1 < s.size(); ++k) {
    const double h1 = s[k]->t - s[k - 1]->t, h2 = s[k + 1]->t - s[k]->t;
    if (!(h1 > 0.0) || !(h2 > 0.0)) continue;
    const double em = s[k - 1]->e, e0 = s[k]->e, ep = s[k + 1]->e;
    // central differences on a possibly uneven grid (second order)
    const double d1 = (h1 * h1 * ep - h2 * h2 * em + (h2 * h2 - h1 * h1) * e0) / (h1 * h2 * (h1 + h2));
    const double d2 = 2.0 * (h1 * ep - (h1 + h2) * e0 + h2 * em) / (h1 * h2 * (h1 + h2));
    const double dh = poles.mass * d2 + poles.damping * d1 + poles.stiffness * e0;
    const double size = std::abs(e0) + std::abs(d1);
    if (!std::isfinite(size) || !std::isfinite(dh)) continue;
    sd.emplace_back(size, std::abs(dh));
    smax = std::max(smax, size);
  }
  if (sd.empty() || !(smax > 0.0)) return false;
  double m = 0.0;
  for (const auto& [size, dh] : sd)
    if (size >= 0.01 * smax) m = std::max(m, dh / size);
  out = m;
  return true;
}

bool wants(const SweepPlan& plan, bool (*pred)(Kind)) {
  for (const auto& c : plan.columns)
    if (pred(c.kind)) return true;
  return false;
}

/// Fills the cells every row has: task, the parameters (kAxis, kDraw, kSeed in column order), status, message.
void fill_common(const SweepPlan& plan, TaskResult& r, const std::string& message) {
  r.cells.assign(plan.columns.size(), std::string());
  std::vector<std::string> params;
  try {
    params = plan.parameter_cells(r.index);
  } catch (const std::exception&) {
    params.clear();
  }
  std::size_t next = 0;
  for (std::size_t i = 0; i < plan.columns.size(); ++i) {
    const Kind k = plan.columns[i].kind;
    if (k == Kind::kTask) r.cells[i] = std::to_string(r.index);
    else if (k == Kind::kAxis || k == Kind::kDraw || k == Kind::kSeed) {
      if (next < params.size()) r.cells[i] = params[next];
      ++next;
    } else if (k == Kind::kStatus) r.cells[i] = r.status;
    else if (k == Kind::kMessage) r.cells[i] = message;
  }
}

std::string join_problems(const Diagnostics& d) {
  std::string out;
  for (const auto& x : d.items()) {
    if (!out.empty()) out += "; ";
    out += x.to_string();
  }
  return out;
}

/// One line: newlines of a message (an exception's what()) become "; ", so rows stay one line of text.
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n') {
      out += "; ";
      while (i + 1 < s.size() && s[i + 1] == ' ') ++i;
    } else if (s[i] != '\r') out += s[i];
  }
  return out;
}

void run_and_fill(const SweepPlan& plan, const ScenarioSpec& spec, const TaskOptions& options, TaskResult& r) {
  const bool want_cert = wants(plan, certificate);
  bool want_unmodelled = false;
  std::vector<std::string> final_columns;
  for (const auto& c : plan.columns) {
    if (c.kind == Kind::kUnmodelled) want_unmodelled = true;
    if (c.kind == Kind::kFinal) final_columns.push_back(c.final_column);
  }

  // certificates (they do not depend on the run) and the reduced poles of `unmodelled`, per (phase, channel)
  std::map<std::pair<std::size_t, int>, ChannelCheck> checks;
  std::map<std::size_t, ReducedPoles> poles;  // theta channel, per phase
  if (want_cert) {
    // without the gain suggestion for a failing corrected certificate (a synthesis: most of check_gains' time, and
    // no column reads it)
    try {
      CheckGainsResult cg = check_gains(spec, std::nullopt, /*suggest=*/false);
      for (auto& ch : cg.checks) {
        if (ch.target.channel == 0) poles[ch.target.phase_index] = ch.poles;
        checks.emplace(std::make_pair(ch.target.phase_index, ch.target.channel), std::move(ch));
      }
    } catch (const InputError&) {
      checks.clear();  // no certificate for this scenario: the cells stay empty
      poles.clear();
    }
  } else if (want_unmodelled) {
    try {
      for (const auto& t : certificate_targets(spec))
        if (t.channel == 0)
          poles[t.phase_index] = reduced_poles(t.controller == ControllerKind::kTheorem2 ? 2 : 1, t.inputs);
    } catch (const InputError&) {
      poles.clear();
    }
  }

  TaskObserver obs(want_unmodelled, final_columns);
  RunSummary s;
  if (options.run_dir.empty()) {
    const Model model = compile(spec);
    Data data = make_data(model);
    RunObserver* observers[] = {&obs};
    s = run(model, data, observers);
  } else {
    RunOptions ro;
    ro.out_dir = options.run_dir;
    ro.progress = false;
    ro.force = true;
    ro.observers = {&obs};
    std::ostringstream quiet;
    s = run_to_directory(spec, ro, quiet).summary;
  }

  r.status = status_cell(s.status);
  fill_common(plan, r, one_line(s.message));
  int warning_kinds = 0;
  for (const auto& w : s.warnings.stat)
    if (w.count > 0) ++warning_kinds;
  for (std::size_t i = 0; i < plan.columns.size(); ++i) {
    const Column& c = plan.columns[i];
    std::string& cell = r.cells[i];
    const auto p = static_cast<std::size_t>(c.index < 0 ? 0 : c.index);
    switch (c.kind) {
      case Kind::kTEnd: cell = num(s.t_end); break;
      case Kind::kTFail:
        if (!s.finished()) cell = num(s.t_fail);
        break;
      case Kind::kSteps: cell = std::to_string(s.steps); break;
      case Kind::kWarnings: cell = std::to_string(warning_kinds); break;
      case Kind::kInitialError:
      case Kind::kFinalError:
      case Kind::kSettlingTime:
      case Kind::kPeakTorque: {
        if (p >= s.phases.size() || !obs.seen(p)) break;
        const PhaseMetrics& pm = s.phases[p];
        if (c.kind == Kind::kPeakTorque) cell = num(pm.peak_abs_tau_theta);
        else if (pm.has_error)
          cell = num(c.kind == Kind::kInitialError ? pm.initial_error
                     : c.kind == Kind::kFinalError ? pm.final_error
                                                   : pm.settling_time_2pct);
        break;
      }
      case Kind::kUnmodelled: {
        const auto it = poles.find(p);
        double m = 0.0;
        if (it != poles.end() && obs.seen(p) && unmodelled_bound(obs.samples(), c.index, it->second, m)) cell = num(m);
        break;
      }
      case Kind::kCertPrinted:
      case Kind::kCertCorrected:
      case Kind::kCertGamma:
      case Kind::kCertMargin: {
        const auto it = checks.find({p, c.channel});
        if (it == checks.end()) break;
        const ChannelCheck& ch = it->second;
        if (c.kind == Kind::kCertPrinted) cell.assign(1, ch.printed.holds() ? '1' : '0');
        else if (c.kind == Kind::kCertCorrected) cell.assign(1, ch.corrected.holds() ? '1' : '0');
        else if (c.kind == Kind::kCertGamma) {
          if (ch.corrected.holds() && ch.corrected.scan.at.gamma) cell = num(*ch.corrected.scan.at.gamma);
        } else cell = num(ch.corrected.scan.at.closeness());
        break;
      }
      case Kind::kFinal: {
        const auto& f = obs.final_cells();
        const auto it = f.find(c.final_column);
        if (it != f.end()) cell = it->second;
        break;
      }
      default: break;
    }
  }
}

}  // namespace

TaskResult run_task(const SweepPlan& plan, std::size_t index, const TaskOptions& options) {
  if (index >= plan.n_tasks)
    throw std::out_of_range("run_task: task " + std::to_string(index) + " of a sweep of " + std::to_string(plan.n_tasks));
  const auto t0 = std::chrono::steady_clock::now();
  TaskResult r;
  r.index = index;
  try {
    Diagnostics diags;
    const ScenarioSpec spec = parse_scenario(plan.base_text, plan.overrides(index), diags);
    diags.append(validate(spec));
    if (!diags.ok()) {
      r.status = "invalid";
      fill_common(plan, r, join_problems(diags));
    } else {
      run_and_fill(plan, spec, options, r);
    }
  } catch (const InputError& e) {
    r.status = "invalid";  // compile() or make_data() refused the scenario (a design that cannot be made)
    fill_common(plan, r, join_problems(e.diagnostics()));
  } catch (const std::exception& e) {
    r.status = "error";
    fill_common(plan, r, one_line(e.what()));
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

TaskResult crashed_result(const SweepPlan& plan, std::size_t index, const std::string& why) {
  TaskResult r;
  r.index = index;
  r.status = "crashed";
  fill_common(plan, r, one_line(why));
  return r;
}

}  // namespace tentacle::sweep
