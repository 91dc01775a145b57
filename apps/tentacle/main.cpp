// tentacle: simulate tentacle arms and control their shape (see README.md for a tour).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "cmd_rig.hpp"
#include "cmd_sweep.hpp"
#include "cmd_view.hpp"
#include "signals.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/io/run_writer.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/warnings.hpp"

using namespace tentacle;

int main(int argc, char** argv) {
  CLI::App app{"tentacle: simulation and shape control of tentacle arms (continuum robot arms with an elastic backbone)"};
  app.set_version_flag("--version", std::string("tentacle ") + TENTACLE_VERSION);
  app.require_subcommand(1);

  // run
  std::string scenario, out_dir = "tentacle-out";
  std::vector<std::string> sets;
  bool quiet = false, plot = false, force = false;
  auto* run = app.add_subcommand("run", "Run a scenario (the embedded default, the paper's Sequence 1, without one)");
  run->add_option("scenario", scenario, "Scenario YAML file");
  run->add_option("--out", out_dir, "Output directory")->capture_default_str();
  run->add_option("--set", sets, "Override a field: path=value (e.g. plant.theta.EI=0.2, phases[0].duration=2)");
  run->add_flag("--quiet", quiet, "No progress line or final report");
  run->add_flag("--plot", plot, "Also make the figures (tentacle plot DIR)");
  run->add_flag("--force", force,
                "Replace an earlier run in the output directory (without it such a directory is refused, exit 2)");
  cli::LiveViewArgs lva;
  bool live_view = false;
  auto* view_flag = run->add_flag("--view", live_view,
                                  "Watch the run live in the browser viewer (prints its URL; serves until Ctrl-C)");
  run->add_option("--view-port", lva.port, "The viewer's port (0: any free one)")->capture_default_str()->needs(view_flag);
  run->add_option("--view-host", lva.host, "The viewer's IPv4 address")->capture_default_str()->needs(view_flag);
  auto* speed_opt = run->add_option("--speed", lva.speed, "Live pacing: this many times real time (0.01..100)")
                        ->capture_default_str()
                        ->needs(view_flag);
  run->add_flag("--as-fast", lva.as_fast, "Live: as fast as it goes (no pacing)")->needs(view_flag)->excludes(speed_opt);
  run->add_flag("--paused", lva.paused, "Live: start paused at t = 0 (the page resumes or steps)")->needs(view_flag);
  std::string commands_file;
  run->add_option("--commands", commands_file,
                  "Replay a live session's physics commands (its commands.csv) at their steps")
      ->excludes(view_flag);

  // validate
  std::string vscenario;
  std::vector<std::string> vsets;
  auto* val = app.add_subcommand("validate", "Check a scenario file and report every problem");
  val->add_option("scenario", vscenario, "Scenario YAML file")->required();
  val->add_option("--set", vsets, "Override a field: path=value");

  // show-default
  auto* show = app.add_subcommand("show-default", "Print the embedded default scenario (Sequence 1) as YAML");

  // check-gains
  std::string cscenario;
  std::vector<std::string> csets;
  bool cjson = false;
  double synth = 0.0;
  auto* chk = app.add_subcommand("check-gains",
                                 "Gain certificates of Theorems 1 and 2, as printed and corrected (exit 0: corrected hold)");
  chk->add_option("scenario", cscenario, "Scenario YAML file")->required();
  chk->add_option("--set", csets, "Override a field: path=value");
  chk->add_flag("--json", cjson, "Machine-readable JSON instead of text");
  auto* synth_opt = chk->add_option("--synthesize", synth, "Find the smallest (k1, k2) certifying this decay rate [1/s]");

  // plot
  std::string run_dir;
  auto* plt = app.add_subcommand("plot", "Make the figures of a run directory (PNG and SVG, matplotlib)");
  plt->add_option("run_dir", run_dir, "Run directory written by tentacle run")->required();

  // view
  cli::ViewArgs va;
  auto* viewc = app.add_subcommand("view", "Serve run directories to the browser viewer, or export them as one HTML page");
  viewc->add_option("run_dirs", va.run_dirs, "Run directories written by tentacle run")->required();
  viewc->add_option("--port", va.port, "TCP port (0: any free one, printed)")->capture_default_str();
  viewc->add_option("--host", va.host, "IPv4 address to serve on (127.0.0.1: this machine only)")->capture_default_str();
  viewc->add_option("--export", va.export_file, "Write one self-contained HTML page (opens from disk) instead of serving");

  // rig serve | rig control
  cli::RigServeArgs sa;
  cli::RigControlArgs ca;
  auto* rigc = app.add_subcommand("rig", "Run a controller against a rig over UDP, or be the simulated rig (docs/rig.md)");
  rigc->require_subcommand(1);
  auto* serve = rigc->add_subcommand("serve", "The simulated rig: the scenario's plant and sensors, commanded over UDP");
  serve->add_option("scenario", sa.scenario, "Scenario YAML file (default: the embedded default)");
  serve->add_option("--port", sa.port, "UDP port (0: any free one, printed)")->capture_default_str();
  bool realtime_flag = false;
  auto* rt_flag = serve->add_flag("--realtime", realtime_flag, "Keep the plant on the wall clock (the default)");
  auto* ls_flag = serve->add_flag("--lockstep", sa.lockstep, "Advance one control period per command received");
  rt_flag->excludes(ls_flag);
  serve->add_option("--faults", sa.faults, "Seeded faults: drop=P,burst=P:N,delay=D,jitter=J,dup=P,reorder=P,"
                                           "corrupt=P,outage=T:D,stuck=T:D,spike=T:A,saturate=T,seed=S");
  serve->add_option("--rate", sa.rate, "Control rate, Hz (default: the scenario's controller.rate_hz)");
  serve->add_option("--set", sa.sets, "Override a field: path=value");
  serve->add_option("--out", sa.out_dir, "Write the plant's run directory (as tentacle run)");
  serve->add_flag("--force", sa.force, "Replace an earlier run in the output directory");
  serve->add_option("--wait", sa.wait, "Seconds to wait for a runtime")->capture_default_str();
  auto* control = rigc->add_subcommand("control", "The control runtime: the scenario's controllers against a rig");
  control->add_option("scenario", ca.scenario, "Scenario YAML file (default: the embedded default)");
  control->add_option("--link", ca.link, "The rig: udp://HOST:PORT")->required();
  control->add_option("--out", ca.out_dir, "Run directory (resolved.yaml, timeseries.csv, timing.csv, summary.json)");
  control->add_option("--rate", ca.rate, "Control rate, Hz (default: the scenario's controller.rate_hz)");
  control->add_option("--set", ca.sets, "Override a field: path=value (e.g. rig.safe_state=lock_all)");
  control->add_flag("--force", ca.force, "Replace an earlier run in the output directory");
  control->add_flag("--no-realtime", ca.no_realtime, "Do not ask for SCHED_FIFO and mlockall");
  control->add_option("--wait", ca.wait, "Seconds to wait for the rig's handshake and first frame")->capture_default_str();

  // sweep SWEEP.yaml | sweep merge DIR
  cli::SweepArgs wa;
  std::string merge_dir;
  auto* swp = app.add_subcommand("sweep", "Run a sweep (a grid and random draws over scenarios) on a local pool, "
                                          "or one shard of it (docs/sweeps.md)");
  swp->require_subcommand(0, 1);
  swp->add_option("sweep_file", wa.sweep_file, "Sweep YAML file");
  swp->add_option("--out", wa.out_dir, "Sweep directory")->capture_default_str();
  swp->add_option("--jobs", wa.jobs, "Worker processes")->capture_default_str();
  swp->add_option("--shard", wa.shard, "Run the i-th of n slices only: i/n, or env (Slurm array, Open MPI, PMI rank)");
  swp->add_flag("--keep-runs", wa.keep_runs, "Also write each task's run directory (DIR/runs/task-<i>/)");
  swp->add_flag("--quiet", wa.quiet, "No progress line or final report");
  auto* merge = swp->add_subcommand("merge", "Gather the shards of a sweep directory into DIR/results.csv");
  merge->add_option("dir", merge_dir, "Sweep directory")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return cli::kExitInvalid;
  }

  try {
    if (*show) {
      std::cout << default_scenario_yaml();
      return cli::kExitOk;
    }
    if (*val) {
      const auto spec = cli::load_valid_scenario(vscenario, vsets);
      if (!spec) return cli::kExitInvalid;
      // what only the first phase's design can tell (sim/warnings.hpp): an unstable sampled loop is valid input
      // that diverges, so validate warns; later phases are designed from the state they start in, during the run
      {
        const Model model = compile(*spec);
        Data data = make_data(model);
        check_warnings(model, data);
        const WarningStat& w = data.warnings[WarningKind::kSampledLoopUnstable];
        if (w.count > 0) std::cerr << "warning: " << warning_message(WarningKind::kSampledLoopUnstable, w) << "\n";
      }
      std::cout << vscenario << ": valid (" << spec->phases.size() << " phase" << (spec->phases.size() == 1 ? "" : "s")
                << ")\n";
      return cli::kExitOk;
    }
    if (*plt) return cli::run_plot_script(run_dir);
    if (*viewc) return cli::view_command(va);
    if (*serve) return cli::rig_serve_command(sa);
    if (*control) return cli::rig_control_command(ca);
    if (*merge) return cli::sweep_merge_command(merge_dir);
    if (*swp) {
      if (wa.sweep_file.empty()) {
        std::cerr << "tentacle sweep: a sweep file is required (tentacle sweep SWEEP.yaml, or tentacle sweep merge DIR)\n";
        return cli::kExitInvalid;
      }
      return cli::sweep_command(wa);
    }
    if (*chk)
      return cli::check_gains_command(cscenario, csets, cjson,
                                      synth_opt->count() > 0 ? std::optional<double>(synth) : std::nullopt);
    if (*run) {
      const auto spec = cli::load_valid_scenario(scenario, sets);
      if (!spec) return cli::kExitInvalid;
      RunOptions opts;
      opts.out_dir = out_dir;
      opts.progress = !quiet;
      opts.force = force;
      // SIGINT/SIGTERM end the run at a step boundary, published with status "interrupted" (docs/outputs_safety.md)
      opts.stop = &cli::install_stop_handlers();
      if (live_view) return cli::run_with_view(*spec, opts, lva, quiet, plot);
      std::unique_ptr<PerturbationSource> replay;
      if (!commands_file.empty()) {  // docs/cli.md: --commands
        replay = cli::load_command_replay(*spec, commands_file, opts);
        if (!replay) return cli::kExitInvalid;
      }
      const RunOutcome r = run_to_directory(*spec, opts, std::cerr);
      if (r.status == RunStatus::kInterrupted) {
        const int sig = cli::stop_signal();
        std::cerr << "tentacle: " << spec->name << ": interrupted by " << cli::signal_name(sig) << " at t = " << r.t_end
                  << " s (" << r.steps << " steps); wrote " << out_dir << "/ with status interrupted\n";
        return cli::interrupted_exit_code(sig);
      }
      if (!quiet)
        for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
      if (!quiet)
        std::cerr << "tentacle: " << spec->name << ": " << to_string(r.status) << " (" << r.message << "), t = "
                  << r.t_end << " s, " << r.steps << " steps, " << r.wall_seconds << " s wall; wrote " << out_dir
                  << "/\n";
      int rc = r.exit_code;
      if (plot) {
        const int prc = cli::run_plot_script(out_dir);
        if (rc == 0 && prc != 0) rc = prc;
      }
      return rc;
    }
  } catch (const InputError& e) {
    std::cerr << e.what();
    return cli::kExitInvalid;
  } catch (const OutputError& e) {
    std::cerr << "tentacle: " << e.what() << "\n";
    if (*run) std::cerr << "tentacle: nothing was published: " << out_dir << " is as it was before this run\n";
    return cli::kExitInvalid;
  } catch (const std::exception& e) {
    std::cerr << "tentacle: error: " << e.what() << "\n";
    return cli::kExitFailed;
  }
  return cli::kExitOk;
}
