// tentacle sweep: one shard of a sweep on a local pool of worker processes, and the merge of the shards
// (sweep/sweep_pool.hpp, sweep/results_table.hpp; docs/sweeps.md).
#include "cmd_sweep.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "signals.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/io/output_error.hpp"
#include "tentacle/sweep/results_table.hpp"
#include "tentacle/sweep/sweep_plan.hpp"
#include "tentacle/sweep/sweep_pool.hpp"
#include "tentacle/sweep/sweep_spec.hpp"

namespace tentacle::cli {

namespace {

namespace fs = std::filesystem;

void print_problems(const std::string& title, const Diagnostics& d) {
  std::cerr << title << ":\n";
  for (const auto& x : d.items()) std::cerr << "  " << x.to_string() << "\n";
  std::cerr << d.warnings_to_string();
}

/// The fingerprint in DIR/manifest.json, "" when there is none (read only: nothing is written on bad input).
std::string manifest_fingerprint(const std::string& dir) {
  std::ifstream f(fs::path(dir) / "manifest.json");
  if (!f) return {};
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return nlohmann::json::parse(ss.str()).at("fingerprint").get<std::string>();
  } catch (const std::exception&) {
    return "unreadable";
  }
}

std::string counts_text(const std::map<std::string, std::size_t>& statuses) {
  std::string s;
  for (const auto& [status, n] : statuses) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + status;
  return s;
}

}  // namespace

int sweep_command(const SweepArgs& a) {
  Diagnostics diags;
  sweep::Shard shard;
  if (a.shard == "env") {
    if (!sweep::shard_from_environment(shard))
      diags.add("--shard", "env",
                "no scheduler's rank in the environment (SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, "
                "OMPI_COMM_WORLD_RANK and OMPI_COMM_WORLD_SIZE, or PMI_RANK and PMI_SIZE)");
  } else if (!a.shard.empty() && !sweep::parse_shard(a.shard, shard)) {
    diags.add("--shard", a.shard, "must be i/n with 0 <= i < n");
  }
  if (a.jobs < 1) diags.add("--jobs", std::to_string(a.jobs), "must be >= 1");

  // the sweep file: its own problems, then (when it reads) the plan's
  std::string text;
  Diagnostics plan_diags;
  const sweep::SweepSpec spec = sweep::load_sweep_file(a.sweep_file, plan_diags, &text);
  sweep::SweepPlan plan;
  if (plan_diags.ok()) plan = sweep::make_plan(spec, text, plan_diags);
  if (plan_diags.ok()) {
    const std::string fp = manifest_fingerprint(a.out_dir);
    if (!fp.empty() && fp != plan.fingerprint)
      diags.add(a.out_dir, "",
                "holds the results of another sweep (fingerprint " + fp + ", this one " + plan.fingerprint +
                    "): a changed sweep file or base scenario needs another --out");
  }
  if (!plan_diags.ok() || !diags.ok()) {
    Diagnostics all = plan_diags;
    all.append(diags);
    print_problems("invalid sweep " + a.sweep_file, all);
    return kExitInvalid;
  }
  std::cerr << plan_diags.warnings_to_string();

  sweep::SweepOptions opts;
  opts.out_dir = a.out_dir;
  opts.jobs = a.jobs;
  opts.shard = shard;
  opts.keep_runs = a.keep_runs;
  opts.progress = !a.quiet;
  // SIGINT/SIGTERM: no new task; the running ones finish and are recorded; a second signal kills (their tasks
  // stay undone); a rerun goes on
  opts.stop = &install_stop_handlers();
  sweep::SweepOutcome r;
  try {
    r = sweep::run_sweep(plan, opts, std::cerr);
  } catch (const InputError& e) {
    print_problems("invalid sweep " + a.sweep_file, e.diagnostics());
    return kExitInvalid;
  }
  const std::string where = plan.spec.name + ": shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
  if (r.interrupted) {
    std::cerr << "tentacle sweep: " << where << ": interrupted by " << signal_name(stop_signal()) << ": "
              << r.skipped + r.ran << " of " << r.shard_tasks
              << " tasks have a result; the same command goes on from there\n";
    return kExitFailed;
  }
  if (!a.quiet) {
    std::cerr << "tentacle sweep: " << where << ": " << r.shard_tasks << " tasks (" << r.skipped << " done before, "
              << r.ran << " run now: " << r.ran - r.not_finished << " finished, " << r.not_finished - r.crashed
              << " other statuses, " << r.crashed << " crashed), " << r.wall_seconds << " s wall; ";
    if (r.merged) std::cerr << "wrote " << (fs::path(a.out_dir) / "results.csv").string() << "\n";
    else std::cerr << "results.csv waits for the other shards (tentacle sweep merge " << a.out_dir << ")\n";
  }
  return kExitOk;
}

int sweep_merge_command(const std::string& dir) {
  Diagnostics diags;
  const sweep::MergeOutcome m = sweep::merge_results(dir, diags);
  if (!diags.ok()) {
    print_problems("cannot merge " + dir, diags);
    return kExitInvalid;
  }
  if (!m.written) {
    std::cerr << "tentacle sweep merge: " << dir << ": " << m.missing.size() << " of " << m.n_tasks
              << " tasks have no result yet (";
    for (std::size_t i = 0; i < m.missing.size() && i < 20; ++i) std::cerr << (i ? ", " : "") << m.missing[i];
    if (m.missing.size() > 20) std::cerr << ", ...";
    std::cerr << "); results.csv not written\n";
    return kExitFailed;
  }
  std::cerr << "tentacle sweep merge: " << dir << ": " << m.n_tasks << " tasks (" << counts_text(m.statuses)
            << "); wrote " << (fs::path(dir) / "results.csv").string() << "\n";
  return kExitOk;
}

}  // namespace tentacle::cli
