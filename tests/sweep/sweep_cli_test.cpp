// `tentacle sweep` and `tentacle sweep merge` end to end (apps/tentacle/cmd_sweep.cpp, sweep/sweep_pool.hpp):
// results.csv byte for byte the same across --jobs, shard splits and mpirun; resume after SIGINT or a torn
// journal; a changed sweep file refused; diverged, invalid and crashed tasks recorded while the sweep goes on;
// bad input named all at once with exit 2 and nothing written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "cli/cli_util.hpp"
#include "tentacle/sweep/results_table.hpp"

namespace tentacle {
namespace {

using namespace test;

/// A tiny gain map: 3 x 2 tasks of 0.2 s.
const char* kGainMap = R"(name: tiny_map
set:
  phases[0].duration: 0.2
  output.snapshots: []
axes:
  - {path: controller.k1, values: [10, 20, 30]}
  - {path: controller.k2, values: [4, 8]}
metrics: [status, message, t_fail, final_error, settling_time, peak_torque, final.tip_x]
)";

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

/// `ENV tentacle ARGS...` in `cwd` (env: "NAME=value ..." prefixed to the command, or "").
CliResult sweep_cli(const fs::path& cwd, const std::vector<std::string>& args, const std::string& env = "") {
  return run_cli(cwd, args, env);
}

std::size_t count_lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

/// A results table (RFC 4180: quoted cells read back whole).
Csv read_table(const std::string& path) {
  Csv csv;
  std::istringstream in(read_text(path));
  std::string line;
  std::vector<std::string> cells;
  bool first = true;
  while (std::getline(in, line)) {
    EXPECT_TRUE(sweep::parse_csv_line(line, cells)) << line;
    if (first) csv.header = cells;
    else csv.rows.push_back(cells);
    first = false;
  }
  return csv;
}

/// The status cell of each task of a results table.
std::vector<std::string> statuses(const std::string& results) {
  const Csv c = read_table(results);
  std::vector<std::string> out;
  const int col = c.column("status");
  for (const auto& row : c.rows) out.push_back(row.at(static_cast<std::size_t>(col)));
  return out;
}

TEST(SweepCli, JobsAndShardsGiveTheSameResultsByteForByte) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  const CliResult one = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "j1", "--jobs", "1", "--quiet"});
  ASSERT_EQ(one.rc, 0) << one.err;
  const std::string table = read_text(tmp / "j1/results.csv");
  EXPECT_EQ(count_lines(table), 7u);
  EXPECT_EQ(statuses(tmp / "j1/results.csv"), std::vector<std::string>(6, "finished"));
  const Csv c = read_table(tmp / "j1/results.csv");
  EXPECT_EQ(c.header.at(1), "controller.k1");
  EXPECT_EQ(c.header.at(2), "controller.k2");
  EXPECT_EQ(c.rows.at(5).at(1), "30");
  EXPECT_EQ(c.rows.at(5).at(2), "8");
  // the gains act: the larger k1, the smaller the final error's magnitude at k2 = 4
  const int fe = c.column("final_error.sequence1");
  ASSERT_GE(fe, 0);
  EXPECT_GT(std::abs(number(c.rows[0][static_cast<std::size_t>(fe)])), std::abs(number(c.rows[4][static_cast<std::size_t>(fe)])));

  const CliResult two = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "j2", "--jobs", "2"});
  ASSERT_EQ(two.rc, 0) << two.err;
  EXPECT_NE(two.err.find("6 tasks (0 done before, 6 run now: 6 finished"), std::string::npos) << two.err;
  EXPECT_EQ(read_text(tmp / "j2/results.csv"), table);

  const CliResult s1 = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "sh", "--shard", "1/2"});
  ASSERT_EQ(s1.rc, 0) << s1.err;
  EXPECT_NE(s1.err.find("waits for the other shards"), std::string::npos) << s1.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "sh/results.csv"));
  const CliResult early = sweep_cli(tmp.path(), {"sweep", "merge", "sh"});
  EXPECT_EQ(early.rc, 1) << early.err;
  EXPECT_NE(early.err.find("3 of 6 tasks have no result yet (0, 2, 4)"), std::string::npos) << early.err;
  const CliResult s0 = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "sh", "--shard", "0/2", "--jobs", "2"});
  ASSERT_EQ(s0.rc, 0) << s0.err;
  EXPECT_EQ(read_text(tmp / "sh/results.csv"), table) << "the shard that finishes last merges";
  fs::remove(tmp.path() / "sh/results.csv");
  const CliResult merged = sweep_cli(tmp.path(), {"sweep", "merge", "sh"});
  ASSERT_EQ(merged.rc, 0) << merged.err;
  EXPECT_NE(merged.err.find("6 tasks (6 finished)"), std::string::npos) << merged.err;
  EXPECT_EQ(read_text(tmp / "sh/results.csv"), table);
  // nothing of the wall clock in the table; it is in the timing files
  EXPECT_TRUE(fs::exists(tmp.path() / "sh/shards/timing-0-of-2.csv"));
  EXPECT_EQ(read_text(tmp / "sh/sweep.yaml"), kGainMap);
}

