// `tentacle check-gains`: exit 0 when the corrected conditions hold, 1 when not, 2 on bad input; text and JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

const std::string kSeq1 = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/seq1.yaml";

TEST(CliCheckGains, PapersGainsFailTheCorrectedTheorem1AtM10) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"check-gains", kSeq1});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.out.find("printed   ((4.3), (4.4), (A2.2))   HOLDS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alpha in (0.03465, 0.5228)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("corrected ((C1)-(C3))   FAILS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("binding (C2)"), std::string::npos) << r.out;
}

TEST(CliCheckGains, LargerK2MakesTheCorrectedTheorem1Hold) {
  // spec §7.5: k2 = 30 works at M = 10 (alpha ~0.84, gamma ~0.055)
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"check-gains", kSeq1, "--set", "controller.k2=30", "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["checks"].size(), 1u);
  const auto& corr = j["checks"][0]["corrected"];
  EXPECT_TRUE(corr["holds"].get<bool>());
  EXPECT_NEAR(corr["alpha_star"].get<double>(), 0.84, 0.02);
  EXPECT_NEAR(corr["gamma_star"].get<double>(), 0.055, 0.002);
}

TEST(CliCheckGains, ProblemBChecksBothChannelsOfTheorem2) {
  TempDir tmp;
  const CliResult r = run_cli(
      tmp.path(), {"check-gains", std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/problem_b_coil.yaml", "--json"});
  EXPECT_EQ(r.rc, 1) << r.err;  // M = 10: infeasible (spec §7.5)
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["checks"].size(), 2u);
  EXPECT_EQ(j["checks"][0]["theorem"].get<int>(), 2);
  EXPECT_EQ(j["checks"][1]["channel"].get<std::string>(), "q");
  // with M = 0 both corrected certificates hold
  const CliResult r0 = run_cli(tmp.path(), {"check-gains",
                                            std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/problem_b_coil.yaml",
                                            "--set", "controller.M=0"});
  EXPECT_EQ(r0.rc, 0) << r0.out;
}

TEST(CliCheckGains, SynthesisAndBadInput) {
  TempDir tmp;
  const CliResult s = run_cli(tmp.path(), {"check-gains", kSeq1, "--synthesize", "0.1", "--json"});
  EXPECT_EQ(s.rc, 1);  // the paper's gains still fail; the synthesis is informative
  const auto j = nlohmann::json::parse(s.out);
  EXPECT_TRUE(j["checks"][0]["synthesis"]["found"].get<bool>());
  const CliResult bad = run_cli(tmp.path(), {"check-gains", kSeq1, "--synthesize", "-1"});
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("--synthesize = -1: must be > 0"), std::string::npos) << bad.err;
  const CliResult bad2 = run_cli(tmp.path(), {"check-gains", kSeq1, "--set", "controller.k1=-3"});
  EXPECT_EQ(bad2.rc, 2);
  EXPECT_NE(bad2.err.find("controller.k1[0] = -3: must be >= 0"), std::string::npos) << bad2.err;
}

}  // namespace
}  // namespace tentacle
