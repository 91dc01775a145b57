// Perturbations between steps (sim/perturbation.hpp): a live tip force equals the scenario's constant tip load on
// both plants, a new target moves the Theorem 2 loop and the Theorem 1 design, chain locks override the phase's
// pressures until the phase ends, and what cannot apply is refused with a message.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"
#include "tentacle/sim/perturbation.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;
using testing::run_all;

ScenarioSpec parse_ok(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  Diagnostics diags;
  ScenarioSpec s = parse_scenario(yaml, sets, diags);
  EXPECT_TRUE(diags.ok()) << diags.to_string();
  return s;
}

// open loop, so the design does not see the load: only the plant's physics differs between the two runs
const char* kOpenLoop = R"yaml(name: push
plant: {dimension: 3, nodes: 48, vertebrae: 24}
integrator: {dt: 1.0e-3}
controller: {kind: none}
loads:
  - {kind: point, force: [0.03, -0.02, -0.05]}
phases:
  - {name: a, duration: 0.4, torque: {kind: constant, value: [0.01, 0.0]}}
)yaml";

TEST(TipForce, OnTheDistributedPlantEqualsAConstantTipLoad) {
  const ScenarioSpec loaded = parse_ok(kOpenLoop);
  ScenarioSpec bare = loaded;
  bare.loads.clear();
  const Model ml = compile(loaded), mb = compile(bare);
  Data dl = make_data(ml), db = make_data(mb);
  const Eigen::Vector3d f(0.03, -0.02, -0.05);
  ASSERT_TRUE(set_tip_force(mb, db, f).ok);
  EXPECT_TRUE(tip_force(mb, db).isApprox(f));
  ASSERT_EQ(run_all(ml, dl), RunStatus::kFinished) << dl.message;
  ASSERT_EQ(run_all(mb, db), RunStatus::kFinished) << db.message;
  double moved = 0.0, diff = 0.0;
  Data rest = make_data(mb);  // the unloaded arm under the same torque, to show the push matters
  ASSERT_EQ(run_all(mb, rest), RunStatus::kFinished);
  for (int ch = 0; ch < 2; ++ch) {
    diff = std::max(diff, (dl.plant.w[ch] - db.plant.w[ch]).cwiseAbs().maxCoeff());
    moved = std::max(moved, (rest.plant.w[ch] - db.plant.w[ch]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(diff, 1e-12);
  EXPECT_GT(moved, 1e-2);
  // zero releases it: then the run is the unloaded one
  Data released = make_data(mb);
  ASSERT_TRUE(set_tip_force(mb, released, f).ok);
  ASSERT_TRUE(set_tip_force(mb, released, Eigen::Vector3d::Zero()).ok);
  ASSERT_EQ(run_all(mb, released), RunStatus::kFinished);
  EXPECT_EQ(released.plant.w[0], rest.plant.w[0]);
}

TEST(TipForce, OnTheChainEqualsAConstantTipLoadInTheWorldFrame) {
  // the cantilever: a rotated base (+Z along world +X), the end load in world coordinates
  const ScenarioSpec loaded = load_repo_scenario("scenarios/chain/cantilever_loads.yaml",
                                                 {"phases[0].duration=0.5", "plant.vertebrae=20", "output.snapshots=[0.0]"});
  ScenarioSpec bare = loaded;
  bare.loads.clear();
  const Model ml = compile(loaded), mb = compile(bare);
  Data dl = make_data(ml), db = make_data(mb);
  ASSERT_TRUE(set_tip_force(mb, db, Eigen::Vector3d(0.0, 0.0, -1.5)).ok);
  ASSERT_EQ(run_all(ml, dl), RunStatus::kFinished) << dl.message;
  ASSERT_EQ(run_all(mb, db), RunStatus::kFinished) << db.message;
  EXPECT_LT((dl.chain.q - db.chain.q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(db.chain.q.cwiseAbs().maxCoeff(), 1e-2);  // it bent
}

TEST(TipForce, NonFiniteAndStoppedRunsAreRefused) {
  const Model m = compile(parse_ok(kOpenLoop));
  Data d = make_data(m);
  const PerturbResult r = set_tip_force(m, d, Eigen::Vector3d(0.0, std::nan(""), 0.0));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("push: the force must be finite"), std::string::npos) << r.message;
  EXPECT_TRUE(tip_force(m, d).isZero(0.0));
  run_all(m, d);
  const PerturbResult s = set_tip_force(m, d, Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.message, "the run has stopped (ok)");
}

// the default arm (planar) under Theorem 2 on the tip curvature sensor, continuous
ScenarioSpec theorem2_spec(double duration) {
  return parse_ok(default_scenario_yaml(),
                  {"controller.kind=theorem2", "controller.kappa_tip=[3.0, 0.0]", "controller.k1=[0.5, 0.5]",
                   "controller.k2=[0.05, 0.05]", "phases[0].duration=" + std::to_string(duration), "output.snapshots=[0.0]"});
}

TEST(Target, Theorem2TipCurvatureMovesToTheNewTarget) {
  const Model m = compile(theorem2_spec(3.0));
  Data d = make_data(m);
  ASSERT_EQ(d.status, RunStatus::kRunning) << d.message;
  double at_change = 0.0;
  while (step(m, d) == RunStatus::kRunning) {
    if (d.step == 1500) {
      at_change = d.readings.kappa_m[0];
      const PerturbResult r = set_target(m, d, {1.0, 0.0});
      ASSERT_TRUE(r.ok) << r.message;
      EXPECT_EQ(d.designs.back().t2.gains.kappa_d[0], 1.0);
      double e = 0.0;
      ASSERT_TRUE(controller_error(m, d, e));
      EXPECT_NEAR(e, 1.0 - d.readings.kappa_m[0], 1e-15);  // the error columns follow the new target
    }
  }
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_NEAR(at_change, 3.0, 0.05);
  EXPECT_NEAR(d.readings.kappa_m[0], 1.0, 0.05);
}

TEST(Target, Theorem1ConstantCurvatureRedesignsAndOtherPhasesRefuse) {
  const Model m = compile(parse_ok(default_scenario_yaml(), {"phases[0].duration=0.2", "output.snapshots=[0.0]"}));
  Data d = make_data(m);
  const double before = d.designs.back().t1.kappa_target[0];
  ASSERT_TRUE(set_target(m, d, {-2.0, 0.0}).ok);
  EXPECT_NE(d.designs.back().t1.kappa_target[0], before);
  EXPECT_EQ(run_all(m, d), RunStatus::kFinished) << d.message;

  const Model open = compile(parse_ok(kOpenLoop));
  Data o = make_data(open);
  const PerturbResult r = set_target(open, o, {1.0, 0.0});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "target: phase 'a' is open loop (controller.kind = none): it has no target curvature");
  const PerturbResult nan = set_target(m, o, {std::nan(""), 0.0});
  EXPECT_FALSE(nan.ok);
}

TEST(SegmentLock, ChainPressureOverridesThePhaseUntilItEnds) {
  const Model m = compile(load_repo_scenario("scenarios/paper/experiment.yaml",
                                             {"phases[0].duration=0.02", "phases[1].duration=0.02",
                                              "phases[2].duration=0.02", "output.snapshots=[0.0]"}));
  ASSERT_TRUE(m.is_chain);
  Data d = make_data(m);
  const double pmax = m.spec.plant.chain.pneumatic.max_pressure;
  const std::vector<double> phase0 = d.chain_input.pressure;
  ASSERT_EQ(phase0.size(), 2u);
  ASSERT_TRUE(set_segment_lock(m, d, 1, true).ok);
  EXPECT_EQ(d.chain_input.pressure[0], pmax);
  ASSERT_TRUE(set_segment_lock(m, d, 2, false).ok);
  EXPECT_EQ(d.chain_input.pressure[1], 0.0);
  while (d.step < m.phases[1].first_step) ASSERT_EQ(step(m, d), RunStatus::kRunning);
  EXPECT_EQ(d.chain_input.pressure[1], 0.0);  // still this phase's override
  EXPECT_GT(d.chain.pressure[0], 0.0);        // the pressure builds up
  ASSERT_EQ(step(m, d), RunStatus::kRunning);  // phase 1 begins: its own pressures
  EXPECT_EQ(d.chain_input.pressure, m.phases[1].pressures);

  const PerturbResult out = set_segment_lock(m, d, 3, true);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.message, "lock: segment must be in 1..2, got 3");
}

TEST(SegmentLock, TheDistributedPlantRefusesWithAReason) {
  const Model m = compile(parse_ok(kOpenLoop));
  Data d = make_data(m);
  const PerturbResult r = set_segment_lock(m, d, 1, true);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("live locking needs plant.kind = chain"), std::string::npos) << r.message;
}

TEST(Perturbation, RunLoopCallsTheSourceAfterStartAndEveryRunningStep) {
  const Model m = compile(parse_ok(kOpenLoop, {"phases[0].duration=0.01"}));
  Data d = make_data(m);
  struct Counter : PerturbationSource {
    std::vector<long long> steps;
    void apply(const Model& mm, Data& dd) override {
      steps.push_back(static_cast<long long>(dd.step));
      if (dd.step == 3) EXPECT_TRUE(set_tip_force(mm, dd, Eigen::Vector3d(0.0, 0.0, 0.1)).ok);
    }
  } counter;
  RunControl rc;
  rc.perturbation = &counter;
  const RunSummary s = run(m, d, {}, rc);
  EXPECT_TRUE(s.finished());
  ASSERT_EQ(counter.steps.size(), 10u);  // 0 (after on_start) .. 9; not after the last step
  for (std::size_t i = 0; i < counter.steps.size(); ++i) EXPECT_EQ(counter.steps[i], static_cast<long long>(i));
  EXPECT_TRUE(tip_force(m, d).isApprox(Eigen::Vector3d(0.0, 0.0, 0.1)));
}

}  // namespace
}  // namespace tentacle