TEST(SweepCli, MpirunRanksAreShards) {
  // a test dependency (scripts/install-deps.sh --test): missing, the test fails rather than skip
  ASSERT_EQ(std::system("command -v mpirun >/dev/null 2>&1"), 0)
      << "mpirun is not installed: bash scripts/install-deps.sh --test installs Debian's openmpi-bin";
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "j1", "--quiet"}).rc, 0);
  const std::string cmd = "cd " + shell_quote(tmp.path().string()) +
                          " && mpirun --allow-run-as-root --oversubscribe -np 2 " + shell_quote(TENTACLE_CLI) +
                          " sweep map.yaml --out mpi --shard env --quiet >mpi.log 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(tmp / "mpi.log");
  EXPECT_TRUE(fs::exists(tmp.path() / "mpi/shards/shard-0-of-2.csv"));
  EXPECT_TRUE(fs::exists(tmp.path() / "mpi/shards/shard-1-of-2.csv"));
  EXPECT_EQ(read_text(tmp / "mpi/results.csv"), read_text(tmp / "j1/results.csv"));
}

TEST(SweepCli, KeepRunsWritesEachTasksRunDirectoryAndTheSameTable) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "a", "--quiet"}).rc, 0);
  const CliResult r = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "b", "--keep-runs", "--jobs", "2", "--quiet"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(read_text(tmp / "b/results.csv"), read_text(tmp / "a/results.csv"));
  for (int i = 0; i < 6; ++i) {
    const std::string run = tmp / ("b/runs/task-" + std::to_string(i));
    ASSERT_TRUE(fs::exists(run + "/summary.json")) << run;
    EXPECT_EQ(read_json(run + "/summary.json")["status"], "ok");
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "a/runs"));
}

/// A gain map of 24 tasks of 3 s: long enough to be interrupted part-way.
std::string long_map() {
  std::string s = kGainMap;
  s.replace(s.find("0.2\n"), 4, "3.0\n");
  s.replace(s.find("[4, 8]"), 6, "[2, 4, 6, 8, 10, 12, 14, 16]");
  return s;
}

TEST(SweepCli, InterruptedBySigintThenRerunCompletesWithTheSameTable) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", long_map());
  const fs::path journal = tmp.path() / "int/shards/shard-0-of-1.csv";
  const pid_t pid = fork();
  if (pid == 0) {
    // its own process group, which the signal goes to, as a terminal's Ctrl-C does: the workers get it too
    setpgid(0, 0);
    if (chdir(tmp.path().c_str()) != 0) _exit(127);
    if (!freopen("int.stderr", "w", stderr)) _exit(127);
    execl(TENTACLE_CLI, TENTACLE_CLI, "sweep", "map.yaml", "--out", "int", "--jobs", "2", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  // SIGINT once a few tasks are in the journal (its first line and the header, then the tasks)
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until &&
         (!fs::exists(journal) || count_lines(read_text(journal.string())) < 2 + 3))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(-pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string err = read_text(tmp / "int.stderr");
  ASSERT_TRUE(WIFEXITED(status)) << err;
  EXPECT_EQ(WEXITSTATUS(status), 1) << err;
  EXPECT_NE(err.find("interrupted by SIGINT"), std::string::npos) << err;
  const std::size_t done = count_lines(read_text(journal.string())) - 2;
  EXPECT_GE(done, 3u);
  ASSERT_LT(done, 24u) << "the sweep ended before the signal: nothing was interrupted";
  EXPECT_FALSE(fs::exists(tmp.path() / "int/results.csv"));
  EXPECT_EQ(read_text(journal.string()).find("crashed"), std::string::npos) << "the workers finish their tasks on SIGINT";

  const CliResult rerun = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "int", "--jobs", "2"});
  ASSERT_EQ(rerun.rc, 0) << rerun.err;
  EXPECT_NE(rerun.err.find("24 tasks (" + std::to_string(done) + " done before, " + std::to_string(24 - done) + " run now"),
            std::string::npos)
      << rerun.err;
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "whole", "--jobs", "2", "--quiet"}).rc, 0);
  EXPECT_EQ(read_text(tmp / "int/results.csv"), read_text(tmp / "whole/results.csv"));
}

