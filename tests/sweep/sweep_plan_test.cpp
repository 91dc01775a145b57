// A sweep file, checked and expanded (sweep/sweep_spec.hpp, sweep/sweep_plan.hpp): the task order, each task's
// overrides and cells, the columns, the draws, the fingerprint; the bad corpus tests/data/bad_sweep/*.yaml.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sweep/sweep_plan.hpp"

namespace tentacle::sweep {
namespace {

SweepPlan plan_of(const std::string& text) { return plan_from_text(text, test::source_path("scenarios/sweeps"), "t"); }

TEST(SweepPlan, CrossVariesTheLastAxisFastestAndRepeatsTheDrawsAtEveryGridPoint) {
  const SweepPlan p = plan_of(R"(
set:
  phases[0].duration: 0.2
  output.snapshots: []
axes:
  - {path: controller.k1, values: [10, 20, 30]}
  - {path: controller.k2, linspace: [1, 2, 2]}
random:
  samples: 4
  design: latin_hypercube
  draws: [{path: plant.theta.EI, dist: normal, mean: 0.1, std: 0.01}]
seed: 9
metrics: [status, final_error, certificate, final.tip_x]
)");
  EXPECT_EQ(p.n_grid, 6u);
  EXPECT_EQ(p.n_samples, 4u);
  EXPECT_EQ(p.n_tasks, 24u);
  EXPECT_EQ(p.grid_index(0), (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(p.grid_index(4), (std::vector<std::size_t>{0, 1}));  // sample 0 of grid point 1: k2 moved first
  EXPECT_EQ(p.grid_index(8), (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(p.grid_index(23), (std::vector<std::size_t>{2, 1}));
  // task 9: grid point 2 (k1 = 20, k2 = 1), sample 1
  const auto o = p.overrides(9);
  ASSERT_EQ(o.size(), 2u + 2u + 1u + 1u);
  EXPECT_EQ(o[0], "phases[0].duration=0.2");
  EXPECT_EQ(o[1], "output.snapshots=[]");
  EXPECT_EQ(o[2], "controller.k1=20");
  EXPECT_EQ(o[3], "controller.k2=1");
  EXPECT_EQ(o[4], "plant.theta.EI=" + format_number(p.draw_values[1][0]));
  EXPECT_EQ(o[5], "seed=" + std::to_string(task_seed(9, 9)));
  EXPECT_EQ(p.overrides(5)[4], o[4]);  // the same draw at every grid point (sample 1)
  EXPECT_NE(p.overrides(8)[4], o[4]);
  // the override texts read back as the values
  Diagnostics d;
  const ScenarioSpec s = parse_scenario(p.base_text, o, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(s.controller.k1[0], 20.0);
  EXPECT_EQ(s.plant.theta.EI, p.draw_values[1][0]);
  EXPECT_EQ(s.seed, task_seed(9, 9));
  // the cells of the parameter columns, and the header
  EXPECT_EQ(p.parameter_cells(9), (std::vector<std::string>{"20", "1", format_number(p.draw_values[1][0]),
                                                            std::to_string(task_seed(9, 9))}));
  EXPECT_EQ(p.header(), (std::vector<std::string>{"task", "controller.k1", "controller.k2", "plant.theta.EI", "seed",
                                                  "status", "final_error.sequence1", "cert.sequence1.theta.printed",
                                                  "cert.sequence1.theta.corrected", "cert.sequence1.theta.gamma",
                                                  "cert.sequence1.theta.margin", "final.tip_x"}));
  EXPECT_THROW(p.overrides(24), std::out_of_range);
}

TEST(SweepPlan, ZipPairsTheAxesAndTheSpacingsAreExact) {
  const SweepPlan p = plan_of(R"(
axes:
  - {path: controller.k1, logspace: [0, 2, 3]}
  - {path: controller.k2, range: [4, 8, 2]}
combine: zip
seed_path: ""
)");
  EXPECT_EQ(p.n_tasks, 3u);
  EXPECT_EQ(p.spec.axes[0].values, (std::vector<std::string>{"1", "10", "100"}));
  EXPECT_EQ(p.spec.axes[1].values, (std::vector<std::string>{"4", "6", "8"}));
  EXPECT_EQ(p.overrides(2), (std::vector<std::string>{"controller.k1=100", "controller.k2=8"}));
  const auto h = p.header();
  EXPECT_EQ(h[0], "task");
  EXPECT_EQ(std::count(h.begin(), h.end(), "seed"), 0);  // seed_path "": no seed column
}

TEST(SweepPlan, TheFingerprintFollowsTheSweepAndTheBase) {
  const std::string text = "axes: [{path: controller.k1, values: [10, 20]}]\n";
  const SweepPlan a = plan_of(text), b = plan_of(text);
  EXPECT_EQ(a.fingerprint.size(), 16u);
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_NE(plan_of(text + "# a comment\n").fingerprint, a.fingerprint);  // the file's bytes
  EXPECT_NE(plan_of("base: ../paper/seq2.yaml\n" + text).fingerprint, a.fingerprint);
}

TEST(SweepPlan, EveryShippedSweepFileIsValid) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("scenarios/sweeps"))) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW({
      const SweepPlan p = load_plan(e.path().string());
      EXPECT_GE(p.n_tasks, 2u) << e.path();
    }) << e.path();
  }
  EXPECT_GE(n, 3u);
}

// tests/data/bad_sweep/*.yaml: each `# expect:` line is reported exactly (reading + make_plan), and nothing twice
class BadSweep : public testing::TestWithParam<std::string> {};

std::vector<std::string> bad_sweeps() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("tests/data/bad_sweep")))
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST_P(BadSweep, ReportsEveryExpectedLine) {
  const std::string path = test::source_path("tests/data/bad_sweep/" + GetParam());
  const auto expected = test::expect_lines(test::read_text(path));
  ASSERT_FALSE(expected.empty()) << GetParam() << " has no '# expect:' line";
  Diagnostics d;
  std::string text;
  const SweepSpec s = load_sweep_file(path, d, &text);
  if (d.ok()) (void)make_plan(s, text, d);
  ASSERT_FALSE(d.ok());
  std::vector<std::string> got;
  std::istringstream in(d.to_string());
  for (std::string line; std::getline(in, line);) got.push_back(line);
  for (const auto& e : expected)
    EXPECT_NE(std::find(got.begin(), got.end(), e), got.end()) << "missing: " << e << "\ngot:\n" << d.to_string();
  auto sorted = got;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << d.to_string();
  EXPECT_THROW(load_plan(path), InputError);
}

INSTANTIATE_TEST_SUITE_P(Files, BadSweep, testing::ValuesIn(bad_sweeps()), [](const auto& info) {
  return info.param.substr(0, info.param.size() - 5);
});

}  // namespace
}  // namespace tentacle::sweep
