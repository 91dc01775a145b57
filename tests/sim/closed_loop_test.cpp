// The closed loop: the controller sees readings only; continuous and sampled timing agree; seeded noise.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"
#include "tentacle/control/theorem1_controller.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;
using testing::run_all;

TEST(ClosedLoop, TheControllerDoesNotSeeStateThatNoSensorSees) {
  const std::vector<std::string> sampled{"integrator.dt=1e-4", "controller.timing=sampled", "controller.rate_hz=10000"};
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml", sampled));
  Data d = make_data(m);
  for (int k = 0; k < 50; ++k) step(m, d);
  Channels before{0, 0}, after{0, 0};
  d.control.law()->compute(d.readings, before);
  // bend the arm between the sensor supports (s = 0.25 lies in no support: supports end at 0.06 and start at 0.44)
  Data e = make_data(m);
  for (int k = 0; k < 50; ++k) step(m, e);
  for (int i = 20; i <= 28; ++i) {
    e.plant.w[0](i) += 0.3;
    e.plant.v[0](i) -= 2.0;
  }
  // readings recomputed from the changed state through the sensor functionals
  for (int i = 0; i < m.n_sensors; ++i) {
    e.readings.y[0](i) = m.phases[0].network_rows[i].dot(e.plant.w[0]);
    e.readings.y_rate[0](i) = m.phases[0].network_rows[i].dot(e.plant.v[0]);
  }
  e.control.law()->compute(e.readings, after);
  EXPECT_EQ(before[0], after[0]);
  // and a change that a sensor does see changes the torque
  e.plant.w[0](48) += 0.01;
  e.readings.y[0](1) = m.phases[0].network_rows[1].dot(e.plant.w[0]);
  e.control.law()->compute(e.readings, after);
  EXPECT_NE(before[0], after[0]);
}

TEST(ClosedLoop, ContinuousTorqueEqualsTheLawOnTheExactReadings) {
  // the implicit (continuous) coupling applies exactly the controller's law evaluated on the readings
  for (const char* file : {"scenarios/paper/seq1.yaml", "scenarios/paper/problem_b_coil.yaml"}) {
    const Model m = compile(load_repo_scenario(file));
    Data d = make_data(m);
    for (int k = 0; k < 300; ++k) {
      step(m, d);
      Channels tau{0, 0};
      d.control.law()->compute(d.exact, tau);
      for (int ch = 0; ch < m.plant.n_channels; ++ch)
        ASSERT_NEAR(tau[ch], d.plant.tau[ch], 1e-9 * (1 + std::abs(tau[ch]))) << file << " step " << k;
    }
  }
}

TEST(ClosedLoop, SampledAt10kHzTracksTheContinuousLaw) {
  const Model mc = compile(load_repo_scenario("scenarios/paper/seq1.yaml", {"integrator.dt=1e-4"}));
  const Model ms = compile(load_repo_scenario(
      "scenarios/paper/seq1.yaml", {"integrator.dt=1e-4", "controller.timing=sampled", "controller.rate_hz=10000"}));
  Data dc = make_data(mc), ds = make_data(ms);
  run_all(mc, dc);
  run_all(ms, ds);
  ASSERT_EQ(ds.status, RunStatus::kFinished);
  EXPECT_LT((dc.plant.w[0] - ds.plant.w[0]).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(ClosedLoop, SampledAt1kHzIsUnstableWithThePapersGains) {
  // the sampled-data loop: the derivative gain acts on the inertia like I v' = -k2 v_k held over dt, so
  // v_{k+1} ~ (1 - k2 dt / I) v_k = -7 v_k at 1 kHz (spec §6.1 gains): the run must stop as a numerical failure
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml", {"controller.timing=sampled"}));
  Data d = make_data(m);
  run_all(m, d);
  EXPECT_EQ(d.status, RunStatus::kDiverged);
  EXPECT_LT(d.t_fail, 0.05);
  EXPECT_NE(d.message.find("at t = "), std::string::npos);
}

TEST(ClosedLoop, SeededNoiseIsReproducibleAndSeedDependent) {
  const std::vector<std::string> noisy{"integrator.dt=1e-4", "controller.timing=sampled", "controller.rate_hz=10000",
                                       "sensors.angle_network.sampling.noise_std=1e-3", "phases[0].duration=0.3", "output.snapshots=[]"};
  auto run = [&](const std::string& seed) {
    auto o = noisy;
    o.push_back("seed=" + seed);
    const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml", o));
    Data d = make_data(m);
    run_all(m, d);
    EXPECT_EQ(d.status, RunStatus::kFinished);
    return d.plant.w[0];
  };
  const Eigen::VectorXd a = run("5"), b = run("5"), c = run("6");
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ClosedLoop, SaturationAndRateLimitHold) {
  // both limits must be reached (active) and hold on every row, row 0 (make_data's first command) included.
  // The limit 0.3 N m is below the equilibrium torque (|tau_d| = 0.354 N m): once reached it stays active.
  const double limit = 0.3, rate = 20.0, T = 1e-4;
  const Model m = compile(load_repo_scenario(
      "scenarios/paper/seq1.yaml", {"integrator.dt=1e-4", "controller.timing=sampled", "controller.rate_hz=10000",
                                    "controller.torque_limit=0.3", "controller.torque_rate_limit=20",
                                    "phases[0].duration=1", "output.snapshots=[]"}));
  Data d = make_data(m);
  // row 0: the unlimited law asks for about -8.6 N m; the first command is rate limited from 0
  EXPECT_EQ(d.plant.tau[0], -rate * T);
  double prev = d.plant.tau[0], worst = std::abs(prev), worst_step = std::abs(prev);
  int saturated = 0, rate_limited = 1;
  run_all(m, d, [&](const Data& x) {
    const double tau = x.plant.tau[0];
    worst = std::max(worst, std::abs(tau));
    worst_step = std::max(worst_step, std::abs(tau - prev));
    if (std::abs(tau) == limit) ++saturated;
    if (std::abs(std::abs(tau - prev) - rate * T) < 1e-15) ++rate_limited;
    prev = tau;
  });
  EXPECT_EQ(d.status, RunStatus::kFinished);
  EXPECT_LE(worst, limit);
  EXPECT_LE(worst_step, rate * T * (1 + 1e-12));
  // the ramp from 0 to -0.3 at 20 N m/s takes 0.015 s = 150 rate-limited steps; then the saturation holds
  EXPECT_GE(rate_limited, 150);
  EXPECT_GT(saturated, 9000) << "of 10000 rows";
  EXPECT_EQ(d.plant.tau[0], -limit);
}

}  // namespace
}  // namespace tentacle
