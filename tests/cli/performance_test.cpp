// summary.json's per-phase "performance" block agrees with timeseries.csv.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

TEST(CliSummary, PerformanceBlockMatchesTheTimeseries) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet"}, short_run("2", "[0]")));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = nlohmann::json::parse(read_text(tmp / "tentacle-out/summary.json"));
  const Csv ts = read_csv(tmp / "tentacle-out/timeseries.csv");
  const int ce = ts.column("wsv_err_theta"), ct = ts.column("tau_theta"), cT = ts.column("t");
  ASSERT_GE(ce, 0);
  const auto& p = s["performance"][0];
  EXPECT_EQ(p["error"].get<std::string>(), "wsv_err_theta");
  EXPECT_EQ(p["final_error"].get<double>(), number(ts.rows.back()[ce]));
  EXPECT_EQ(p["initial_error"].get<double>(), number(ts.rows.front()[ce]));
  double peak = 0.0, last = 0.0;
  const double e0 = number(ts.rows.front()[ce]), ef = number(ts.rows.back()[ce]);
  for (const auto& row : ts.rows) {
    peak = std::max(peak, std::abs(number(row[ct])));
    if (std::abs(number(row[ce]) - ef) > 0.02 * std::abs(e0 - ef)) last = number(row[cT]);
  }
  EXPECT_EQ(p["peak_abs_tau_theta"].get<double>(), peak);
  EXPECT_DOUBLE_EQ(p["settling_time_2pct"].get<double>(), last);
  // the Sequence 1 error decays as e0 exp(-2.51 t) (spec §8): it is within 2 % of the change e0 - ef of its
  // final value ef once exp(-2.51 t) = 0.02 + 0.98 ef / e0
  EXPECT_NEAR(last, -std::log(0.02 + 0.98 * ef / e0) / 2.51, 0.02);
}

}  // namespace
}  // namespace tentacle

namespace tentacle {
namespace {

using namespace test;

TEST(CliSummary, ChartSingularityIsReportedNotPassedThrough) {
  // q(l) = pi/2 - pi/2 = 0 at the tip: the tangent lies along +Y and theta is undefined there (spec §2)
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"run", std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/problem_b_coil.yaml",
                                           "--quiet", "--set", "plant.initial={kind: constant_curvature, kappa: [0, -1.5707963267948966]}",
                                           "--set", "phases[0].duration=0.01", "--set", "output.snapshots=[]"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = nlohmann::json::parse(read_text(tmp / "tentacle-out/summary.json"));
  ASSERT_EQ(s["warnings"].size(), 1u);
  EXPECT_EQ(s["warnings"][0]["kind"], "singular_position");
  EXPECT_EQ(s["warnings"][0]["first_time"].get<double>(), 0.0);
  EXPECT_EQ(s["warnings"][0]["message"].get<std::string>().rfind("singular position: the arm reached the chart singularity", 0), 0u);
  const Csv ts = read_csv(tmp / "tentacle-out/timeseries.csv");
  EXPECT_EQ(ts.rows.front()[ts.column("singular")], "1");
  // and a regular run has no warning
  const CliResult ok = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "b"}, short_run("0.1", "[0]")));
  EXPECT_TRUE(nlohmann::json::parse(read_text(tmp / "b/summary.json"))["warnings"].empty());
}

}  // namespace
}  // namespace tentacle
