// The vertebra chain under the paper's controllers: the Section 6 experiment, the design model's statics
// against the chain's, and the model-mismatch scenarios.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"
#include "tentacle/plant/distributed_statics.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;
using testing::run_all;

double film(const Data& d, int k) { return d.readings.film_kappa[static_cast<std::size_t>(k)]; }

TEST(Experiment, ReachesOnePointFourThenMinusTwoPointTwoFiveOnTheRespectiveSensors) {
  const Model m = compile(load_repo_scenario("scenarios/paper/experiment.yaml"));
  ASSERT_TRUE(m.is_chain);
  Data d = make_data(m);
  double end_step1 = 0.0, lock_min = 1e9, lock_max = -1e9;
  run_all(m, d, [&](const Data& x) {
    if (x.step == m.phases[1].first_step) end_step1 = film(x, 0);
    if (x.phase == 1) {
      lock_min = std::min(lock_min, film(x, 0));
      lock_max = std::max(lock_max, film(x, 0));
    }
  });
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_NEAR(end_step1, 1.4, 0.01 * 1.4);          // Fig. 15
  EXPECT_NEAR(film(d, 1), -2.25, 0.01 * 2.25);      // Fig. 16
  EXPECT_LT(lock_max - lock_min, 1e-3);             // both segments locked: nothing moves
  EXPECT_NEAR(film(d, 0), 1.4, 0.1);                // segment 1 stays locked in Step 2 (a slip bounded by friction)
  // the ADC reading returns the film curvature to within its resolution
  EXPECT_NEAR(film(d, 1), d.chain.films[1].curvature, 1e-3);
}

TEST(Experiment, ReleasingTheMotorAfterTheLockRunsThrough) {
  // the rig's default safe state after the lock phase: zero torque, segment 1 locked, segment 2 free under gravity.
  // A joint of segment 2 sits at the stick/slip boundary (the force to hold it just above mu_s N, the kinetic friction
  // too weak to keep it sliding); its active set used to cycle until the substep failed at t = 0.584 s
  // ("did not converge even at the smallest substep"). Now the run goes through, the locked segment holds and the
  // free one hangs still at the end, its joints stuck (a zero-torque equilibrium under gravity and friction).
  const std::vector<std::string> o{"phases[0].duration=0.4", "phases[1].duration=0.1",
                                   "phases[1].torque={kind: constant, value: [0, 0]}", "phases[2].duration=1.5",
                                   "phases[2].controller.kind=none", "output.snapshots=[0.0]"};
  const Model m = compile(load_repo_scenario("scenarios/paper/experiment.yaml", o));
  Data d = make_data(m);
  double film0_at_lock = 0.0;
  run_all(m, d, [&](const Data& x) {
    if (x.step == m.phases[2].first_step) film0_at_lock = film(x, 0);
  });
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_NEAR(film(d, 0), film0_at_lock, 0.05);  // segment 1 stays locked
  EXPECT_LT(d.chain.v.cwiseAbs().maxCoeff(), 1e-3);  // at rest after 1.5 s
  EXPECT_NEAR(d.chain.current[0], 0.0, 1e-12);    // the motor released
  // what the tendons still carry is the pulley's friction holding them (at most its Coulomb torque through the cables)
  const auto& cs = m.chain.spec;
  EXPECT_LE(std::abs(applied_torque(m, d)[0]), cs.motor.coulomb_friction * cs.tendon.cable_radius / cs.motor.pulley_radius);
}

TEST(ChainAgainstDesignModel, StaticsWithALockedDistalSegmentUnderGravity) {
  // the design model (distributed, physical gravity, locked suffix whose weight acts on the free end) and the
  // rig chain under the same tip couple: the film reading of segment 1 agrees within the chain's first-order
  // discretisation (24 vertebrae)
  const std::vector<std::string> o{"controller.kind=none", "phases[0].locked=[2]",
                                   "phases[0].torque={kind: constant, value: [1.2, 0]}", "phases[0].duration=6",
                                   "phases[1].controller.kind=none", "phases[1].duration=0.25",
                                   "phases[2].controller.kind=none", "phases[2].duration=0.25",
                                   "plant.chain.actuator=tip_couple", "plant.chain.joint_damping=5",
                                   "output.snapshots=[]"};
  const Model m = compile(load_repo_scenario("scenarios/paper/experiment.yaml", o));
  Data d = make_data(m);
  while (d.step < m.phases[1].first_step && step(m, d) == RunStatus::kRunning) {
  }
  ASSERT_EQ(d.status, RunStatus::kRunning);
  std::array<Eigen::VectorXd, 2> w{Eigen::VectorXd::Constant(m.plant.n_nodes, 1.5707963267948966),
                                   Eigen::VectorXd::Constant(m.plant.n_nodes, 1.5707963267948966)};
  ASSERT_TRUE(solve_static(m.plant, m.phases[0].layout, {1.2, 0.0}, w).ok);
  // film 1 over the upper element of segment 1: vertebra centres 11.5 d and 10.5 d
  const double dd = 1.0 / 24, ds = m.plant.ds;
  auto at = [&](double s) {
    const int i = static_cast<int>(std::floor(s / ds));
    return w[0](i) + (s - i * ds) / ds * (w[0](i + 1) - w[0](i));
  };
  const double pde = (at(11.5 * dd) - at(10.5 * dd)) / dd;
  EXPECT_NEAR(film(d, 0) / pde, 1.0, 0.03) << "chain " << film(d, 0) << " pde " << pde;
}

TEST(ModelMismatch, Sequence1OnTheChainSettlesWithAResidualError) {
  const Model m = compile(load_repo_scenario("scenarios/chain/seq1.yaml"));
  Data d = make_data(m);
  run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  const double err = d.designs[0].t1.gains.wsv_d[0] - m.phases[0].network.wsv.dot(d.chain_w[0]);
  // the distributed model's +C omega term and I_rho are absent on the chain: the loop settles off target
  EXPECT_GT(std::abs(err), 0.01);
  EXPECT_LT(std::abs(err), 0.2);
}

TEST(ModelMismatch, ProblemBLawCannotBeSampledOnTheChain) {
  // K2 = 8 on the rate of a one-vertebra curvature acts on the last vertebra's inertia (2.7e-5 kg m^2): a pole
  // near K2 / (L_s I) ~ 7e6 1/s, beyond any sampled controller; the run must stop as a numerical failure
  const Model m = compile(load_repo_scenario("scenarios/chain/problem_b_coil.yaml"));
  Data d = make_data(m);
  run_all(m, d);
  EXPECT_TRUE(d.status == RunStatus::kSolverFailed || d.status == RunStatus::kDiverged ||
              d.status == RunStatus::kNonFinite)
      << to_string(d.status);
  EXPECT_LT(d.t_fail, 0.01);
}

}  // namespace
}  // namespace tentacle
