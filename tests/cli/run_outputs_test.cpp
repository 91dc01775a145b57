// `tentacle run`: the output directory contract of io/run_writer.hpp on the embedded default (Sequence 1),
// --set reaching the resolved file and the grid, and --quiet.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

// What the default scenario itself says (the embedded text, read through the library).
ScenarioSpec default_spec() { return parse_ok(default_scenario_yaml()); }

TEST(CliRun, DefaultScenarioWritesTheRunDirectoryInTentacleOut) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), {"run"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const fs::path dir = tmp.path() / "tentacle-out";  // --out defaults to ./tentacle-out
  for (const char* f : {"resolved.yaml", "timeseries.csv", "shapes.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;

  const nlohmann::json summary = read_json((dir / "summary.json").string());
  EXPECT_EQ(summary.at("status"), "ok");
  const ScenarioSpec spec = default_spec();
  ASSERT_EQ(spec.phases.size(), 1u);
  const double duration = spec.phases[0].duration;
  EXPECT_DOUBLE_EQ(summary.at("t_end").get<double>(), duration);
}

TEST(CliRun, TimeseriesHasTheDocumentedColumnsAndOneRowPerSample) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), {"run", "--quiet", "--out", "o"}).rc, 0);
  const Csv ts = read_csv(tmp / "o/timeseries.csv");
  for (const char* c : {"t", "tau_theta", "tau_q", "tip_x", "tip_y", "tip_z", "kappa_tip_theta", "kappa_tip_q"})
    EXPECT_GE(ts.column(c), 0) << "missing column " << c;
  ASSERT_GE(ts.column("t"), 0);

  const ScenarioSpec spec = default_spec();
  const double duration = spec.phases[0].duration, every = spec.output.sample_every;
  ASSERT_GT(every, 0.0);
  const auto n_samples = static_cast<std::size_t>(std::llround(duration / every)) + 1;  // t = 0 and t = end
  ASSERT_EQ(ts.rows.size(), n_samples);
  for (const auto& row : ts.rows) ASSERT_EQ(row.size(), ts.header.size());
  const int t = ts.column("t");
  EXPECT_EQ(number(ts.rows.front()[t]), 0.0);
  EXPECT_NEAR(number(ts.rows.back()[t]), duration, 1e-12);
  EXPECT_NEAR(number(ts.rows[1][t]), every, 1e-15);

  // t = 0: the arm starts straight and vertical (initial: straight), so the tip is at (0, 0, l), (2.2)
  const auto& first = ts.rows.front();
  EXPECT_NEAR(number(first[ts.column("tip_x")]), 0.0, 1e-12);
  EXPECT_NEAR(number(first[ts.column("tip_y")]), 0.0, 1e-12);
  EXPECT_NEAR(number(first[ts.column("tip_z")]), spec.plant.length, 1e-12);
}

TEST(CliRun, ShapesHaveNodesPlusOneRowsPerSnapshot) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), {"run", "--quiet", "--out", "o"}).rc, 0);
  const Csv shapes = read_csv(tmp / "o/shapes.csv");
  const std::vector<std::string> expected = {"t", "s", "theta", "q", "x", "y", "z", "kappa_theta", "kappa_q"};
  EXPECT_EQ(shapes.header, expected);

  const ScenarioSpec spec = default_spec();
  const auto counts = snapshot_row_counts(shapes);
  ASSERT_EQ(counts.size(), spec.output.snapshots.size());
  for (std::size_t k = 0; k < counts.size(); ++k) {
    EXPECT_NEAR(counts[k].first, spec.output.snapshots[k], 1e-12) << "snapshot " << k;
    EXPECT_EQ(counts[k].second, spec.plant.nodes + 1) << "snapshot at t = " << counts[k].first;
  }
  // the t = 0 snapshot: the straight vertical arm, theta = q = pi/2, r(s) = (0, 0, s), s from 0 to l
  const int n = spec.plant.nodes;
  for (int i = 0; i <= n; ++i) {
    const auto& row = shapes.rows.at(i);
    ASSERT_EQ(row.size(), expected.size());
    const double s = number(row[1]);
    EXPECT_NEAR(s, spec.plant.length * i / n, 1e-12);
    EXPECT_NEAR(number(row[2]), std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(number(row[3]), std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(number(row[4]), 0.0, 1e-12);
    EXPECT_NEAR(number(row[5]), 0.0, 1e-12);
    EXPECT_NEAR(number(row[6]), s, 1e-12);
  }
}

TEST(CliRun, ResolvedYamlValidatesAndEqualsTheDefaultSpec) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), {"run", "--quiet", "--out", "o"}).rc, 0);
  const CliResult v = run_cli(tmp.path(), {"validate", "o/resolved.yaml"});
  EXPECT_EQ(v.rc, 0) << v.err;
  EXPECT_TRUE(parse_ok(read_text(tmp / "o/resolved.yaml")) == default_spec());
}

TEST(CliRun, SetNodesReachesResolvedYamlAndTheShapeRows) {
  TempDir tmp;
  const auto args = concat({"run", "--quiet", "--out", "o", "--set", "plant.nodes=48"}, short_run("0.5", "[0, 0.5]"));
  const CliResult r = run_cli(tmp.path(), args);
  ASSERT_EQ(r.rc, 0) << r.err;
  const ScenarioSpec resolved = parse_ok(read_text(tmp / "o/resolved.yaml"));
  EXPECT_EQ(resolved.plant.nodes, 48);
  EXPECT_EQ(resolved.phases.at(0).duration, 0.5);
  const auto counts = snapshot_row_counts(read_csv(tmp / "o/shapes.csv"));
  ASSERT_EQ(counts.size(), 2u);
  for (const auto& [t, rows] : counts) EXPECT_EQ(rows, 49) << "snapshot at t = " << t;
}

TEST(CliRun, QuietPrintsNothingOnStderr) {
  TempDir tmp;
  const CliResult loud = run_cli(tmp.path(), {"run", "--out", "loud"});
  ASSERT_EQ(loud.rc, 0) << loud.err;
  EXPECT_NE(loud.err.find(default_spec().name), std::string::npos) << "without --quiet the final report names the scenario:\n"
                                                       << loud.err;
  const CliResult quiet = run_cli(tmp.path(), {"run", "--quiet", "--out", "quiet"});
  ASSERT_EQ(quiet.rc, 0);
  EXPECT_EQ(quiet.err, "");
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "quiet/summary.json"));
}

}  // namespace
}  // namespace tentacle
