#include "tentacle/io/run_writer.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include "tentacle/io/checked_file.hpp"
#include "tentacle/io/output_directory.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// shortest round-trip form (fmt's "{}", the same bytes), format string compiled
inline void put_number(fmt::memory_buffer& buf, double x) { fmt::format_to(std::back_inserter(buf), FMT_COMPILE("{}"), x); }
// the same into a char array with room for it (a double takes at most 24 characters)
inline char* put_number(char* p, double x) { return fmt::format_to(p, FMT_COMPILE("{}"), x); }
constexpr std::size_t kMaxNumberChars = 32;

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
  if (ph.spec.controller.kind == ControllerKind::kExternal) kind = "external";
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

struct RunDirectoryWriter::Impl {
  Impl(const ScenarioSpec& s, fs::path d, std::chrono::steady_clock::time_point t0, std::string disp)
      : spec(s), dir(std::move(d)), display(disp.empty() ? dir.string() : std::move(disp)), started(t0) {}
  const ScenarioSpec& spec;
  fs::path dir;
  std::string display;  // DIR as the messages name it
  std::chrono::steady_clock::time_point started;
  std::unique_ptr<Monitor> monitor;
  std::unique_ptr<CheckedFile> ts, shapes;
  [[nodiscard]] std::unique_ptr<CheckedFile> open(const char* name) const {
    return std::make_unique<CheckedFile>(dir / name, (fs::path(display) / name).string());
  }
  fmt::memory_buffer buf;
  std::vector<char> line;  // one timeseries row
  long long every = 1;
  std::vector<long long> snap_steps;
  std::size_t next_snap = 0;
  std::vector<double> row, last_row;
  std::vector<char> present, last_present;
  Eigen::Matrix<double, Eigen::Dynamic, 8> shape;

  void record(const Model& model, const Data& data, long long k) {
    if (k % every == 0 || k == model.total_steps) {
      monitor->evaluate(model, data, row, present);
      last_row = row;  // same sizes after the first row: no allocation
      last_present = present;
      if (ts) {
        line.resize(row.size() * (kMaxNumberChars + 1) + 1);  // sized once
        char* p = line.data();
        for (std::size_t i = 0; i < row.size(); ++i) {
          if (i) *p++ = ',';
          if (present[i]) p = put_number(p, row[i] + 0.0);  // + 0.0: no "-0"
        }
        *p++ = '\n';
        ts->write(std::string_view(line.data(), static_cast<std::size_t>(p - line.data())));
      }
    }
    while (next_snap < snap_steps.size() && snap_steps[next_snap] <= k) {
      if (snap_steps[next_snap] == k) {
        monitor->shape(model, data, shape);
        buf.clear();
        for (int i = 0; i < shape.rows(); ++i) {
          put_number(buf, data.t);
          for (int c = 0; c < 8; ++c) {
            buf.push_back(',');
            put_number(buf, shape(i, c));
          }
          buf.push_back('\n');
        }
        shapes->write(buf);
      }
      ++next_snap;
    }
  }
};

RunDirectoryWriter::RunDirectoryWriter(const ScenarioSpec& spec, fs::path dir, std::chrono::steady_clock::time_point started,
                                       std::string display)
    : impl_(std::make_unique<Impl>(spec, std::move(dir), started, std::move(display))) {}

RunDirectoryWriter::~RunDirectoryWriter() = default;

void RunDirectoryWriter::on_start(const Model& model, const Data& data) {
  Impl& w = *impl_;
  w.monitor = std::make_unique<Monitor>(model);
  if (w.spec.output.timeseries) w.ts = w.open("timeseries.csv");
  w.shapes = w.open("shapes.csv");
  // headers
  const auto& names = w.monitor->names();
  if (w.ts) {
    w.buf.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i) w.buf.push_back(',');
      w.buf.append(std::string_view(names[i]));
    }
    w.buf.push_back('\n');
    w.ts->write(w.buf);
  }
  w.shapes->write(std::string_view("t,s,theta,q,x,y,z,kappa_theta,kappa_q\n"));

  // sampling and snapshot step indices
  const double dt = w.spec.integrator.dt;
  w.every = w.spec.output.sample_every > 0 ? std::max(1LL, std::llround(w.spec.output.sample_every / dt)) : 1;
  for (double t : w.spec.output.snapshots) w.snap_steps.push_back(std::llround(t / dt));
  if (w.spec.output.snapshot_every > 0) {
    const long long k = std::max(1LL, std::llround(w.spec.output.snapshot_every / dt));
    for (long long s = 0; s <= model.total_steps; s += k) w.snap_steps.push_back(s);
  }
  std::sort(w.snap_steps.begin(), w.snap_steps.end());
  w.snap_steps.erase(std::unique(w.snap_steps.begin(), w.snap_steps.end()), w.snap_steps.end());
  w.next_snap = 0;
  w.record(model, data, data.step);
}

void RunDirectoryWriter::on_step(const Model& model, const Data& data) { impl_->record(model, data, data.step); }

