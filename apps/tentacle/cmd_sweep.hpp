#pragma once
// tentacle sweep SWEEP.yaml / tentacle sweep merge DIR (docs/cli.md, docs/sweeps.md).
#include <string>

namespace tentacle::cli {

struct SweepArgs {
  std::string sweep_file;
  std::string out_dir = "sweep-out";
  int jobs = 1;
  std::string shard;     ///< "" (the whole sweep), "i/n" or "env" (the scheduler's rank: Slurm, Open MPI, PMI)
  bool keep_runs = false, quiet = false;
};
/// Runs one shard of a sweep into its directory: exit 0 when every task of the shard has a result (diverged
/// and crashed tasks are results), 1 when interrupted (SIGINT/SIGTERM: a rerun goes on), 2 on bad input (every
/// problem named, nothing written).
int sweep_command(const SweepArgs& a);

/// Gathers the shards of DIR into DIR/results.csv: 0 written, 1 tasks missing, 2 bad input (every problem named).
int sweep_merge_command(const std::string& dir);

}  // namespace tentacle::cli
