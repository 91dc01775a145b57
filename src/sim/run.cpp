#include "tentacle/sim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "tentacle/core/diagnostics.hpp"

namespace tentacle {

namespace {

// per-phase error histories and torque peaks, storage reserved before the loop
class PhaseTracker {
 public:
  explicit PhaseTracker(const Model& m) : err_(m.phases.size()), peak_(m.phases.size(), 0.0), kind_(m.phases.size(), 0) {
    for (std::size_t p = 0; p < m.phases.size(); ++p)
      err_[p].reserve(static_cast<std::size_t>(std::max<std::int64_t>(m.phases[p].n_steps, 0)) + 2);
  }
  void add(const Model& m, const Data& d) {
    const std::size_t p = static_cast<std::size_t>(std::max(d.phase, 0));
    if (p >= err_.size()) return;
    peak_[p] = std::max(peak_[p], std::abs(applied_torque(m, d)[0]));
    double e = 0.0;
    if (controller_error(m, d, e)) {
      err_[p].emplace_back(d.t, e);
      kind_[p] = d.designs.back().kind == ControllerKind::kTheorem1 ? 1 : 2;
    }
  }
  void fill(const Model& m, std::vector<PhaseMetrics>& out) const {
    out.resize(err_.size());
    for (std::size_t p = 0; p < err_.size(); ++p) {
      PhaseMetrics& pm = out[p];
      pm.phase = m.phases[p].spec.name;
      pm.peak_abs_tau_theta = peak_[p];
      const auto& e = err_[p];
      if (e.empty()) continue;
      pm.has_error = true;
      pm.error = kind_[p] == 1 ? "wsv_err_theta" : "kappa_err_theta";
      const double e0 = e.front().second, ef = e.back().second;
      double last = e.front().first;
      for (const auto& [t, v] : e)
        if (std::abs(v - ef) > 0.02 * std::abs(e0 - ef)) last = t;
      pm.initial_error = e0;
      pm.final_error = ef;
      pm.settling_time_2pct = last - m.phases[p].t_start;
    }
  }

 private:
  std::vector<std::vector<std::pair<double, double>>> err_;  // (t, error)
  std::vector<double> peak_;
  std::vector<int> kind_;  // 1 Theorem 1, 2 Theorem 2
};

}  // namespace

bool controller_error(const Model& m, const Data& d, double& e) {
  if (d.designs.empty()) return false;
  const PhaseDesign& des = d.designs.back();
  const PhaseModel& ph = m.phases[static_cast<std::size_t>(std::max(d.phase, 0))];
  if (des.kind == ControllerKind::kTheorem1 && des.t1.ok && m.has_network) {
    e = des.t1.gains.wsv_d[0] - ph.network.wsv.dot(sample_angles(m, d, 0));
    return true;
  }
  if (des.kind == ControllerKind::kTheorem2 && des.t2.ok) {
    const int src = des.t2.gains.source;
    const double km = src > 0 ? d.readings.film_kappa[static_cast<std::size_t>(src - 1)] : d.readings.kappa_m[0];
    e = des.t2.gains.kappa_d[0] - km;
    return true;
  }
  return false;
}

RunSummary run(const Model& m, Data& d, std::span<RunObserver* const> observers, const RunControl& control) {
  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  PhaseTracker tracker(m);
  RunSummary s;
  // the state the loop starts from
  check_warnings(m, d);
  tracker.add(m, d);
  for (RunObserver* o : observers) o->on_start(m, d);
  if (control.perturbation != nullptr && d.status == RunStatus::kRunning) control.perturbation->apply(m, d);

  const auto after = std::chrono::duration<double>(control.progress_after_seconds);
  const auto every = std::chrono::duration<double>(control.progress_every_seconds);
  auto last_progress = wall0;
  while (d.status == RunStatus::kRunning) {
    if (control.stop != nullptr && control.stop->load(std::memory_order_relaxed)) {
      d.status = RunStatus::kInterrupted;
      d.message = "interrupted at t = " + format_number(d.t) + " s";
      d.t_fail = d.t;
      break;
    }
    step(m, d);
    if (d.status == RunStatus::kRunning || d.status == RunStatus::kFinished) {
      check_warnings(m, d);
      tracker.add(m, d);
      for (RunObserver* o : observers) o->on_step(m, d);
      if (control.perturbation != nullptr && d.status == RunStatus::kRunning) control.perturbation->apply(m, d);
    }
    if (control.progress && (d.step & 1023) == 0) {
      const auto now = clock::now();
      if (now - wall0 > after && now - last_progress > every) {
        control.progress(d.t, m.t_end);
        last_progress = now;
      }
    }
  }

  s.status = d.status;
  s.message = d.status == RunStatus::kFinished ? "ran to the end" : d.message;
  s.t_end = d.t;
  s.steps = d.step;
  s.t_fail = d.t_fail;
  tracker.fill(m, s.phases);
  s.warnings = d.warnings;
  s.wall_seconds = std::chrono::duration<double>(clock::now() - wall0).count();
  for (RunObserver* o : observers) o->on_finish(m, d, s);
  return s;
}

}  // namespace tentacle
