// The warnings tier at the CLI: validation warnings printed as "warning: ..." with exit code 0, runtime
// warnings in summary.json's "warnings" (kind, count, first_time, worst, message); output.timeseries: false.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

const std::vector<std::string> kCoarse = {"--set", "plant.nodes=8", "--set",
                                          "plant.initial={kind: constant_curvature, kappa: [5, 0]}", "--set",
                                          "phases[0].duration=0.05", "--set", "output.snapshots=[]",
                                          "--set", "sensors.angle_network.width=0.25"};
const std::string kCoarseWarning =
    "warning: plant.initial.kappa[0] = 5: turns more than 0.5 rad between neighbouring nodes (|kappa| l / "
    "plant.nodes = 0.625): the grid does not resolve the arm; raise plant.nodes\n";

TEST(CliWarnings, ValidatePrintsWarningsAndStaysValid) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), concat({"validate", std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/seq1.yaml"}, kCoarse));
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find(": valid"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, kCoarseWarning);
}

// The reproduction: a file with only a name, run with Theorem 1 on the defaults (sampled at 1 kHz, k2 = 8)
// diverges; validate says so before the run (the zero-order-hold closed loop's spectral radius, sim/warnings.hpp).
TEST(CliWarnings, ValidateWarnsOfAnUnstableSampledLoopThatThenDiverges) {
  TempDir tmp;
  std::ofstream(tmp / "minimal.yaml") << "name: minimal\n";
  const std::vector<std::string> args = {tmp / "minimal.yaml", "--set", "controller.kind=theorem1"};
  const CliResult v = run_cli(tmp.path(), concat({"validate"}, args));
  EXPECT_EQ(v.rc, 0) << v.err;
  EXPECT_EQ(v.err.rfind("warning: sampled loop unstable: the zero-order-hold closed loop of 1 phase has spectral radius ", 0), 0u)
      << v.err;
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet"}, args));
  EXPECT_EQ(r.rc, 1) << r.err;  // diverged, as the warning said
  const auto s = nlohmann::json::parse(read_text(tmp / "tentacle-out/summary.json"));
  EXPECT_EQ(s["status"], "diverged");
  // at 10 kHz (dt = 1e-4) the same loop is stable: no warning
  const CliResult fast = run_cli(tmp.path(), concat({"validate"}, {tmp / "minimal.yaml", "--set",
                                                                   "controller.kind=theorem1", "--set",
                                                                   "controller.rate_hz=10000", "--set", "integrator.dt=1e-4"}));
  EXPECT_EQ(fast.rc, 0) << fast.err;
  EXPECT_EQ(fast.err, "");
}

TEST(CliWarnings, RunPrintsValidationWarningsAndWritesRuntimeOnesToTheSummary) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet"}, kCoarse));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, kCoarseWarning);
  const auto s = nlohmann::json::parse(read_text(tmp / "tentacle-out/summary.json"));
  ASSERT_EQ(s["warnings"].size(), 1u) << s["warnings"].dump();
  const auto& w = s["warnings"][0];
  EXPECT_EQ(w["kind"], "under_resolved_shape");
  EXPECT_EQ(w["first_time"].get<double>(), 0.0);
  EXPECT_GT(w["count"].get<long long>(), 0);
  EXPECT_GE(w["worst"].get<double>(), 0.625 - 1e-12);  // 5 rad/m x 1/8 m at t = 0, more as the arm moves
  EXPECT_EQ(w["message"].get<std::string>().rfind("under-resolved shape: neighbouring tangents more than 0.5 rad apart in ", 0), 0u);
  // without --quiet the runtime warning is printed too
  const CliResult loud = run_cli(tmp.path(), concat({"run", "--out", "loud"}, kCoarse));
  EXPECT_NE(loud.err.find("warning: under-resolved shape: "), std::string::npos) << loud.err;
}

TEST(CliWarnings, TorqueSaturationInTheSummary) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--set", "controller.timing=sampled", "--set",
                                                  "controller.rate_hz=10000", "--set", "integrator.dt=1e-4", "--set",
                                                  "controller.torque_limit=0.5"},
                                                 short_run("0.2", "[0]")));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = nlohmann::json::parse(read_text(tmp / "tentacle-out/summary.json"));
  ASSERT_EQ(s["warnings"].size(), 1u) << s["warnings"].dump();
  const auto& w = s["warnings"][0];
  EXPECT_EQ(w["kind"], "torque_saturation");
  EXPECT_EQ(w["worst"].get<double>(), 0.5);
  // the written torque shows the saturated rows
  const Csv ts = read_csv(tmp / "tentacle-out/timeseries.csv");
  const int ct = ts.column("tau_theta");
  long long at_limit = 0;
  for (std::size_t i = 1; i < ts.rows.size(); ++i) at_limit += std::abs(number(ts.rows[i][ct])) == 0.5;
  EXPECT_GT(at_limit, 0);
  // counted at every step (0.1 ms), rows every 1 ms: ten saturated steps between saturated rows
  EXPECT_GE(w["count"].get<long long>(), 10 * (at_limit - 1));
}

TEST(CliWarnings, TimeseriesOffKeepsTheSummaryComplete) {
  TempDir tmp;
  const CliResult on = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "on"}, short_run("0.5", "[0]")));
  const CliResult off = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "off", "--set", "output.timeseries=false"},
                                                   short_run("0.5", "[0]")));
  ASSERT_EQ(on.rc, 0) << on.err;
  ASSERT_EQ(off.rc, 0) << off.err;
  EXPECT_TRUE(fs::is_regular_file(tmp / "on/timeseries.csv"));
  EXPECT_FALSE(fs::exists(tmp / "off/timeseries.csv"));
  EXPECT_EQ(read_text(tmp / "on/shapes.csv"), read_text(tmp / "off/shapes.csv"));
  auto a = nlohmann::json::parse(read_text(tmp / "on/summary.json"));
  auto b = nlohmann::json::parse(read_text(tmp / "off/summary.json"));
  a.erase("wall_seconds");
  b.erase("wall_seconds");
  EXPECT_EQ(a, b);
  EXPECT_NE(read_text(tmp / "off/resolved.yaml").find("timeseries: false"), std::string::npos);
}

}  // namespace
}  // namespace tentacle