void RunDirectoryWriter::on_finish(const Model& model, const Data& data, const RunSummary& s) {
  Impl& w = *impl_;
  const ScenarioSpec& spec = w.spec;
  if (w.ts) w.ts->close();
  w.shapes->close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w.started).count();

  // summary.json: the final state, or after a failure the last recorded (valid) one
  std::vector<double>& row = w.row;
  std::vector<char>& present = w.present;
  const Monitor& monitor = *w.monitor;
  const int nc = model.plant.n_channels;
  if (data.status == RunStatus::kFinished || data.status == RunStatus::kInterrupted)
    w.monitor->evaluate(model, data, row, present);
  else {
    row = w.last_row;
    present = w.last_present;
  }
  json final_j;
  for (std::size_t i = 0; i < row.size(); ++i)
    if (present[i] && std::isfinite(row[i])) final_j[monitor.names()[i]] = row[i];
  json phases = json::array();
  for (std::size_t p = 0; p < model.phases.size(); ++p)
    phases.push_back(phase_json(model, model.phases[p], p < data.designs.size() ? &data.designs[p] : nullptr));
  // performance (sim/run.hpp): per phase, at step resolution
  json performance = json::array();
  for (const PhaseMetrics& pm : s.phases) {
    json j = {{"phase", pm.phase}, {"peak_abs_tau_theta", pm.peak_abs_tau_theta}};
    if (pm.has_error) {
      j["error"] = pm.error;
      j["initial_error"] = pm.initial_error;
      j["final_error"] = pm.final_error;
      j["settling_time_2pct"] = pm.settling_time_2pct;
    }
    performance.push_back(j);
  }
  json sensors = json::array();
  for (double x : spec.sensors.angle_network.positions) sensors.push_back(x);
  json summary = {
      {"status", to_string(data.status)},
      {"message", s.message},
      {"t_end", s.t_end},
      {"steps", s.steps},
      {"wall_seconds", wall},
      {"final",
       {{"tip", {row[4], row[5], row[6]}}, {"kappa_tip", channels_json({row[7], row[8]}, 2)}, {"values", final_j}}},
      {"scenario",
       {{"name", spec.name},
        {"description", spec.description},
        {"dimension", spec.plant.dimension},
        {"length", spec.plant.length},
        {"segments", spec.plant.segments},
        {"sensor_positions", sensors},
        {"cylinder_radius", spec.world.cylinder.radius > 0 ? json(spec.world.cylinder.radius) : json(nullptr)},
        {"phases", phases}}},
      {"diagnostics",
       {{"channels", nc},
        {"nodes", model.plant.n_nodes},
        {"dt", spec.integrator.dt},
        {"plant", model.is_chain ? "chain" : "distributed"},
        {"scheme", model.is_chain ? std::string("chain theta-method") : std::string(enum_name(spec.integrator.scheme))}}}};
  summary["performance"] = performance;
  json warnings = json::array();
  for (int k = 0; k < kWarningKinds; ++k) {
    const auto kind = static_cast<WarningKind>(k);
    const WarningStat& ws = s.warnings[kind];
    if (ws.count == 0) continue;
    warnings.push_back({{"kind", to_string(kind)},
                        {"count", ws.count},
                        {"first_time", ws.first_time},
                        {"worst", ws.worst},
                        {"message", warning_message(kind, ws)}});
  }
  summary["warnings"] = warnings;
  if (data.status != RunStatus::kFinished && data.status != RunStatus::kInterrupted) summary["failed_at"] = data.t_fail;
  write_file_checked(w.dir / "summary.json", summary.dump(2) + "\n", (fs::path(w.display) / "summary.json").string());
}

void write_resolved(const ScenarioSpec& spec, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output directory " + dir.string() + ": " + ec.message());
  write_file_checked(dir / "resolved.yaml", to_yaml(spec));
}

RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Model model = compile(spec);  // throws InputError
  OutputDirectory dir(opts.out_dir, opts.force);  // lock, refuse-or-force, staging (io/output_directory.hpp)
  write_file_checked(dir.staging() / "resolved.yaml", to_yaml(spec), (fs::path(dir.display()) / "resolved.yaml").string());
  Data data = make_data(model);
  RunDirectoryWriter writer(spec, dir.staging(), wall0, dir.display());
  RunObserver* observers[] = {&writer};
  RunControl control;
  control.stop = opts.stop;
  bool printed = false;
  if (opts.progress)
    control.progress = [&](double t, double t_end) {
      log << fmt::format("\rtentacle: t = {:.3f} / {:.3f} s ({:.0f}%)", t, t_end, 100.0 * t / t_end) << std::flush;
      printed = true;
    };
  const RunSummary s = run(model, data, observers, control);
  if (printed) log << "\n";
  dir.publish();  // the whole run appears at once as opts.out_dir

  RunOutcome out;
  out.status = s.status;
  out.t_end = s.t_end;
  out.steps = s.steps;
  out.message = s.message;
  out.exit_code = s.finished() ? 0 : 1;
  for (int k = 0; k < kWarningKinds; ++k)
    if (s.warnings.stat[static_cast<std::size_t>(k)].count > 0)
      out.warnings.push_back(warning_message(static_cast<WarningKind>(k), s.warnings.stat[static_cast<std::size_t>(k)]));
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace tentacle
