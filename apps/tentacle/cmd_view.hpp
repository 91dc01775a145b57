#pragma once
// `tentacle view RUN_DIR... [--port P] [--host H] [--export FILE.html]` (recorded runs in the browser viewer) and
// the live side of `tentacle run SCENARIO --view` (docs/viewer.md, docs/viewer_protocol.md).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tentacle/io/run_writer.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::cli {

struct ViewArgs {
  std::vector<std::string> run_dirs;
  int port = 0;
  std::string host = "127.0.0.1";
  std::string export_file;  ///< non-empty: write one self-contained HTML page instead of serving
};

/// Serves the runs until SIGINT/SIGTERM (0), or exports them (0); 2 for bad input (every problem printed).
int view_command(const ViewArgs& a);

struct LiveViewArgs {
  int port = 0;
  std::string host = "127.0.0.1";
  double speed = 1.0;
  bool as_fast = false;
  bool paused = false;
};

/// `tentacle run --view`: serves the viewer, runs `spec` with the live stream, writes OUT/commands.csv (and the
/// figures with `plot`), then keeps serving until SIGINT/SIGTERM. Returns the run's exit code (2 when the server
/// cannot start: nothing is run).
int run_with_view(const ScenarioSpec& spec, RunOptions opts, const LiveViewArgs& a, bool quiet, bool plot);

/// `tentacle run --commands FILE`: compiles `spec` into opts.model and reads FILE's physics commands
/// (view/command_log.hpp) into the replay it returns, set as opts.perturbation; null after printing every problem
/// (`FILE:LINE: ...`, exit 2 is the caller's).
std::unique_ptr<PerturbationSource> load_command_replay(const ScenarioSpec& spec, const std::string& file,
                                                        RunOptions& opts);

/// The viewer's bundle: $TENTACLE_WEB_DIR, else the build tree's build/web, else PREFIX/share/tentacle/web (the
/// first that holds index.html); nullopt with `error` when none does.
std::optional<std::filesystem::path> find_web_dir(std::string& error);

}  // namespace tentacle::cli
