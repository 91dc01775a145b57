// Exit codes of the CLI (apps/tentacle/cli_common.hpp): 0 ok, 1 numerical failure, 2 invalid input or usage;
// the messages that come with them; and what a failed run leaves behind (io/run_writer.hpp: everything
// written so far stays valid, the summary says why and when).
#include <gtest/gtest.h>

#include <algorithm>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

// ---- invalid scenarios: the corpus tests/data/bad/*.yaml through `tentacle run FILE` ------------------

class CliBadScenario : public testing::TestWithParam<std::string> {};

TEST_P(CliBadScenario, RunExitsTwoAndPrintsEveryExpectedProblem) {
  TempDir tmp;
  const std::string path = source_path("tests/data/bad/" + GetParam());
  const auto expected = expect_lines(read_text(path));
  ASSERT_FALSE(expected.empty()) << GetParam() << " has no '# expect:' line";
  const CliResult r = run_cli(tmp.path(), {"run", "--quiet", "--out", "o", path});
  EXPECT_EQ(r.rc, 2) << r.err;
  // each problem is a whole line of stderr, indented under "invalid scenario FILE:"
  for (const auto& e : expected)
    EXPECT_NE(r.err.find("\n  " + e + "\n"), std::string::npos) << "missing: " << e << "\ngot:\n" << r.err;
}

INSTANTIATE_TEST_SUITE_P(Corpus, CliBadScenario, testing::ValuesIn(bad_corpus_files()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.size() - 5);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

TEST(CliExit, CorpusIsNotEmpty) { EXPECT_GE(bad_corpus_files().size(), 25u); }

// ---- usage errors and bad overrides ------------------------------------------------------------------

TEST(CliExit, UnknownOptionIsAUsageError) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"run", "--bogus"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "tentacle-out")) << "a usage error must not run anything";
}

TEST(CliExit, ValidateWithoutScenarioIsAUsageError) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"validate"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("scenario is required"), std::string::npos) << r.err;
}

TEST(CliExit, MissingSubcommandOrOptionArgumentIsAUsageError) {
  TempDir tmp;
  EXPECT_EQ(run_cli(tmp.path(), {}).rc, 2);
  EXPECT_EQ(run_cli(tmp.path(), {"run", "--out"}).rc, 2);
  EXPECT_EQ(run_cli(tmp.path(), {"plot"}).rc, 2);
}

TEST(CliExit, UnknownSetPathExitsTwoWithTheSuggestion) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"run", "--set", "plant.theta.EII=0.2"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--set plant.theta.EII: unknown key (did you mean 'EI'?)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "tentacle-out"));
}

TEST(CliExit, MalformedSetAndBadSetValueExitTwo) {
  TempDir tmp;
  const CliResult a = run_cli(tmp.path(), {"run", "--set", "plant.nodes"});
  EXPECT_EQ(a.rc, 2);
  EXPECT_NE(a.err.find("--set plant.nodes: malformed override (expected path=value)"), std::string::npos) << a.err;
  const CliResult b = run_cli(tmp.path(), {"validate", source_path("scenarios/paper/seq1.yaml"), "--set",
                                           "plant.nodes=abc"});
  EXPECT_EQ(b.rc, 2);
  EXPECT_NE(b.err.find("plant.nodes = abc: must be an integer"), std::string::npos) << b.err;
}

TEST(CliExit, UnreadableScenarioFileExitsTwo) {
  TempDir tmp;
  const std::string missing = tmp / "no-such-file.yaml";
  const CliResult r = run_cli(tmp.path(), {"run", missing});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(missing + ": cannot read the scenario file"), std::string::npos) << r.err;
}

// ---- help and version --------------------------------------------------------------------------------

