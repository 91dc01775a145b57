// Fault tests of `tentacle run`'s outputs (docs/outputs_safety.md, io/output_directory.hpp): a full disk, a file
// size limit, SIGINT and SIGTERM mid-run, two concurrent runs on one --out, an --out holding an earlier run (with
// and without --force), an unwritable directory. Each asserts the exit code, the message and the files left
// behind: nothing but complete runs is ever published, every CSV row is whole, summary.json tells the truth.
//
// Full disk: a 64 KiB tmpfs when this process may mount one (root with CAP_SYS_ADMIN, as on the development
// machine), else skipped; the portable stand-in, always run, is RLIMIT_FSIZE with SIGXFSZ ignored, which makes
// the same write(2) fail with EFBIG ("File too large") through the same checked path.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <thread>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

// ---- helpers: an asynchronous CLI child, the files of a directory, whole CSV rows ------------------------------

/// `tentacle ARGS...` started in `cwd` (stdout/stderr to files there), optionally under RLIMIT_FSIZE with
/// SIGXFSZ ignored. SIGINT and SIGTERM are reset to their default in the child (the CLI keeps ignored ones
/// ignored, and the test runner might have ignored them).
class Child {
 public:
  Child(const fs::path& cwd, const std::vector<std::string>& args, std::optional<rlim_t> fsize_limit = std::nullopt)
      : out_(cwd / (".child-" + std::to_string(counter_) + "-stdout")),
        err_(cwd / (".child-" + std::to_string(counter_) + "-stderr")) {
    ++counter_;
    std::vector<std::string> argv_s{TENTACLE_CLI};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string dir = cwd.string(), out = out_.string(), err = err_.string();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {  // only async-signal-safe calls until exec
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
      const int in = ::open("/dev/null", O_RDONLY);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || o < 0 || e < 0) ::_exit(126);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      if (fsize_limit) {
        ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG instead of killing
        const rlimit lim{*fsize_limit, *fsize_limit};
        if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) ::_exit(126);
      }
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  void signal(int sig) const { ASSERT_EQ(::kill(pid_, sig), 0) << std::strerror(errno); }
  /// Waits for the exit; rc is the exit code (-1 when killed by a signal, with `term_signal` set).
  CliResult wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    waited_ = true;
    CliResult r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    term_signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    r.out = read_text(out_.string());
    r.err = read_text(err_.string());
    fs::remove(out_);
    fs::remove(err_);
    return r;
  }
  int term_signal = 0;

 private:
  static inline int counter_ = 0;
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool waited_ = false;
};

CliResult run_limited(const fs::path& cwd, const std::vector<std::string>& args, rlim_t fsize_limit) {
  Child c(cwd, args, fsize_limit);
  return c.wait();
}

/// The names in `dir` (not the test's own .child-* / .cli-* capture files).
std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(".child-", 0) != 0 && n.rfind(".cli-", 0) != 0) names.insert(n);
  }
  return names;
}

/// The staging directory of a run on `parent`/NAME, if one exists (.NAME.staging-*).
std::optional<fs::path> staging_of(const fs::path& parent, const std::string& name) {
  for (const auto& e : fs::directory_iterator(parent))
    if (e.path().filename().string().rfind("." + name + ".staging-", 0) == 0) return e.path();
  return std::nullopt;
}

