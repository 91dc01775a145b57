// The shipped scenarios and the embedded default through the CLI: `tentacle validate` on every
// scenarios/**/*.yaml, and `tentacle show-default` against scenarios/paper/seq1.yaml.
#include <gtest/gtest.h>

#include <algorithm>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(source_path("scenarios")))
    // scenarios/sweeps/ holds sweep files, not scenarios (tests/sweep/sweep_plan_test.cpp checks them)
    if (e.path().parent_path().filename() != "sweeps" && e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CliScenarios, EveryShippedScenarioValidates) {
  TempDir tmp;
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 3u);  // at least scenarios/paper/{seq1,seq2,problem_b_coil}.yaml
  for (const auto& f : files) {
    const CliResult r = run_cli(tmp.path(), {"validate", f});
    EXPECT_EQ(r.rc, 0) << f << "\n" << r.err;
    EXPECT_NE(r.out.find(": valid"), std::string::npos) << f << "\n" << r.out;
    EXPECT_EQ(r.err, "") << f;
  }
}

TEST(CliScenarios, ShowDefaultPrintsSequenceOne) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"show-default"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const ScenarioSpec shown = parse_ok(r.out);
  const ScenarioSpec seq1 = parse_ok(read_text(source_path("scenarios/paper/seq1.yaml")));
  EXPECT_TRUE(shown == seq1);
  EXPECT_EQ(shown.name, "seq1");
}

}  // namespace
}  // namespace tentacle
