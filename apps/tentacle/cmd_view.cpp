#include "cmd_view.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "signals.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/view/command_log.hpp"
#include "tentacle/view/export_html.hpp"
#include "tentacle/view/live_stream.hpp"
#include "tentacle/view/run_reader.hpp"
#include "tentacle/view/view_server.hpp"

namespace tentacle::cli {

namespace fs = std::filesystem;

std::optional<fs::path> find_web_dir(std::string& error) {
  std::error_code ec;
  if (const char* env = std::getenv("TENTACLE_WEB_DIR"); env != nullptr && *env != '\0') {
    if (fs::is_regular_file(fs::path(env) / "index.html", ec)) return fs::path(env);
    error = "TENTACLE_WEB_DIR = " + std::string(env) + ": holds no index.html (the viewer's bundle: run bash "
            "scripts/build-web.sh " + env + ")";
    return std::nullopt;
  }
  std::vector<fs::path> candidates{fs::path(TENTACLE_WEB_DIR_BUILD)};
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / TENTACLE_WEB_DIR_RELATIVE);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c / "index.html", ec)) return c;
  error = "the viewer's web assets are not built: run bash scripts/build-web.sh (looked in";
  for (const auto& c : candidates) error.append(" ").append(c.string());
  error += "; TENTACLE_WEB_DIR names another directory)";
  return std::nullopt;
}