TEST(SweepCli, ATornJournalIsResumedFromItsLastWholeLine) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d", "--quiet"}).rc, 0);
  const std::string table = read_text(tmp / "d/results.csv");
  const std::string journal = tmp / "d/shards/shard-0-of-1.csv";
  std::string text = read_text(journal);
  // keep the first line, the header and 2 tasks, then half of the third task's line (a kill mid-write)
  std::size_t cut = 0;
  for (int i = 0; i < 4; ++i) cut = text.find('\n', cut) + 1;
  text = text.substr(0, cut + (text.find('\n', cut) - cut) / 2);
  write(journal, text);
  fs::remove(tmp.path() / "d/results.csv");
  const CliResult r = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("6 tasks (2 done before, 4 run now"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(tmp / "d/results.csv"), table);
  EXPECT_EQ(count_lines(read_text(journal)), 8u);

  // a complete shard rerun: nothing to do, the same table
  const CliResult again = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d"});
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.err.find("6 tasks (6 done before, 0 run now"), std::string::npos) << again.err;
  EXPECT_EQ(read_text(tmp / "d/results.csv"), table);
}

TEST(SweepCli, AChangedSweepFileIsRefusedAndNothingIsWritten) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d", "--quiet"}).rc, 0);
  const std::string table = read_text(tmp / "d/results.csv"), journal = read_text(tmp / "d/shards/shard-0-of-1.csv");
  std::string changed = kGainMap;
  changed.replace(changed.find("[10, 20, 30]"), 12, "[10, 20, 35]");
  write(tmp.path() / "map.yaml", changed);
  const CliResult r = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("invalid sweep map.yaml:\n  d: holds the results of another sweep (fingerprint "), std::string::npos)
      << r.err;
  EXPECT_EQ(read_text(tmp / "d/results.csv"), table);
  EXPECT_EQ(read_text(tmp / "d/shards/shard-0-of-1.csv"), journal);
  EXPECT_EQ(read_text(tmp / "d/sweep.yaml"), kGainMap);
}

TEST(SweepCli, DivergedInvalidAndCrashedTasksAreResultsAndTheSweepGoesOn) {
  TempDir tmp;
  // sampled at 5 Hz, k1 = 2000 diverges; EI = -0.1 is an invalid scenario; task 3 crashes its worker
  write(tmp.path() / "mixed.yaml", R"(set:
  phases[0].duration: 0.5
  output.snapshots: []
  controller.timing: sampled
  controller.rate_hz: 5
axes:
  - {path: controller.k1, values: [[1, 1], [2000, 2000]]}
  - {path: plant.theta.EI, values: [0.1, -0.1, 0.2]}
metrics: [status, message, t_fail, final_error]
)");
  const CliResult r =
      sweep_cli(tmp.path(), {"sweep", "mixed.yaml", "--out", "d", "--jobs", "2"}, "TENTACLE_SWEEP_CRASH_TASKS=3");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("6 tasks (0 done before, 6 run now: 2 finished, 3 other statuses, 1 crashed)"), std::string::npos)
      << r.err;
  const Csv c = read_table(tmp / "d/results.csv");
  ASSERT_EQ(c.rows.size(), 6u);
  EXPECT_EQ(statuses(tmp / "d/results.csv"),
            (std::vector<std::string>{"finished", "invalid", "finished", "crashed", "invalid", "diverged"}));
  const auto msg = static_cast<std::size_t>(c.column("message"));
  const auto tfail = static_cast<std::size_t>(c.column("t_fail"));
  EXPECT_EQ(c.rows[1][msg], "plant.theta.EI = -0.1: must be > 0");
  EXPECT_EQ(c.rows[3][msg], "worker killed by signal 6 (Aborted)");
  EXPECT_GT(number(c.rows[5][tfail]), 0.0);
  EXPECT_NE(c.rows[5][msg].find("exceeded"), std::string::npos) << c.rows[5][msg];
  EXPECT_EQ(c.rows[0][tfail], "");
  // a rerun runs the crashed task again (the hook is off now) and nothing else
  const CliResult again = sweep_cli(tmp.path(), {"sweep", "mixed.yaml", "--out", "d"});
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.err.find("6 tasks (5 done before, 1 run now"), std::string::npos) << again.err;
  EXPECT_EQ(statuses(tmp / "d/results.csv")[3], "diverged");
}

