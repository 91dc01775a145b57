// One task of a sweep (sweep/task_runner.hpp): its cells against the run loop's own summary, the same bytes on a
// second run, statuses instead of exceptions (invalid, diverged, crashed), empty cells where a metric does not apply.
#include <gtest/gtest.h>

#include <cmath>

#include "cli/cli_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/run.hpp"
#include "tentacle/sweep/sweep_plan.hpp"
#include "tentacle/sweep/task_runner.hpp"

namespace tentacle::sweep {
namespace {

using test::TempDir;

const char* kMap = R"(set:
  phases[0].duration: 0.3
  output.snapshots: []
axes:
  - {path: controller.k1, values: [[20, 20], [2000, 2000]]}
  - {path: plant.theta.EI, values: [0.1, -0.1]}
metrics: [status, message, t_end, t_fail, steps, warnings, initial_error, final_error, settling_time, peak_torque,
          unmodelled, certificate, final.tip_x, final.V]
)";

std::string cell(const SweepPlan& plan, const TaskResult& r, const std::string& name) {
  for (std::size_t i = 0; i < plan.columns.size(); ++i)
    if (plan.columns[i].name == name) return r.cells.at(i);
  ADD_FAILURE() << "no column " << name;
  return {};
}

double value(const std::string& c) {
  double x = 0.0;
  EXPECT_TRUE(test::parse_number(c, x) && std::isfinite(x)) << "not a finite number: '" << c << "'";
  return x;
}

TEST(SweepTask, CellsAreTheRunLoopsSummaryAndTheSameOnASecondRun) {
  const SweepPlan plan = plan_from_text(kMap, "", "task");
  ASSERT_EQ(plan.n_tasks, 4u);
  const TaskResult r = run_task(plan, 0);
  ASSERT_EQ(r.status, "finished") << cell(plan, r, "message");
  EXPECT_TRUE(r.finished());
  EXPECT_EQ(r.cells.size(), plan.columns.size());
  EXPECT_EQ(r.cells[0], "0");
  EXPECT_GT(r.wall_seconds, 0.0);

  // the same scenario through the bare run loop
  Diagnostics d;
  const ScenarioSpec spec = parse_scenario(plan.base_text, plan.overrides(0), d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  const Model model = compile(spec);
  Data data = make_data(model);
  const RunSummary s = run(model, data, {});
  EXPECT_EQ(cell(plan, r, "steps"), std::to_string(s.steps));
  EXPECT_EQ(cell(plan, r, "t_end"), format_number(s.t_end));
  EXPECT_EQ(cell(plan, r, "t_fail"), "");
  EXPECT_EQ(cell(plan, r, "message"), s.message);
  const std::string ph = s.phases.at(0).phase;
  EXPECT_EQ(cell(plan, r, "final_error." + ph), format_number(s.phases[0].final_error + 0.0));
  EXPECT_EQ(cell(plan, r, "initial_error." + ph), format_number(s.phases[0].initial_error + 0.0));
  EXPECT_EQ(cell(plan, r, "settling_time." + ph), format_number(s.phases[0].settling_time_2pct + 0.0));
  EXPECT_EQ(cell(plan, r, "peak_torque." + ph), format_number(s.phases[0].peak_abs_tau_theta + 0.0));
  EXPECT_GT(value(cell(plan, r, "unmodelled." + ph)), 0.0);
  EXPECT_GT(std::abs(value(cell(plan, r, "final.tip_x"))), 0.0);
  value(cell(plan, r, "final.V"));
  const std::string printed = cell(plan, r, "cert." + ph + ".theta.printed");
  EXPECT_TRUE(printed == "0" || printed == "1") << printed;
  value(cell(plan, r, "cert." + ph + ".theta.margin"));

  const TaskResult again = run_task(plan, 0);
  EXPECT_EQ(again.cells, r.cells);
}

TEST(SweepTask, AnInvalidScenarioAndADivergedRunAreStatusesNotExceptions) {
  const SweepPlan plan = plan_from_text(kMap, "", "task");
  const TaskResult invalid = run_task(plan, 1);
  EXPECT_EQ(invalid.status, "invalid");
  EXPECT_EQ(cell(plan, invalid, "message"), "plant.theta.EI = -0.1: must be > 0");
  EXPECT_EQ(cell(plan, invalid, "plant.theta.EI"), "-0.1");
  EXPECT_EQ(cell(plan, invalid, "steps"), "");
  EXPECT_EQ(cell(plan, invalid, "final.tip_x"), "");

  // k1 = 2000 with the default continuous law: finished or diverged, never an exception; sampled at 5 Hz: diverged
  std::string sampled = kMap;
  sampled.replace(sampled.find("  output.snapshots: []\n"), 23,
                  "  output.snapshots: []\n  controller.timing: sampled\n  controller.rate_hz: 5\n");
  const SweepPlan sp = plan_from_text(sampled, "", "sampled");
  const TaskResult diverged = run_task(sp, 2);
  ASSERT_EQ(diverged.status, "diverged") << cell(sp, diverged, "message");
  EXPECT_FALSE(diverged.finished());
  EXPECT_GT(value(cell(sp, diverged, "t_fail")), 0.0);
  EXPECT_EQ(cell(sp, diverged, "final.tip_x"), "") << "no final row after a numerical failure";
  EXPECT_THROW(run_task(sp, 4), std::out_of_range);
}

TEST(SweepTask, ACrashedRowHasItsParametersAndWhy) {
  const SweepPlan plan = plan_from_text(kMap, "", "task");
  const TaskResult r = crashed_result(plan, 3, "worker killed by signal 11 (Segmentation fault)");
  EXPECT_EQ(r.status, "crashed");
  EXPECT_EQ(r.cells[0], "3");
  EXPECT_EQ(cell(plan, r, "status"), "crashed");
  EXPECT_EQ(cell(plan, r, "message"), "worker killed by signal 11 (Segmentation fault)");
  EXPECT_EQ(cell(plan, r, "plant.theta.EI"), "-0.1");
  EXPECT_EQ(cell(plan, r, "seed"), plan.parameter_cells(3).back());
  EXPECT_EQ(cell(plan, r, "steps"), "");
}

TEST(SweepTask, KeepRunsWritesTheRunDirectoryWithTheSameCells) {
  TempDir tmp;
  const SweepPlan plan = plan_from_text(kMap, "", "task");
  TaskOptions o;
  o.run_dir = tmp / "task-0";
  const TaskResult kept = run_task(plan, 0, o);
  EXPECT_EQ(kept.cells, run_task(plan, 0).cells);
  EXPECT_EQ(test::read_json(tmp / "task-0/summary.json")["status"], "ok");
  EXPECT_EQ(run_task(plan, 0, o).cells, kept.cells) << "an earlier run directory is replaced";
}

}  // namespace
}  // namespace tentacle::sweep
