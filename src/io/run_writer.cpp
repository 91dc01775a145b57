#include "tentacle/io/run_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "tentacle/io/output_directory.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/sim/monitor.hpp"

namespace tentacle {

namespace {

using json = nlohmann::json;

json channels_json(const Channels& c, int n) {
  json j = json::array();
  for (int i = 0; i < n; ++i) j.push_back(c[i]);
  return j;
}

json phase_json(const Model& m, const PhaseModel& ph, const PhaseDesign* des) {
  const int nc = m.plant.n_channels;
  json p = {{"name", ph.spec.name}, {"t_start", ph.t_start}, {"t_end", ph.t_end}, {"locked", ph.spec.locked}};
  const char* kind = "none";
  if (ph.spec.controller.kind == ControllerKind::kTheorem1) kind = "theorem1";
  if (ph.spec.controller.kind == ControllerKind::kTheorem2) kind = "theorem2";
  p["controller"] = kind;
  p["sensing_begin"] = ph.sensing_begin;
  if (m.has_network)
    p["network"] = {{"Lambda", ph.network.Lambda}, {"chi_bar", ph.network.chi_bar}, {"chi_tip", ph.network.chi_tip},
                    {"G", std::isfinite(ph.network.G) ? json(ph.network.G) : json(nullptr)}};
  if (des == nullptr) return p;
  if (des->kind == ControllerKind::kTheorem1) {
    const auto& t = des->t1;
    p["design_ok"] = t.ok;
    if (!t.ok) p["design_message"] = t.message;
    p["tau_d"] = channels_json(t.gains.tau_d, nc);
    p["wsv_d"] = channels_json(t.gains.wsv_d, nc);
    p["wsv_literal"] = channels_json(t.wsv_lit, nc);
    p["kappa_literal_tip"] = channels_json(t.kappa_lit_tip, nc);
    p["target_kappa"] = channels_json(t.kappa_target, nc);
  } else if (des->kind == ControllerKind::kTheorem2) {
    const auto& t = des->t2;
    p["design_ok"] = t.ok;
    p["tau_d"] = channels_json(t.gains.tau_d, nc);
    p["target_kappa"] = channels_json(t.gains.kappa_d, nc);
    p["active_length"] = t.active_length;
  }
  p["lyapunov_alpha"] = channels_json(des->alpha, nc);
  return p;
}

}  // namespace

RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log) {
  namespace fs = std::filesystem;
  const auto wall0 = std::chrono::steady_clock::now();
  const Model model = compile(spec);  // throws InputError
  OutputDirectory dir(opts.out_dir, opts.force);  // lock, refuse-or-force, staging (io/output_directory.hpp)
  {
    CheckedFile y = dir.open("resolved.yaml");
    y.write(to_yaml(spec));
    y.close();
  }
  Data data = make_data(model);
  Monitor monitor(model);
  CheckedFile ts = dir.open("timeseries.csv"), shapes = dir.open("shapes.csv");
  fmt::memory_buffer buf;
  // headers
  for (std::size_t i = 0; i < monitor.names().size(); ++i)
    fmt::format_to(std::back_inserter(buf), "{}{}", i ? "," : "", monitor.names()[i]);
  buf.push_back('\n');
  ts.write(buf);
  buf.clear();
  fmt::format_to(std::back_inserter(buf), "t,s,theta,q,x,y,z,kappa_theta,kappa_q\n");
  shapes.write(buf);

  // sampling and snapshot step indices
  const double dt = spec.integrator.dt;
  const long long every = spec.output.sample_every > 0 ? std::max(1LL, std::llround(spec.output.sample_every / dt)) : 1;
  std::vector<long long> snap_steps;
  for (double t : spec.output.snapshots) snap_steps.push_back(std::llround(t / dt));
  if (spec.output.snapshot_every > 0) {
    const long long k = std::max(1LL, std::llround(spec.output.snapshot_every / dt));
    for (long long s = 0; s <= model.total_steps; s += k) snap_steps.push_back(s);
  }
  std::sort(snap_steps.begin(), snap_steps.end());
  snap_steps.erase(std::unique(snap_steps.begin(), snap_steps.end()), snap_steps.end());
  std::size_t next_snap = 0;

  std::vector<double> row, last_row;
  std::vector<char> present, last_present;
  Eigen::Matrix<double, Eigen::Dynamic, 8> shape;
  // per-phase performance (summary.json "performance"): the controller's error (theta channel) and |tau_theta|
  const auto column = [&](const std::string& name) {
    const auto& n = monitor.names();
    const auto it = std::find(n.begin(), n.end(), name);
    return it == n.end() ? -1 : static_cast<int>(it - n.begin());
  };
  const int c_wsv = column("wsv_err_theta"), c_kap = column("kappa_err_theta"), c_tau = column("tau_theta");
  const int c_sing = column("singular");
  long long singular_rows = 0;
  double singular_first = -1.0;
  struct PhasePerf {
    std::vector<std::pair<double, double>> err;  // (t, error)
    double peak_tau = 0.0;
  };
  std::vector<PhasePerf> perf(model.phases.size());
  auto record = [&](long long k) {
    if (k % every == 0 || k == model.total_steps) {
      monitor.evaluate(model, data, row, present);
      last_row = row;
      last_present = present;
      if (c_sing >= 0 && row[static_cast<std::size_t>(c_sing)] != 0.0) {
        if (singular_rows++ == 0) singular_first = data.t;
      }
      PhasePerf& pp = perf[static_cast<std::size_t>(std::max(data.phase, 0))];
      pp.peak_tau = std::max(pp.peak_tau, std::abs(row[static_cast<std::size_t>(c_tau)]));
      for (int c : {c_wsv, c_kap})
        if (c >= 0 && present[static_cast<std::size_t>(c)]) pp.err.emplace_back(data.t, row[static_cast<std::size_t>(c)]);
      buf.clear();
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (i) buf.push_back(',');
        if (present[i]) fmt::format_to(std::back_inserter(buf), "{}", row[i] + 0.0);  // + 0.0: no "-0"
      }
      buf.push_back('\n');
      ts.write(buf);
    }
    while (next_snap < snap_steps.size() && snap_steps[next_snap] <= k) {
      if (snap_steps[next_snap] == k) {
        monitor.shape(model, data, shape);
        buf.clear();
        for (int i = 0; i < shape.rows(); ++i) {
          fmt::format_to(std::back_inserter(buf), "{}", data.t);
          for (int c = 0; c < 8; ++c) fmt::format_to(std::back_inserter(buf), ",{}", shape(i, c));
          buf.push_back('\n');
        }
        shapes.write(buf);
      }
      ++next_snap;
    }
  };

  record(0);
  auto last_progress = wall0;
  bool printed = false;
  while (data.status == RunStatus::kRunning) {
    if (opts.stop != nullptr && opts.stop->load(std::memory_order_relaxed)) {
      data.status = RunStatus::kInterrupted;  // at a step boundary: every row written so far is whole
      break;
    }
    step(model, data);
    if (data.status == RunStatus::kRunning || data.status == RunStatus::kFinished) record(data.step);
    if (opts.progress && (data.step & 1023) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - wall0 > std::chrono::seconds(2) && now - last_progress > std::chrono::milliseconds(500)) {
        log << fmt::format("\rtentacle: t = {:.3f} / {:.3f} s ({:.0f}%)", data.t, model.t_end,
                           100.0 * data.t / model.t_end)
            << std::flush;
        last_progress = now;
        printed = true;
      }
    }
  }
  if (printed) log << "\n";
  ts.close();
  shapes.close();

  RunOutcome out;
  out.status = data.status;
  out.t_end = data.t;
  out.steps = data.step;
  out.message = data.status == RunStatus::kFinished      ? "ran to the end"
                : data.status == RunStatus::kInterrupted ? "interrupted by a signal at t = " + format_number(data.t) + " s"
                                                         : data.message;
  out.exit_code = data.status == RunStatus::kFinished ? 0 : 1;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // summary.json: the final state, or after a failure the last recorded (valid) one
  const int nc = model.plant.n_channels;
  if (data.status == RunStatus::kFinished || data.status == RunStatus::kInterrupted)
    monitor.evaluate(model, data, row, present);
  else {
    row = last_row;
    present = last_present;
  }
  json final_j;
  for (std::size_t i = 0; i < row.size(); ++i)
    if (present[i] && std::isfinite(row[i])) final_j[monitor.names()[i]] = row[i];
  json phases = json::array();
  for (std::size_t p = 0; p < model.phases.size(); ++p)
    phases.push_back(phase_json(model, model.phases[p], p < data.designs.size() ? &data.designs[p] : nullptr));
  // performance: final error, settling time (last time the error is farther than 2 % of its total change from its
  // final value), peak |tau_theta| over the recorded rows of each phase
  json performance = json::array();
  for (std::size_t p = 0; p < perf.size(); ++p) {
    const auto& e = perf[p].err;
    json j = {{"phase", model.phases[p].spec.name}, {"peak_abs_tau_theta", perf[p].peak_tau}};
    if (!e.empty()) {
      const double e0 = e.front().second, ef = e.back().second;
      double last = e.front().first;
      for (const auto& [t, v] : e)
        if (std::abs(v - ef) > 0.02 * std::abs(e0 - ef)) last = t;
      j["error"] = c_wsv >= 0 && model.phases[p].spec.controller.kind == ControllerKind::kTheorem1 ? "wsv_err_theta"
                                                                                                   : "kappa_err_theta";
      j["initial_error"] = e0;
      j["final_error"] = ef;
      j["settling_time_2pct"] = last - model.phases[p].t_start;
    }
    performance.push_back(j);
  }
  json sensors = json::array();
  for (double x : spec.sensors.angle_network.positions) sensors.push_back(x);
  json summary = {
      {"status", to_string(data.status)},
      {"message", out.message},
      {"t_end", out.t_end},
      {"steps", out.steps},
      {"wall_seconds", out.wall_seconds},
      {"final",
       {{"tip", {row[4], row[5], row[6]}}, {"kappa_tip", channels_json({row[7], row[8]}, 2)}, {"values", final_j}}},
      {"scenario",
       {{"name", spec.name},
        {"description", spec.description},
        {"dimension", spec.plant.dimension},
        {"length", spec.plant.length},
        {"segments", spec.plant.segments},
        {"sensor_positions", sensors},
        {"cylinder_radius", spec.output.cylinder_radius > 0 ? json(spec.output.cylinder_radius) : json(nullptr)},
        {"phases", phases}}},
      {"diagnostics",
       {{"channels", nc},
        {"nodes", model.plant.n_nodes},
        {"dt", dt},
        {"plant", model.is_chain ? "chain" : "distributed"},
        {"scheme", model.is_chain ? std::string("chain theta-method") : std::string(enum_name(spec.integrator.scheme))}}}};
  summary["performance"] = performance;
  json warnings = json::array();
  if (singular_rows > 0)
    warnings.push_back("singular position: the arm reached the chart singularity sin q = 0 (theta undefined) in " +
                       std::to_string(singular_rows) + " recorded rows, first at t = " + format_number(singular_first) +
                       " s");
  summary["warnings"] = warnings;
  if (data.status != RunStatus::kFinished && data.status != RunStatus::kInterrupted) summary["failed_at"] = data.t_fail;
  CheckedFile js = dir.open("summary.json");
  js.write(summary.dump(2) + "\n");
  js.close();
  dir.publish();  // the whole run appears at once as opts.out_dir
  return out;
}

}  // namespace tentacle
