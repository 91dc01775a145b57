// tentacle rig serve | rig control: the simulated rig and the control runtime (docs/rig.md).
#include "cmd_rig.hpp"

#include <iostream>

#include "cli_common.hpp"
#include "signals.hpp"
#include "tentacle/io/output_error.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/rig/control_runtime.hpp"
#include "tentacle/rig/frame_mapping.hpp"
#include "tentacle/rig/rig_scenario.hpp"
#include "tentacle/rig/sim_rig.hpp"
#include "tentacle/rig/udp_link.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle::cli {
namespace {

// the scenario with its overrides, the rig's rules and the scenario's rules: every problem at once
std::optional<ScenarioSpec> load_rig_scenario(const std::string& path, const std::vector<std::string>& sets,
                                              double rate, Diagnostics& diags, int& period_steps) {
  Diagnostics read;
  ScenarioSpec spec = path.empty() ? parse_scenario(default_scenario_yaml(), sets, read)
                                   : load_scenario_file(path, sets, read);
  diags.append(read);
  if (read.ok()) period_steps = rig::prepare_rig_scenario(spec, rate, diags);
  diags.append(validate(spec));
  return spec;
}

bool report(const Diagnostics& diags, const std::string& what) {
  if (!diags.ok()) {
    std::cerr << "invalid " << what << ":\n";
    for (const auto& d : diags.items()) std::cerr << "  " << d.to_string() << "\n";
    std::cerr << diags.warnings_to_string();
    return false;
  }
  std::cerr << diags.warnings_to_string();
  return true;
}

}  // namespace

int rig_serve_command(const RigServeArgs& a) {
  Diagnostics diags;
  rig::SimRigOptions o;
  if (!a.faults.empty()) {
    // the valid keys are checked against the mode too (every problem at once): a second parse keeps them
    if (!rig::parse_faults(a.faults, o.faults, diags)) {
      Diagnostics ignored;
      std::string valid;
      for (std::size_t b = 0; b <= a.faults.size();) {
        const std::size_t e = std::min(a.faults.find(',', b), a.faults.size());
        const std::string item = a.faults.substr(b, e - b);
        rig::FaultSpec one;
        Diagnostics d1;
        if (rig::parse_faults(item, one, d1)) valid += (valid.empty() ? "" : ",") + item;
        b = e + 1;
      }
      if (!valid.empty()) rig::parse_faults(valid, o.faults, ignored);
    }
  }
  if (a.port < 0 || a.port > 65535) diags.add("--port", std::to_string(a.port), "must be in 0..65535 (0: any free port)");
  // in lockstep the faults' clock is the simulated time, which stands still while the rig waits for a command
  if (a.lockstep && o.faults.delay > 0)
    diags.add("--faults.delay", format_number(o.faults.delay), "needs --realtime (in lockstep the rig's time stands "
                                                               "still while it waits: a delayed frame never leaves)");
  if (a.lockstep && o.faults.jitter > 0)
    diags.add("--faults.jitter", format_number(o.faults.jitter), "needs --realtime (in lockstep the rig's time stands "
                                                                 "still while it waits: a delayed frame never leaves)");
  if (a.lockstep && o.faults.outage_at >= 0)
    diags.add("--faults.outage", format_number(o.faults.outage_at) + ":" + format_number(o.faults.outage_for),
              "needs --realtime (in lockstep the rig's time stands still while it waits: the outage would not end)");
  int period_steps = 0;
  const auto spec = load_rig_scenario(a.scenario, a.sets, a.rate, diags, period_steps);
  if (!report(diags, "rig serve input" + (a.scenario.empty() ? std::string() : " (" + a.scenario + ")")))
    return kExitInvalid;
  o.port = a.port;
  o.lockstep = a.lockstep;
  o.out_dir = a.out_dir;
  o.force = a.force;
  o.hello_timeout = a.wait;
  o.stop = &install_stop_handlers();
  o.on_listening = [&](int port) {
    std::cout << "tentacle rig serve: " << spec->name << " (" << (a.lockstep ? "lockstep" : "real time") << ", "
              << 1.0 / (period_steps * spec->integrator.dt) << " Hz) listening on udp://0.0.0.0:" << port << std::endl;
  };
  rig::SimRigOutcome r;
  try {
    r = rig::serve_sim_rig(*spec, period_steps, o, std::cerr);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const OutputError*>(&e) != nullptr || dynamic_cast<const InputError*>(&e) != nullptr) throw;
    std::cerr << "invalid rig serve input:\n  --port = " << a.port << ": " << e.what() << "\n";
    return kExitInvalid;
  }
  std::cerr << "tentacle rig serve: " << to_string(r.run.status) << " (" << r.run.message << "), t = " << r.run.t_end
            << " s; " << r.exchanges << " exchanges, " << r.missed << " without a fresh command, " << r.resent
            << " frames re-sent, " << r.overruns << " overruns, " << r.rig_safe_periods << " periods rig-safe, " << r.safe_commands
            << " safe commands received"
            << (a.out_dir.empty() ? std::string() : "; wrote " + a.out_dir + "/") << "\n";
  if (r.run.status == RunStatus::kInterrupted && stop_signal() != 0) return interrupted_exit_code(stop_signal());
  return r.run.exit_code;
}

int rig_control_command(const RigControlArgs& a) {
  Diagnostics diags;
  rig::LinkEndpoint ep;
  rig::parse_link_url(a.link, "--link", ep, diags);
  int period_steps = 0;
  const auto spec = load_rig_scenario(a.scenario, a.sets, a.rate, diags, period_steps);
  if (!report(diags, "rig control input" + (a.scenario.empty() ? std::string() : " (" + a.scenario + ")")))
    return kExitInvalid;
  auto model = std::make_shared<const Model>(compile(*spec));
  std::unique_ptr<rig::UdpRigLink> link;
  try {
    link = std::make_unique<rig::UdpRigLink>(ep, rig::rig_layout(*model));
  } catch (const std::runtime_error& e) {
    std::cerr << "invalid rig control input:\n  --link = " << a.link << ": " << e.what() << "\n";
    return kExitInvalid;
  }
  rig::RuntimeOptions o;
  o.stop = &install_stop_handlers();
  o.force = a.force;
  o.connect_timeout = a.wait;
  o.realtime_scheduling = !a.no_realtime;
  rig::ControlRuntime rt(model, period_steps, *link, o);
  const rig::RuntimeOutcome r = rt.run(a.out_dir);
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  std::cerr << "tentacle rig control: " << r.status << " (" << r.message << "); " << r.instants << " instants ("
            << (r.lockstep ? "lockstep" : "real time") << "), jitter p50/p99/max " << r.jitter.p50 * 1e-3 << "/"
            << r.jitter.p99 * 1e-3 << "/" << r.jitter.max * 1e-3 << " us, round trip p50 " << r.round_trip.p50 * 1e-3
            << " us, missed deadlines " << r.missed_deadlines << ", frames " << r.frames << " (lost " << r.lost
            << ", late " << r.late << ", duplicated " << r.duplicated << ", reordered " << r.reordered << ", corrupt "
            << r.corrupt << ")";
  for (const auto& e : r.events) std::cerr << "; " << rig::to_string(e.cause) << " at t = " << e.t << " s";
  std::cerr << (a.out_dir.empty() ? std::string() : "; wrote " + a.out_dir + "/") << "\n";
  if (r.status == "interrupted" && stop_signal() != 0) return interrupted_exit_code(stop_signal());
  return r.exit_code;
}

}  // namespace tentacle::cli