/// Waits (up to a minute) until the run on parent/NAME has written at least `bytes` of timeseries.csv into its
/// staging directory, i.e. it is past its first rows.
bool wait_for_rows(const fs::path& parent, const std::string& name, std::uintmax_t bytes = 4096) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    if (const auto s = staging_of(parent, name)) {
      std::error_code ec;
      const auto size = fs::file_size(*s / "timeseries.csv", ec);
      if (!ec && size >= bytes) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// Every row of a CSV file whole: the file ends with a newline and every line has the header's number of
/// cells. Returns the table.
Csv expect_whole_csv(const fs::path& path, std::size_t columns) {
  const std::string text = read_text(path.string());
  EXPECT_FALSE(text.empty()) << path;
  EXPECT_EQ(text.back(), '\n') << path << " ends mid-row";
  Csv csv = read_csv(path.string());
  EXPECT_EQ(csv.header.size(), columns) << path;
  for (std::size_t k = 0; k < csv.rows.size(); ++k)
    if (csv.rows[k].size() != csv.header.size()) {
      ADD_FAILURE() << path << ": row " << k << " has " << csv.rows[k].size() << " cells, the header "
                    << csv.header.size();
      break;
    }
  return csv;
}

/// A complete published run in `dir`: all four files, whole CSV rows, the summary's status and t_end, the last
/// timeseries row at or before t_end. Returns the summary.
nlohmann::json expect_complete_run(const fs::path& dir, const std::string& status) {
  EXPECT_EQ(entries(dir), (std::set<std::string>{"resolved.yaml", "shapes.csv", "summary.json", "timeseries.csv"}));
  const nlohmann::json s = read_json((dir / "summary.json").string());
  EXPECT_EQ(s.at("status"), status);
  const double t_end = s.at("t_end").get<double>();
  const Csv ts = read_csv((dir / "timeseries.csv").string());
  expect_whole_csv(dir / "timeseries.csv", ts.header.size());
  EXPECT_GE(ts.header.size(), 20u);
  const Csv shapes = expect_whole_csv(dir / "shapes.csv", 9);
  EXPECT_FALSE(shapes.rows.empty());
  if (!ts.rows.empty()) {
    const int t = ts.column("t");
    EXPECT_EQ(t, 0);
    EXPECT_LE(number(ts.rows.back().at(0)), t_end);
    EXPECT_GT(number(ts.rows.back().at(0)), t_end - 0.2) << "rows are recorded every 0.1 s at most";
  }
  return s;
}

// A run long enough to be interrupted (1000 s of simulated time; about 100 simulated seconds per wall second
// on the development machine), sampled every 0.1 s so the files stay small.
std::vector<std::string> long_run(const std::string& out) {
  return {"run", "--quiet", "--out", out, "--set", "phases[0].duration=1000", "--set", "output.sample_every=0.1"};
}

// ---- full disk -------------------------------------------------------------------------------------------------

/// A tmpfs of `size` mounted on `dir` for the scope (lazy unmount at the end); ok() false when mounting is not
/// permitted here.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& options) : dir_(dir) {
    fs::create_directories(dir);
    ok_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
    if (!ok_) why_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (ok_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] const std::string& why() const { return why_; }

 private:
  fs::path dir_;
  bool ok_ = false;
  std::string why_;
};

TEST(CliOutputSafety, FullDiskExitsTwoNamingTheFileAndPublishesNothing) {
  TempDir tmp;
  Tmpfs disk(tmp.path() / "disk", "size=64k,mode=0755");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << "); FileSizeLimit* covers the path";
  // the default run writes 2.2 MB of timeseries.csv: the 64 KiB filesystem fills during the run
  const CliResult r = run_cli(tmp.path(), {"run", "--quiet", "--out", "disk/o"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("tentacle: cannot write disk/o/timeseries.csv: No space left on device\n"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("nothing was published: disk/o is as it was before this run"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(tmp.path() / "disk").empty()) << "no run, no staging directory, no lock left behind";
}

TEST(CliOutputSafety, FullDiskKeepsTheEarlierRunThatForceWouldReplace) {
  TempDir tmp;
  Tmpfs disk(tmp.path() / "disk", "size=64k,mode=0755");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << ")";
  // a short earlier run fits (about 24 KB), a long one replacing it does not
  ASSERT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "disk/o"}, short_run("0.01", "[0]"))).rc, 0);
  const std::string before = read_text(tmp / "disk/o/summary.json");
  const CliResult r = run_cli(tmp.path(), {"run", "--quiet", "--force", "--out", "disk/o"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(": No space left on device\n"), std::string::npos) << r.err;
  EXPECT_EQ(entries(tmp.path() / "disk"), std::set<std::string>{"o"});
  EXPECT_EQ(read_text(tmp / "disk/o/summary.json"), before);
  expect_complete_run(tmp.path() / "disk/o", "ok");
}

// The same checked path without a mount: a 100 KiB file size limit (EFBIG) hits timeseries.csv first (its rows
// outgrow resolved.yaml, 4 KB, and shapes.csv, 13 KB per snapshot, within the first 0.2 s).
TEST(CliOutputSafety, FileSizeLimitExitsTwoNamingTheFileAndPublishesNothing) {
  TempDir tmp;
  const CliResult r = run_limited(tmp.path(), {"run", "--quiet", "--out", "o"}, 100 * 1024);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("tentacle: cannot write o/timeseries.csv: File too large\n"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(tmp.path()).empty()) << "no run, no staging directory, no lock left behind";
}