TEST(CliExit, HelpOnEverySubcommandAndVersionExitZero) {
  TempDir tmp;
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--help"}, {"run", "--help"}, {"validate", "--help"}, {"show-default", "--help"}, {"plot", "--help"}}) {
    const CliResult r = run_cli(tmp.path(), args);
    EXPECT_EQ(r.rc, 0) << args.front() << " " << args.back() << "\n" << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args.front() << " " << args.back() << "\n" << r.out;
    if (args.size() == 2) EXPECT_NE(r.out.find(args.front()), std::string::npos) << r.out;
  }
  const CliResult v = run_cli(tmp.path(), {"--version"});
  EXPECT_EQ(v.rc, 0);
  EXPECT_EQ(v.out.rfind("tentacle ", 0), 0u) << v.out;
  EXPECT_FALSE(fs::exists(tmp.path() / "tentacle-out"));
}

// ---- numerical failure -------------------------------------------------------------------------------

// The default (Theorem 1, k2 = 8) with the control law sampled at controller.rate_hz = 1 kHz instead of
// continuous: the sampled-data loop is unstable and the run diverges early (measured: t = 0.006 s).
TEST(CliExit, DivergedRunExitsOneAndKeepsValidFilesUpToTheFailure) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"run", "--quiet", "--out", "o", "--set", "controller.timing=sampled",
                                           "--set", "controller.rate_hz=1000"});
  ASSERT_EQ(r.rc, 1) << r.err;
  const nlohmann::json summary = read_json(tmp / "o/summary.json");
  EXPECT_EQ(summary.at("status"), "diverged");
  const double t_fail = summary.at("failed_at").get<double>();
  EXPECT_EQ(summary.at("t_end").get<double>(), t_fail);
  const ScenarioSpec spec = parse_ok(read_text(tmp / "o/resolved.yaml"));
  EXPECT_LT(t_fail, spec.phases.at(0).duration);
  EXPECT_GT(t_fail, 0.0);
  // the message names the time: "... at t = <t_fail> s"
  const std::string message = summary.at("message").get<std::string>();
  const auto at = message.find("t = ");
  ASSERT_NE(at, std::string::npos) << message;
  double t_msg = 0.0;
  const std::string rest = message.substr(at + 4);
  ASSERT_TRUE(parse_number(rest.substr(0, rest.find(' ')), t_msg)) << message;
  EXPECT_EQ(t_msg, t_fail) << message;

  // timeseries.csv: every row complete and finite (or empty where a column does not apply), t <= t_fail
  const Csv ts = read_csv(tmp / "o/timeseries.csv");
  ASSERT_GE(ts.rows.size(), 1u);
  const int t = ts.column("t");
  ASSERT_GE(t, 0);
  double last_t = -1.0;
  for (std::size_t k = 0; k < ts.rows.size(); ++k) {
    const auto& row = ts.rows[k];
    ASSERT_EQ(row.size(), ts.header.size()) << "row " << k;
    for (std::size_t c = 0; c < row.size(); ++c) {
      double x = 0.0;
      if (row[c].empty() && static_cast<int>(c) != t) continue;
      EXPECT_TRUE(parse_number(row[c], x) && std::isfinite(x)) << ts.header[c] << " = '" << row[c] << "' in row " << k;
    }
    const double tk = number(row[t]);
    EXPECT_GT(tk, last_t) << "row " << k;
    last_t = tk;
  }
  EXPECT_LE(last_t, t_fail);
  // shapes.csv: the t = 0 snapshot, finite
  const Csv shapes = read_csv(tmp / "o/shapes.csv");
  const auto counts = snapshot_row_counts(shapes);
  ASSERT_FALSE(counts.empty());
  EXPECT_EQ(counts.front().first, 0.0);
  for (const auto& row : shapes.rows)
    for (const auto& cell : row) number(cell);
  for (const auto& [ts_k, rows] : counts) {
    EXPECT_LE(ts_k, t_fail);
    EXPECT_EQ(rows, spec.plant.nodes + 1);
  }
}

}  // namespace
}  // namespace tentacle