namespace {

void check_endpoint(const std::string& flag_port, int port, const std::string& host, Diagnostics& d) {
  if (port < 0 || port > 65535) d.add(flag_port, std::to_string(port), "must be in 0..65535 (0: any free port)");
  if (host.empty() || host.find_first_not_of("0123456789.") != std::string::npos ||
      std::count(host.begin(), host.end(), '.') != 3)
    d.add("--host", host, "must be an IPv4 address (127.0.0.1: this machine only)");
}

void wait_for_stop(const std::atomic<bool>& stop) {
  while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

}  // namespace

int view_command(const ViewArgs& a) {
  Diagnostics d;
  if (a.run_dirs.empty()) d.add("RUN_DIR", "", "at least one run directory is required");
  check_endpoint("--port", a.port, a.host, d);
  std::vector<view::RunAssets> runs;
  for (const auto& dir : a.run_dirs)
    if (auto r = view::read_run_directory(dir, d)) runs.push_back(std::move(*r));
  std::string error;
  const auto web = find_web_dir(error);
  if (!web) d.add("web assets", "", error);
  if (!d.ok()) {
    std::cerr << "tentacle view: " << d.items().size() << " problem" << (d.items().size() == 1 ? "" : "s") << ":\n"
              << d.to_string();
    return kExitInvalid;
  }
  if (!a.export_file.empty()) {
    std::string html;
    try {
      html = view::export_html(*web, runs);
    } catch (const std::exception& e) {
      std::cerr << "tentacle view: " << e.what() << "\n";
      return kExitInvalid;
    }
    std::ofstream out(a.export_file, std::ios::binary | std::ios::trunc);
    out << html;
    out.close();
    if (!out) {
      std::cerr << "tentacle view: --export = " << a.export_file << ": cannot write the file\n";
      return kExitInvalid;
    }
    std::cerr << "tentacle view: wrote " << a.export_file << " (" << runs.size() << " run"
              << (runs.size() == 1 ? "" : "s") << ", " << html.size() << " bytes)\n";
    return kExitOk;
  }
  const std::atomic<bool>& stop = install_stop_handlers();
  view::ServerOptions so;
  so.host = a.host;
  so.port = a.port;
  so.web_dir = *web;
  view::ViewServer server(so, std::move(runs));
  if (!server.start(error)) {
    std::cerr << "tentacle view: " << error << "\n";
    return kExitInvalid;
  }
  std::cout << "tentacle view: " << server.url() << std::endl;
  std::cerr << "tentacle view: serving " << a.run_dirs.size() << " run" << (a.run_dirs.size() == 1 ? "" : "s")
            << " until Ctrl-C\n";
  wait_for_stop(stop);
  server.stop();
  return kExitOk;
}

std::unique_ptr<PerturbationSource> load_command_replay(const ScenarioSpec& spec, const std::string& file,
                                                        RunOptions& opts) {
  auto model = std::make_shared<const Model>(compile(spec));
  Diagnostics d;
  auto commands = view::read_command_log(file, *model, d);
  if (!commands) {
    std::cerr << "tentacle run --commands: " << d.items().size() << " problem" << (d.items().size() == 1 ? "" : "s")
              << ":\n" << d.to_string();
    return nullptr;
  }
  auto replay = std::make_unique<view::CommandReplay>(std::move(*commands), file);
  opts.model = std::move(model);
  opts.perturbation = replay.get();
  return replay;
}

int run_with_view(const ScenarioSpec& spec, RunOptions opts, const LiveViewArgs& a, bool quiet, bool plot) {
  Diagnostics d;
  check_endpoint("--view-port", a.port, a.host, d);
  if (!(a.speed >= 0.01 && a.speed <= 100.0)) d.add("--speed", format_number(a.speed), "must be in 0.01..100");
  std::string error;
  const auto web = find_web_dir(error);
  if (!web) d.add("web assets", "", error);
  if (!d.ok()) {
    std::cerr << "tentacle run --view: " << d.items().size() << " problem" << (d.items().size() == 1 ? "" : "s")
              << ":\n" << d.to_string();
    return kExitInvalid;
  }
  const auto model = std::make_shared<const Model>(compile(spec));
  view::LiveOptions lo;
  lo.speed = a.speed;
  lo.as_fast = a.as_fast;
  lo.start_paused = a.paused;
  lo.stop = opts.stop;
  lo.end_on_finish = false;  // "end" once the directory is published and commands.csv written (below)
  lo.physics = true;         // target, push, lock, unlock: applied between steps (opts.perturbation)
  view::LiveStream live(spec, *model, lo);
  view::ServerOptions so;
  so.host = a.host;
  so.port = a.port;
  so.web_dir = *web;
  view::ViewServer server(so, {}, &live);
  if (!server.start(error)) {
    std::cerr << "tentacle run --view: " << error << "\n";
    return kExitInvalid;
  }
  std::cout << "tentacle view: " << server.url() << std::endl;
  opts.model = model;
  opts.observers.push_back(&live);
  opts.perturbation = &live;
  const RunOutcome r = run_to_directory(spec, opts, std::cerr);
  // the commands, with the step each took effect at (the run directory is published by now)
  {
    const fs::path file = fs::path(opts.out_dir) / "commands.csv";
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << live.commands_csv();
    out.close();
    if (!out) std::cerr << "tentacle: " << file.string() << ": cannot write the command log\n";
    if (live.dropped_commands() > 0)
      std::cerr << "warning: commands.csv holds the first " << lo.max_commands << " commands; "
                << live.dropped_commands() << " more were applied but not logged\n";
  }
  live.announce_end();
  if (r.status == RunStatus::kInterrupted) {
    const int sig = stop_signal();
    std::cerr << "tentacle: " << spec.name << ": interrupted by " << signal_name(sig) << " at t = " << r.t_end
              << " s (" << r.steps << " steps); wrote " << opts.out_dir << "/ with status interrupted\n";
    server.stop();
    return interrupted_exit_code(sig);
  }
  if (!quiet) {
    for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
    std::cerr << "tentacle: " << spec.name << ": " << to_string(r.status) << " (" << r.message << "), t = " << r.t_end
              << " s, " << r.steps << " steps, " << r.wall_seconds << " s wall; wrote " << opts.out_dir << "/\n";
  }
  int rc = r.exit_code;
  if (plot) {
    const int prc = run_plot_script(opts.out_dir);
    if (rc == 0 && prc != 0) rc = prc;
  }
  std::cerr << "tentacle run --view: the run has ended; still serving " << server.url() << " until Ctrl-C\n";
  if (opts.stop != nullptr) wait_for_stop(*opts.stop);
  server.stop();
  return rc;
}

}  // namespace tentacle::cli