TEST(CliOutputSafety, FileSizeLimitKeepsTheEarlierRun) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "o"}, short_run("0.01", "[0]"))).rc, 0);
  const std::string before = read_text(tmp / "o/summary.json");
  const CliResult r = run_limited(tmp.path(), {"run", "--quiet", "--force", "--out", "o"}, 100 * 1024);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write o/timeseries.csv: File too large"), std::string::npos) << r.err;
  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"});
  EXPECT_EQ(read_text(tmp / "o/summary.json"), before);
  expect_complete_run(tmp.path() / "o", "ok");
}

// ---- SIGINT and SIGTERM ----------------------------------------------------------------------------------------

struct SignalCase {
  int sig;
  const char* name;
  int exit_code;
};

class CliInterrupt : public testing::TestWithParam<SignalCase> {};

TEST_P(CliInterrupt, StopsAtAStepBoundaryAndPublishesAnInterruptedRun) {
  const SignalCase c = GetParam();
  TempDir tmp;
  // an earlier finished run in o, replaced (--force): its "ok" must not survive beside the new files
  ASSERT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "o"}, short_run("0.01", "[0]"))).rc, 0);
  Child run(tmp.path(), concat(long_run("o"), {"--force"}));
  ASSERT_TRUE(wait_for_rows(tmp.path(), "o")) << "the run wrote no rows within a minute";
  // while it runs, o is still the earlier run, complete (a reader never sees the new one half-written)
  EXPECT_EQ(read_json(tmp / "o/summary.json").at("t_end").get<double>(), 0.01);
  run.signal(c.sig);
  const CliResult r = run.wait();
  ASSERT_EQ(r.rc, c.exit_code) << "killed by signal " << run.term_signal << "\n" << r.err;
  const std::string said = std::string("tentacle: seq1: interrupted by ") + c.name + " at t = ";
  ASSERT_NE(r.err.find(said), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; wrote o/ with status interrupted\n"), std::string::npos) << r.err;

  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"}) << "no staging directory or lock left behind";
  const nlohmann::json s = expect_complete_run(tmp.path() / "o", "interrupted");
  const double t_end = s.at("t_end").get<double>();
  EXPECT_GT(t_end, 0.1);
  EXPECT_LT(t_end, 1000.0);
  EXPECT_EQ(s.at("steps").get<long long>(), std::llround(t_end / 0.001)) << "t_end is a step boundary (dt = 1 ms)";
  EXPECT_EQ(s.at("message"), "interrupted at t = " + format_number(t_end) + " s");
  EXPECT_FALSE(s.contains("failed_at"));
  EXPECT_TRUE(s.at("final").at("values").contains("t"));
  EXPECT_EQ(s.at("final").at("values").at("t").get<double>(), t_end) << "the final state is the one reached";
  // the time printed is the summary's (to the stream's 6 significant digits)
  double t_said = 0.0;
  const std::string rest = r.err.substr(r.err.find(said) + said.size());
  ASSERT_TRUE(parse_number(rest.substr(0, rest.find(' ')), t_said)) << r.err;
  EXPECT_NEAR(t_said, t_end, 1e-5 * t_end);
}

INSTANTIATE_TEST_SUITE_P(Signals, CliInterrupt,
                         testing::Values(SignalCase{SIGINT, "SIGINT", 130}, SignalCase{SIGTERM, "SIGTERM", 143}),
                         [](const auto& info) { return std::string(info.param.name); });

// ---- two runs on one --out -------------------------------------------------------------------------------------

