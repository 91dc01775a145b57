#pragma once
/// \file results_table.hpp
/// The files of a sweep directory (docs/sweeps.md), and the merge of its shards.
///
///   DIR/sweep.yaml                   the sweep file's bytes
///   DIR/base.yaml                    task 0's resolved scenario (to_yaml): what the figures read (controller.M)
///   DIR/manifest.json                {"fingerprint", "name", "n_tasks", "columns"}; written once (temp + rename);
///                                    a run or a merge with another fingerprint is refused
///   DIR/shards/shard-<i>-of-<n>.csv  the journal of shard i/n: a first line "# tentacle sweep <fingerprint>
///                                    shard <i>/<n>", the header, then one line per finished task in the order
///                                    they finished, each written whole with one write() (a kill leaves at most a
///                                    torn last line, which reading drops). A task written twice (a crashed task
///                                    retried on a rerun): the last line counts.
///   DIR/shards/timing-<i>-of-<n>.csv task,wall_seconds: the wall clock, kept out of the results
///   DIR/results.csv                  the merge: header + one line per task, by task index. Byte for byte the
///                                    same for any --jobs, any shard split, and the Python and Dask runners.
///   DIR/runs/task-<index>/           with --keep-runs: each task's run directory
///
/// CSV: RFC 4180: a cell with a comma, a double quote, a CR or an LF is quoted (quotes doubled); lines end in LF.

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/sweep/sweep_plan.hpp"
#include "tentacle/sweep/task_runner.hpp"

namespace tentacle::sweep {

/// One line of CSV (with its final LF) / its cells back; false on a malformed line (an open quote).
std::string csv_line(const std::vector<std::string>& cells);
bool parse_csv_line(std::string_view line, std::vector<std::string>& cells);

/// Shard i of n: tasks i, i + n, i + 2n, ... (strided, so slow corners of a grid spread over the shards).
struct Shard {
  std::size_t index = 0, count = 1;
};
/// Reads "i/n" (0 <= i < n); false otherwise.
bool parse_shard(std::string_view text, Shard& out);
/// The shard from a scheduler's environment: Slurm arrays (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of
/// SLURM_ARRAY_TASK_COUNT), Open MPI (OMPI_COMM_WORLD_RANK of OMPI_COMM_WORLD_SIZE), PMI (PMI_RANK of PMI_SIZE).
/// false when none is set; *which names the variables used.
bool shard_from_environment(Shard& out, std::string* which = nullptr);
std::vector<std::size_t> shard_tasks(std::size_t n_tasks, Shard shard);
std::string shard_name(Shard shard);  ///< "shard-<i>-of-<n>"

/// Creates DIR (and DIR/shards), or checks the one there: writes sweep.yaml, base.yaml and manifest.json when
/// absent; throws InputError "DIR: holds the results of another sweep (fingerprint X, this one Y): ..." when the
/// manifest differs, and OutputError (io/output_error.hpp) when it cannot write.
void prepare_directory(const std::string& dir, const SweepPlan& plan);

/// A shard's journal, open for appending (see the file comment).
class Journal {
 public:
  /// Opens (creating) DIR/shards/<shard_name>.csv and reads the tasks it already holds.
  /// Throws InputError when its first line names another fingerprint or shard, or its header differs.
  Journal(const std::string& dir, const SweepPlan& plan, Shard shard);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  /// The tasks with a line already, and their status cell.
  [[nodiscard]] const std::map<std::size_t, std::string>& done() const { return done_; }
  /// Appends the task's line (one write) and its timing line. Throws OutputError when the write fails.
  void append(const TaskResult& r);

 private:
  int fd_ = -1, timing_fd_ = -1;
  std::map<std::size_t, std::string> done_;
};

struct MergeOutcome {
  std::size_t n_tasks = 0, present = 0;
  std::vector<std::size_t> missing;   ///< tasks no shard has a line for (first 20 named in messages)
  std::map<std::string, std::size_t> statuses;   ///< count per status
  bool written = false;               ///< results.csv written (only when nothing is missing)
};

/// Gathers every journal of DIR into DIR/results.csv (temp + rename). Problems (no manifest, a journal of
/// another fingerprint, a shard split mixed with another split that disagrees on a task's line, a malformed
/// line) go to `diags` and nothing is written. Missing tasks are not an error: they are reported and nothing
/// is written.
MergeOutcome merge_results(const std::string& dir, Diagnostics& diags);

}  // namespace tentacle::sweep