TEST(SweepCli, BadInputIsNamedAllAtOnceAndNothingIsWritten) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  const CliResult r = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d", "--shard", "3/2", "--jobs", "0"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("\n  --shard = 3/2: must be i/n with 0 <= i < n\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\n  --jobs = 0: must be >= 1\n"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "d"));

  // the sweep file's problems with the options' ones, in one report
  write(tmp.path() / "bad.yaml", R"(set:
  phases[0].duration: 0.2
axes:
  - {path: controller.k1, values: [10, 20]}
  - {path: controller.k2, values: []}
random:
  samples: 2
  draws:
    - {path: plant.theta.EI, dist: normal, mean: 0.1, std: -1}
)");
  const CliResult bad = sweep_cli(tmp.path(), {"sweep", "bad.yaml", "--out", "d", "--shard", "2/2", "--jobs", "-1"});
  EXPECT_EQ(bad.rc, 2) << bad.err;
  for (const char* e : {"invalid sweep bad.yaml:\n", "\n  axes[1].values = []: must be a non-empty list\n",
                        "\n  random.draws[0].std = -1: must be > 0\n", "\n  --shard = 2/2: must be i/n with 0 <= i < n\n",
                        "\n  --jobs = -1: must be >= 1\n"})
    EXPECT_NE(bad.err.find(e), std::string::npos) << "missing: " << e << "\ngot:\n" << bad.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "d"));
  // a path the scenario does not have (make_plan, once the file reads)
  write(tmp.path() / "path.yaml", "axes:\n  - {path: controller.k11, values: [10, 20]}\n");
  const CliResult path = sweep_cli(tmp.path(), {"sweep", "path.yaml", "--out", "d"});
  EXPECT_EQ(path.rc, 2) << path.err;
  EXPECT_NE(path.err.find("axes[0].path = controller.k11: unknown key (did you mean 'k1'?)"), std::string::npos) << path.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "d"));

  const CliResult env = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "d", "--shard", "env"},
                                  "env -u SLURM_ARRAY_TASK_ID -u OMPI_COMM_WORLD_RANK -u PMI_RANK");
  EXPECT_EQ(env.rc, 2) << env.err;
  EXPECT_NE(env.err.find("--shard = env: no scheduler's rank in the environment"), std::string::npos) << env.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "d"));

  const CliResult missing = sweep_cli(tmp.path(), {"sweep", "nope.yaml", "--out", "d", "--jobs", "0"});
  EXPECT_EQ(missing.rc, 2) << missing.err;
  EXPECT_NE(missing.err.find("nope.yaml: cannot read the sweep file"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("--jobs = 0: must be >= 1"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "d"));

  const CliResult none = sweep_cli(tmp.path(), {"sweep"});
  EXPECT_EQ(none.rc, 2) << none.err;
  EXPECT_NE(none.err.find("a sweep file is required"), std::string::npos) << none.err;

  // an output directory that is not a sweep's
  fs::create_directories(tmp.path() / "run");
  write(tmp.path() / "run/summary.json", "{}");
  const CliResult other = sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "run"});
  EXPECT_EQ(other.rc, 2) << other.err;
  EXPECT_NE(other.err.find("run: is not a sweep directory (it holds summary.json)"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "run/manifest.json"));
}

TEST(SweepCli, MergeOfShardsFromDifferentSweepsIsRefused) {
  TempDir tmp;
  write(tmp.path() / "map.yaml", kGainMap);
  std::string other = kGainMap;
  other.replace(other.find("tiny_map"), 8, "other_map");
  write(tmp.path() / "other.yaml", other);
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "map.yaml", "--out", "a", "--shard", "0/2", "--quiet"}).rc, 0);
  ASSERT_EQ(sweep_cli(tmp.path(), {"sweep", "other.yaml", "--out", "b", "--shard", "1/2", "--quiet"}).rc, 0);
  // the other sweep's shard into this directory: refused by the manifest
  const CliResult into = sweep_cli(tmp.path(), {"sweep", "other.yaml", "--out", "a", "--shard", "1/2"});
  EXPECT_EQ(into.rc, 2) << into.err;
  EXPECT_NE(into.err.find("a: holds the results of another sweep"), std::string::npos) << into.err;
  // its journal copied in by hand: the merge names it and writes nothing
  fs::copy_file(tmp.path() / "b/shards/shard-1-of-2.csv", tmp.path() / "a/shards/shard-1-of-2.csv");
  const CliResult m = sweep_cli(tmp.path(), {"sweep", "merge", "a"});
  EXPECT_EQ(m.rc, 2) << m.err;
  EXPECT_NE(m.err.find("cannot merge a:\n  a/shards/shard-1-of-2.csv: is a journal of another sweep"), std::string::npos)
      << m.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "a/results.csv"));
  const CliResult nodir = sweep_cli(tmp.path(), {"sweep", "merge", "nowhere"});
  EXPECT_EQ(nodir.rc, 2) << nodir.err;
  EXPECT_NE(nodir.err.find("nowhere: not a sweep directory (no manifest.json)"), std::string::npos) << nodir.err;
}

}  // namespace
}  // namespace tentacle
