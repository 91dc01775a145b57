#include "tentacle/io/run_summary.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tentacle/scenario/enum_names.hpp"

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

bool summary_reads_final_state(RunStatus status) {
  return status == RunStatus::kFinished || status == RunStatus::kInterrupted ||
         status == RunStatus::kControllerFailed;
}

std::string run_summary_json(const ScenarioSpec& spec, const Model& model, const Data& data, const RunSummary& s,
                             const std::vector<std::string>& names, const std::vector<double>& row,
                             const std::vector<char>& present, double wall) {
  if (row.size() != names.size() || present.size() != names.size() || names.size() < 9)
    throw std::invalid_argument("run_summary_json: expected names, row and present of one size >= 9, got " +
                                std::to_string(names.size()) + ", " + std::to_string(row.size()) + " and " +
                                std::to_string(present.size()));
  const int nc = model.plant.n_channels;
  json final_j;
  for (std::size_t i = 0; i < row.size(); ++i)
    if (present[i] && std::isfinite(row[i])) final_j[names[i]] = row[i];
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
  if (model.is_chain && model.chain.n_objects > 0) {  // contact per object at the end (docs/contact.md)
    json contact = json::array();
    int o = -1;
    for (std::size_t i = 0; i < spec.world.objects.size(); ++i) {
      const WorldObjectSpec& ob = spec.world.objects[i];
      if (!ob.contact) continue;
      ++o;
      double force = 0.0, friction = 0.0, length = 0.0;
      json touching = json::array();
      for (int v = 0; v < model.chain.n_links; ++v) {
        const ContactSample& c = data.chain.contacts[static_cast<std::size_t>(v * model.chain.n_objects + o)];
        force += c.normal;
        friction += c.tangential;
        if (c.normal > 0.0) length += model.chain.spacing, touching.push_back(v);
      }
      contact.push_back({{"name", ob.name.empty() ? "object" + std::to_string(i) : ob.name},
                         {"kind", enum_name(ob.kind)},
                         {"grasp_force", force},
                         {"friction_force", friction},
                         {"contact_length", length},
                         {"vertebrae", touching}});
    }
    summary["contact"] = contact;
  }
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
  return summary.dump(2) + "\n";
}

}  // namespace tentacle
