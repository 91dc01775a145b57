// The files of a sweep directory (sweep/results_table.hpp): CSV lines, shards, the journal (a torn last line is
// dropped, the last line of a task wins) and the merge (by task, the same bytes whatever the split; journals of
// another sweep refused).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "cli/cli_util.hpp"
#include "tentacle/sweep/results_table.hpp"
#include "tentacle/sweep/sweep_plan.hpp"

namespace tentacle::sweep {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

// ---- CSV ---------------------------------------------------------------------------------------------------

TEST(SweepCsv, PlainCellsAreJoinedWithCommasAndEndInLf) {
  EXPECT_EQ(csv_line({"0", "1.5", "finished", ""}), "0,1.5,finished,\n");
  EXPECT_EQ(csv_line({}), "\n");
}

TEST(SweepCsv, CellsWithCommaQuoteOrNewlineAreQuotedAndReadBack) {
  const std::vector<std::string> cells{"a,b", "say \"hi\"", "two\nlines", "cr\r", "", "[1, 2]"};
  const std::string line = csv_line(cells);
  EXPECT_EQ(line, "\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\"cr\r\",,\"[1, 2]\"\n");
  std::vector<std::string> back;
  ASSERT_TRUE(parse_csv_line(line, back));
  EXPECT_EQ(back, cells);
}

TEST(SweepCsv, EmptyCellsAndLinesWithoutLfParse) {
  std::vector<std::string> c;
  ASSERT_TRUE(parse_csv_line(",,", c));
  EXPECT_EQ(c, (std::vector<std::string>{"", "", ""}));
  ASSERT_TRUE(parse_csv_line("x", c));
  EXPECT_EQ(c, (std::vector<std::string>{"x"}));
}

TEST(SweepCsv, MalformedLinesAreRefused) {
  std::vector<std::string> c;
  EXPECT_FALSE(parse_csv_line("\"open,cell\n", c));
  EXPECT_FALSE(parse_csv_line("\"closed\"text,x\n", c));
  EXPECT_FALSE(parse_csv_line("a\"b,c\n", c));
}

// ---- shards ------------------------------------------------------------------------------------------------

TEST(SweepShard, ParsesIOfN) {
  Shard s;
  ASSERT_TRUE(parse_shard("1/3", s));
  EXPECT_EQ(s.index, 1u);
  EXPECT_EQ(s.count, 3u);
  for (const char* bad : {"3/2", "2/2", "0/0", "-1/2", "1", "a/b", "1/2/3", "", "1/", "/2", " 1/2"})
    EXPECT_FALSE(parse_shard(bad, s)) << bad;
}

TEST(SweepShard, TasksAreStridedAndEveryTaskIsInExactlyOneShard) {
  EXPECT_EQ(shard_tasks(10, {1, 3}), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(shard_tasks(2, {2, 3}), (std::vector<std::size_t>{}));
  std::vector<int> seen(23, 0);
  for (std::size_t i = 0; i < 4; ++i)
    for (const auto t : shard_tasks(23, {i, 4})) ++seen[t];
  for (const int n : seen) EXPECT_EQ(n, 1);
  EXPECT_EQ(shard_name({2, 5}), "shard-2-of-5");
}

/// Sets environment variables for the test's lifetime (and clears the schedulers' others).
class Env {
 public:
  Env(std::initializer_list<std::pair<const char*, const char*>> vars) {
    for (const char* n : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT", "OMPI_COMM_WORLD_RANK",
                          "OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMI_SIZE"}) {
      const char* old = std::getenv(n);
      saved_.emplace_back(n, old ? std::optional<std::string>(old) : std::nullopt);
      ::unsetenv(n);
    }
    for (const auto& [n, v] : vars) ::setenv(n, v, 1);
  }
  ~Env() {
    for (const auto& [n, v] : saved_) {
      if (v) ::setenv(n.c_str(), v->c_str(), 1);
      else ::unsetenv(n.c_str());
    }
  }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

TEST(SweepShard, FromTheSchedulersEnvironment) {
  Shard s;
  std::string which;
  {
    Env e{};
    EXPECT_FALSE(shard_from_environment(s));
  }
  {
    Env e{{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_MIN", "4"}, {"SLURM_ARRAY_TASK_COUNT", "3"}};
    ASSERT_TRUE(shard_from_environment(s, &which));
    EXPECT_EQ(s.index, 1u);
    EXPECT_EQ(s.count, 3u);
    EXPECT_NE(which.find("SLURM"), std::string::npos);
  }
  {
    Env e{{"OMPI_COMM_WORLD_RANK", "1"}, {"OMPI_COMM_WORLD_SIZE", "2"}};
    ASSERT_TRUE(shard_from_environment(s, &which));
    EXPECT_EQ(s.index, 1u);
    EXPECT_EQ(s.count, 2u);
    EXPECT_NE(which.find("OMPI"), std::string::npos);
  }
  {
    Env e{{"PMI_RANK", "0"}, {"PMI_SIZE", "4"}};
    ASSERT_TRUE(shard_from_environment(s));
    EXPECT_EQ(s.index, 0u);
    EXPECT_EQ(s.count, 4u);
  }
  {
    Env e{{"PMI_RANK", "4"}, {"PMI_SIZE", "4"}};  // out of range: not a shard
    EXPECT_FALSE(shard_from_environment(s));
  }
}

// ---- the directory and the journal -------------------------------------------------------------------------

const char* kSweep = R"(name: unit
set:
  phases[0].duration: 0.05
  output.snapshots: []
axes:
  - {path: controller.k1, values: [10, 20, 30, 40, 50, 60]}
metrics: [status, message, final_error]
)";

SweepPlan unit_plan(const std::string& text = kSweep) { return plan_from_text(text, "", "unit"); }

/// A result row of `plan` for task i without running it (the journal and the merge only move lines).
TaskResult fake_result(const SweepPlan& plan, std::size_t i, const std::string& status, const std::string& message) {
  TaskResult r = crashed_result(plan, i, message);
  r.status = status;
  for (std::size_t c = 0; c < plan.columns.size(); ++c)
    if (plan.columns[c].kind == Column::Kind::kStatus) r.cells[c] = status;
  r.wall_seconds = 0.001 * static_cast<double>(i);
  return r;
}

std::size_t count_lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(SweepDirectory, PrepareWritesTheManifestAndRefusesAnotherSweep) {
  TempDir tmp;
  const std::string dir = tmp / "d";
  const SweepPlan plan = unit_plan();
  prepare_directory(dir, plan);
  EXPECT_TRUE(fs::is_directory(fs::path(dir) / "shards"));
  EXPECT_EQ(test::read_text(dir + "/sweep.yaml"), plan.sweep_text);
  const auto manifest = test::read_json(dir + "/manifest.json");
  EXPECT_EQ(manifest["fingerprint"], plan.fingerprint);
  EXPECT_EQ(manifest["n_tasks"], 6);
  EXPECT_EQ(manifest["columns"].get<std::vector<std::string>>(), plan.header());
  prepare_directory(dir, plan);  // the same sweep again: accepted

  std::string other_text = kSweep;
  other_text.replace(other_text.find("60]"), 3, "61]");
  const SweepPlan other = unit_plan(other_text);
  ASSERT_NE(other.fingerprint, plan.fingerprint);
  try {
    prepare_directory(dir, other);
    FAIL() << "another sweep's directory was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.diagnostics().to_string().find(dir + ": holds the results of another sweep (fingerprint " +
                                                plan.fingerprint + ", this one " + other.fingerprint),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(test::read_json(dir + "/manifest.json")["fingerprint"], plan.fingerprint);
}

TEST(SweepDirectory, ADirectoryOfOtherFilesIsRefused) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "d");
  std::ofstream(tmp / "d/timeseries.csv") << "t\n";
  try {
    prepare_directory(tmp / "d", unit_plan());
    FAIL() << "a directory of other files was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a sweep directory (it holds timeseries.csv)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "d/manifest.json"));
}

TEST(SweepJournal, ATornLastLineIsDroppedAndTheNextLineStartsWhole) {
  TempDir tmp;
  const std::string dir = tmp / "d";
  const SweepPlan plan = unit_plan();
  prepare_directory(dir, plan);
  const std::string path = dir + "/shards/shard-0-of-1.csv";
  {
    Journal j(dir, plan, {0, 1});
    EXPECT_TRUE(j.done().empty());
    j.append(fake_result(plan, 2, "finished", "ran to the end"));
    j.append(fake_result(plan, 0, "diverged", "blew up, at t = 0.1"));
  }
  const std::string whole = test::read_text(path);
  EXPECT_EQ(whole.substr(0, whole.find('\n') + 1), "# tentacle sweep " + plan.fingerprint + " shard 0/1\n");
  EXPECT_EQ(count_lines(whole), 4u);
  // a kill in the middle of a write: half a line, no LF (here inside a quoted cell)
  std::ofstream(path, std::ios::app) << "1,20,,finished,\"ran to";
  {
    Journal j(dir, plan, {0, 1});
    EXPECT_EQ(j.done().size(), 2u);
    EXPECT_EQ(j.done().at(0), "diverged");
    EXPECT_EQ(j.done().at(2), "finished");
    EXPECT_EQ(test::read_text(path), whole) << "the torn line must be cut off";
    j.append(fake_result(plan, 1, "finished", "ran to the end"));
  }
  Journal j(dir, plan, {0, 1});
  EXPECT_EQ(j.done().size(), 3u);
  EXPECT_EQ(count_lines(test::read_text(path)), 5u);
  const std::string timing = test::read_text(dir + "/shards/timing-0-of-1.csv");
  EXPECT_EQ(timing.substr(0, timing.find('\n')), "task,wall_seconds");
  EXPECT_EQ(count_lines(timing), 4u);
}

TEST(SweepJournal, ASecondWriterOfTheSameShardIsRefused) {
  TempDir tmp;
  const std::string dir = tmp / "d";
  const SweepPlan plan = unit_plan();
  prepare_directory(dir, plan);
  Journal j(dir, plan, {0, 2});
  try {
    Journal again(dir, plan, {0, 2});
    FAIL() << "two writers of one shard";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another tentacle sweep is running this shard"), std::string::npos) << e.what();
  }
  Journal other(dir, plan, {1, 2});  // another shard: fine
}

TEST(SweepJournal, AJournalOfAnotherShardOrSweepIsRefused) {
  TempDir tmp;
  const std::string dir = tmp / "d";
  const SweepPlan plan = unit_plan();
  prepare_directory(dir, plan);
  { Journal j(dir, plan, {0, 1}); }
  fs::rename(dir + "/shards/shard-0-of-1.csv", dir + "/shards/shard-1-of-2.csv");
  EXPECT_THROW(Journal(dir, plan, {1, 2}), InputError);
}

TEST(SweepMerge, ByTaskWithTheLastLineOfATaskWinningAndTheSameBytesWhateverTheSplit) {
  TempDir tmp;
  const SweepPlan plan = unit_plan();
  // one shard, tasks in a shuffled order, task 3 crashed then run again
  const std::string one = tmp / "one";
  prepare_directory(one, plan);
  {
    Journal j(one, plan, {0, 1});
    for (const std::size_t i : {4, 3, 0, 5, 1})
      j.append(fake_result(plan, i, i == 3 ? "crashed" : "finished", i == 3 ? "signal 6 (Aborted)" : "ran, to the end"));
    Diagnostics d;
    const MergeOutcome m = merge_results(one, d);
    EXPECT_TRUE(d.ok()) << d.to_string();
    EXPECT_FALSE(m.written);
    EXPECT_EQ(m.missing, (std::vector<std::size_t>{2}));
    EXPECT_FALSE(fs::exists(fs::path(one) / "results.csv"));
    j.append(fake_result(plan, 2, "finished", "ran, to the end"));
    j.append(fake_result(plan, 3, "finished", "ran, to the end"));
  }
  Diagnostics d1;
  const MergeOutcome m1 = merge_results(one, d1);
  ASSERT_TRUE(d1.ok()) << d1.to_string();
  ASSERT_TRUE(m1.written);
  EXPECT_EQ(m1.present, 6u);
  EXPECT_EQ(m1.statuses.at("finished"), 6u);
  const std::string table = test::read_text(one + "/results.csv");
  EXPECT_EQ(count_lines(table), 7u);
  EXPECT_EQ(table.substr(0, table.find('\n') + 1), csv_line(plan.header()));
  std::vector<std::string> cells;
  std::istringstream in(table);
  std::string line;
  std::getline(in, line);
  for (std::size_t i = 0; i < 6; ++i) {
    ASSERT_TRUE(std::getline(in, line));
    ASSERT_TRUE(parse_csv_line(line, cells));
    EXPECT_EQ(cells[0], std::to_string(i));
  }

  // three shards, in another order: the same bytes
  const std::string three = tmp / "three";
  prepare_directory(three, plan);
  for (const std::size_t s : {2, 0, 1}) {
    Journal j(three, plan, {s, 3});
    auto tasks = shard_tasks(plan.n_tasks, {s, 3});
    std::reverse(tasks.begin(), tasks.end());
    for (const auto i : tasks) j.append(fake_result(plan, i, "finished", "ran, to the end"));
  }
  Diagnostics d3;
  ASSERT_TRUE(merge_results(three, d3).written) << d3.to_string();
  EXPECT_EQ(test::read_text(three + "/results.csv"), table);
}

TEST(SweepMerge, JournalsOfAnotherSweepOrADisagreeingSplitAreNamedAndNothingIsWritten) {
  TempDir tmp;
  const SweepPlan plan = unit_plan();
  std::string other_text = kSweep;
  other_text.replace(other_text.find("name: unit"), 10, "name: other");
  const SweepPlan other = unit_plan(other_text);
  const std::string a = tmp / "a", b = tmp / "b";
  prepare_directory(a, plan);
  prepare_directory(b, other);
  {
    Journal j(a, plan, {0, 2});
    for (const auto i : shard_tasks(6, {0, 2})) j.append(fake_result(plan, i, "finished", "ok"));
    Journal k(b, other, {1, 2});
    for (const auto i : shard_tasks(6, {1, 2})) k.append(fake_result(other, i, "finished", "ok"));
  }
  fs::copy_file(b + "/shards/shard-1-of-2.csv", a + "/shards/shard-1-of-2.csv");
  Diagnostics d;
  const MergeOutcome m = merge_results(a, d);
  EXPECT_FALSE(m.written);
  EXPECT_NE(d.to_string().find(a + "/shards/shard-1-of-2.csv: is a journal of another sweep"), std::string::npos)
      << d.to_string();
  EXPECT_FALSE(fs::exists(fs::path(a) / "results.csv"));

  // a split of 1 that disagrees with the split of 2 on task 0
  fs::remove(a + "/shards/shard-1-of-2.csv");
  {
    Journal j(a, plan, {0, 1});
    for (std::size_t i = 0; i < 6; ++i) j.append(fake_result(plan, i, i == 0 ? "diverged" : "finished", "ok"));
  }
  Diagnostics d2;
  EXPECT_FALSE(merge_results(a, d2).written);
  EXPECT_NE(d2.to_string().find("on task 0 (shards of different splits mixed"), std::string::npos) << d2.to_string();

  Diagnostics d3;
  merge_results(tmp / "nowhere", d3);
  EXPECT_NE(d3.to_string().find("not a sweep directory (no manifest.json)"), std::string::npos) << d3.to_string();
}

}  // namespace
}  // namespace tentacle::sweep