TEST(CliOutputSafety, SecondRunOnTheSameOutRefusesNamingTheHolder) {
  TempDir tmp;
  Child first(tmp.path(), long_run("o"));
  ASSERT_TRUE(wait_for_rows(tmp.path(), "o")) << "the first run wrote no rows within a minute";
  // a second run on the same directory, with or without --force, refuses at once and touches nothing
  for (const bool force : {false, true}) {
    std::vector<std::string> args{"run", "--quiet", "--out", "o", "--set", "phases[0].duration=0.01", "--set",
                                  "output.snapshots=[0]"};
    if (force) args.emplace_back("--force");
    const CliResult second = run_cli(tmp.path(), args);
    EXPECT_EQ(second.rc, 2) << second.err;
    EXPECT_NE(second.err.find("tentacle: o: another tentacle run is writing this output directory (pid " +
                              std::to_string(first.pid()) + ", started "),
              std::string::npos)
        << second.err;
    EXPECT_NE(second.err.find("; lock .o.lock); wait for it to end or choose another output directory\n"),
              std::string::npos)
        << second.err;
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "o")) << "nothing published while the first run goes on";
  first.signal(SIGTERM);
  const CliResult r = first.wait();
  ASSERT_EQ(r.rc, 143) << r.err;
  // the first run's files alone: every row has the header's columns
  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"});
  expect_complete_run(tmp.path() / "o", "interrupted");
  // and once it has ended, the directory is free again (for a run that replaces it)
  EXPECT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--force", "--out", "o"}, short_run("0.01", "[0]"))).rc, 0);
  expect_complete_run(tmp.path() / "o", "ok");
}

// Two runs started together: exactly one publishes, the other refuses; never a mixed file.
TEST(CliOutputSafety, TwoRunsStartedTogetherNeverInterleave) {
  TempDir tmp;
  const auto args = concat({"run", "--quiet", "--out", "o"}, short_run("0.5", "[0, 0.5]"));
  for (int round = 0; round < 3; ++round) {
    fs::remove_all(tmp.path() / "o");
    Child a(tmp.path(), args), b(tmp.path(), args);
    const CliResult ra = a.wait(), rb = b.wait();
    const std::multiset<int> codes{ra.rc, rb.rc};
    EXPECT_EQ(codes, (std::multiset<int>{0, 2})) << ra.err << rb.err;
    // the loser saw the winner either running (the lock) or finished (an earlier run)
    const std::string& loser = ra.rc == 2 ? ra.err : rb.err;
    EXPECT_TRUE(loser.find("another tentacle run is writing this output directory") != std::string::npos ||
                loser.find("holds the files of an earlier run") != std::string::npos)
        << loser;
    EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"});
    expect_complete_run(tmp.path() / "o", "ok");
  }
}

// ---- an --out holding an earlier run, or something else ----------------------------------------------------

TEST(CliOutputSafety, EarlierRunIsRefusedWithoutForceAndReplacedWithIt) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "o"}, short_run("0.01", "[0]"))).rc, 0);
  const std::string summary = read_text(tmp / "o/summary.json"), rows = read_text(tmp / "o/timeseries.csv");
  // without --force: exit 2, the message says what is there and how to replace it; nothing changes
  const CliResult refused = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "o"}, short_run("0.02", "[0]")));
  EXPECT_EQ(refused.rc, 2) << refused.err;
  EXPECT_NE(refused.err.find("tentacle: o: holds the files of an earlier run (summary.json: status \"ok\", t_end 0.01 "
                             "s); use --force to replace it, or choose another output directory\n"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(read_text(tmp / "o/summary.json"), summary);
  EXPECT_EQ(read_text(tmp / "o/timeseries.csv"), rows);
  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"});
  // with --force: the new run replaces the old one whole, including files the new run does not write
  {
    std::ofstream(tmp / "o/figures.png") << "an old figure";
  }
  const CliResult forced =
      run_cli(tmp.path(), concat({"run", "--quiet", "--force", "--out", "o"}, short_run("0.02", "[0]")));
  EXPECT_EQ(forced.rc, 0) << forced.err;
  const nlohmann::json s = expect_complete_run(tmp.path() / "o", "ok");
  EXPECT_EQ(s.at("t_end").get<double>(), 0.02);
  EXPECT_EQ(read_csv(tmp / "o/timeseries.csv").rows.size(), 21u) << "t = 0, 0.001, ..., 0.02";
  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"});
}

TEST(CliOutputSafety, AnEmptyDirectoryIsUsedAndAnOutWithoutARunIsNeverReplaced) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  EXPECT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "empty"}, short_run("0.01", "[0]"))).rc, 0);
  expect_complete_run(tmp.path() / "empty", "ok");
  // a directory of other files: refused even with --force (it is not a run's to replace)
  fs::create_directories(tmp.path() / "mine");
  {
    std::ofstream(tmp / "mine/notes.txt") << "keep me";
  }
  for (const bool force : {false, true}) {
    std::vector<std::string> args = concat({"run", "--quiet", "--out", "mine"}, short_run("0.01", "[0]"));
    if (force) args.emplace_back("--force");
    const CliResult r = run_cli(tmp.path(), args);
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_NE(r.err.find("tentacle: mine: exists, is not empty and holds no tentacle run (no summary.json or "
                         "resolved.yaml); refusing to write into it, even with --force"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(entries(tmp.path() / "mine"), std::set<std::string>{"notes.txt"});
  }
  // a file: refused
  {
    std::ofstream(tmp / "afile") << "data";
  }
  const CliResult f = run_cli(tmp.path(), concat({"run", "--quiet", "--force", "--out", "afile"}, short_run("0.01", "[0]")));
  EXPECT_EQ(f.rc, 2) << f.err;
  EXPECT_NE(f.err.find("tentacle: afile: exists and is not a directory; refusing to replace it"), std::string::npos)
      << f.err;
  EXPECT_EQ(read_text(tmp / "afile"), "data");
  EXPECT_EQ(entries(tmp.path()), (std::set<std::string>{"afile", "empty", "mine"}));
}

// --out naming a symbolic link to a run directory: the link stays, the directory it names gets the new run.
TEST(CliOutputSafety, SymbolicLinkOutIsFollowed) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "real"}, short_run("0.01", "[0]"))).rc, 0);
  fs::create_directory_symlink("real", tmp.path() / "link");
  EXPECT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "link"}, short_run("0.02", "[0]"))).rc, 2);
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--force", "--out", "link"}, short_run("0.02", "[0]")));
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(tmp.path() / "link"));
  EXPECT_EQ(expect_complete_run(tmp.path() / "real", "ok").at("t_end").get<double>(), 0.02);
  EXPECT_EQ(entries(tmp.path()), (std::set<std::string>{"link", "real"}));
}

// Leftovers of a run killed outright (SIGKILL: no handler, no publish) are cleaned by the next run on that --out.
TEST(CliOutputSafety, KilledRunLeavesOnlyStagingThatTheNextRunRemoves) {
  TempDir tmp;
  Child run(tmp.path(), long_run("o"));
  ASSERT_TRUE(wait_for_rows(tmp.path(), "o"));
  run.signal(SIGKILL);
  run.wait();
  EXPECT_EQ(run.term_signal, SIGKILL);
  EXPECT_FALSE(fs::exists(tmp.path() / "o")) << "a killed run publishes nothing";
  ASSERT_TRUE(staging_of(tmp.path(), "o").has_value());
  ASSERT_EQ(run_cli(tmp.path(), concat({"run", "--quiet", "--out", "o"}, short_run("0.01", "[0]"))).rc, 0);
  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"o"});
  expect_complete_run(tmp.path() / "o", "ok");
}

// ---- unwritable places -----------------------------------------------------------------------------------------

TEST(CliOutputSafety, OutUnderAFileExitsTwoWithTheSystemsReason) {
  TempDir tmp;
  {
    std::ofstream(tmp / "afile") << "data";
  }
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "afile/o"}, short_run("0.01", "[0]")));
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("tentacle: cannot create directory afile for afile/o: Not a directory\n"), std::string::npos)
      << r.err;
  EXPECT_EQ(entries(tmp.path()), std::set<std::string>{"afile"});
}

// A directory the run may not write: read-only for a normal user (chmod 0555), a read-only tmpfs for root (who
// is not stopped by permissions); skipped for root where mounting is not permitted.
TEST(CliOutputSafety, UnwritableDirectoryExitsTwoWithTheSystemsReason) {
  TempDir tmp;
  const fs::path ro = tmp.path() / "ro";
  fs::create_directories(ro);
  std::optional<Tmpfs> mounted;
  std::string reason = "Permission denied";
  if (::geteuid() == 0) {
    mounted.emplace(ro, "size=64k,mode=0755");
    if (!mounted->ok()) GTEST_SKIP() << "root is not stopped by permissions and cannot mount here: " << mounted->why();
    ASSERT_EQ(::mount("tmpfs", ro.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=64k"), 0) << std::strerror(errno);
    reason = "Read-only file system";
  } else {
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
  }
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "ro/o"}, short_run("0.01", "[0]")));
  if (!mounted) fs::permissions(ro, fs::perms::owner_all);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("tentacle: cannot create the lock file ro/.o.lock of ro/o: " + reason + "\n"), std::string::npos)
      << r.err;
  EXPECT_TRUE(entries(ro).empty());
}

}  // namespace
}  // namespace tentacle
