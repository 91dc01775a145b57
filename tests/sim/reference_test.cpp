// The spec's reference results (§8 table, an independent finite-difference prototype) within 2%,
// and the accuracy of the default discretisation against a converged run: for each IMEX scheme
// (integrator.scheme = ars222 and sbdf2, both at the files' dt = 1 ms).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "sim_test_util.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;
using testing::run_all;
using testing::wsv_error;

constexpr double kTol = 0.02;

// decay rate of |e(t)| between two times, 1/s
double decay_rate(double e1, double e2, double dt) { return std::log(std::abs(e1 / e2)) / dt; }

// the scheme under test as a scenario override
class ReferenceResults : public ::testing::TestWithParam<const char*> {
 protected:
  static std::string scheme() { return std::string("integrator.scheme=") + GetParam(); }
};
using Accuracy = ReferenceResults;

TEST_P(ReferenceResults, Sequence1) {
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml", {scheme()}));
  Data d = make_data(m);
  std::map<long long, double> err;  // by step
  err[0] = wsv_error(m, d);
  run_all(m, d, [&](const Data& x) { err[x.step] = wsv_error(m, x); });
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_NEAR(d.designs[0].t1.gains.tau_d[0] / -0.3543, 1.0, kTol);
  const double ref[] = {2.693, 0.768, 0.219, 0.062, 0.018};
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(std::abs(err[k * 500]) / ref[k], 1.0, kTol) << "t = " << 0.5 * k;
  EXPECT_LT(std::abs(err[4000]), 2e-4);  // 1e-4 at 4 s, Delta omega~ < 0
  EXPECT_LT(err[4000], 0.0);
  EXPECT_NEAR(decay_rate(err[2000], err[4000], 2.0) / 2.51, 1.0, kTol);  // slowest eigenvalue -2.51 1/s
  EXPECT_NEAR(d.plant.w[0](96) / -3.496, 1.0, kTol);                     // final theta(l)
}

TEST_P(ReferenceResults, Sequence1LiteralDesiredState) {
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml", {"controller.desired=literal", scheme()}));
  Data d = make_data(m);
  run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kFinished);
  EXPECT_NEAR(d.plant.tau[0] / -0.363, 1.0, kTol);
  // residual error against the literal weighted state: 0.0575 rad
  const double resid = d.designs[0].t1.wsv_lit[0] - m.phases[0].network.wsv.dot(d.plant.w[0]);
  EXPECT_NEAR(std::abs(resid) / 0.0575, 1.0, kTol);
}

TEST_P(ReferenceResults, Sequence2) {
  const Model m = compile(load_repo_scenario("scenarios/paper/seq2.yaml", {scheme()}));
  Data d = make_data(m);
  std::map<long long, double> err;
  run_all(m, d, [&](const Data& x) {
    if (x.phase == 1) err[x.step] = wsv_error(m, x);
  });
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_NEAR(d.plant.w[0](48) / -1.2578, 1.0, kTol);  // theta_lock(0.5)
  EXPECT_NEAR(m.phases[1].network.G / 0.07647, 1.0, 1e-3);
  EXPECT_NEAR(d.designs[1].t1.gains.tau_d[0] / 0.5634, 1.0, kTol);
  EXPECT_NEAR(decay_rate(err[6000], err[8000], 2.0) / 3.00, 1.0, kTol);  // slowest eigenvalue -3.00 1/s
  EXPECT_NEAR(d.plant.w[0](96) / 1.448, 1.0, kTol);                      // theta(l)
}

TEST_P(ReferenceResults, ProblemBCoilOnThePde) {
  const Model m = compile(load_repo_scenario("scenarios/paper/problem_b_coil.yaml", {scheme()}));
  Data d = make_data(m);
  std::map<long long, std::array<double, 2>> err;
  run_all(m, d, [&](const Data& x) {
    err[x.step] = {10.0 - x.exact.kappa_m[0], 0.2 - x.exact.kappa_m[1]};
  });
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_NEAR(d.exact.kappa_m[0], 10.000, 10.0 * 1e-3);
  EXPECT_NEAR(d.exact.kappa_m[1], 0.200, 0.2 * 1e-3);
  EXPECT_NEAR(d.plant.tau[0] / 0.977, 1.0, kTol);
  EXPECT_NEAR(d.plant.tau[1] / 0.0195, 1.0, kTol);
  // the tip error decays at the dominant observable rate: the second-slowest closed-loop eigenvalue, -3.157 (theta)
  // and -3.783 (q) (eigenvalues: eigenvalues_test.cpp), measured free of the unknown offset by three points
  auto rate3 = [&](int ch) {
    return std::log((err[1000][ch] - err[1500][ch]) / (err[1500][ch] - err[2000][ch])) / 0.5;
  };
  EXPECT_NEAR(rate3(0) / 3.157, 1.0, kTol);
  EXPECT_NEAR(rate3(1) / 3.783, 1.0, kTol);
  EXPECT_NEAR(d.plant.w[0](96) / 15.5, 1.0, kTol);
}

// max |omega| difference on the coarse nodes (all channels) between `file` as given (N = 96, dt = 1 ms, the
// scheme under test) and N = 384, dt = 0.1 ms (ARS222), every 50 steps from 0.2 s after each phase start on
struct Difference {
  double worst = 0.0, worst_t = 0.0, final = 0.0;
  int worst_node = 0;
};
Difference difference_to_converged(const std::string& file, const std::string& scheme) {
  const Model coarse = compile(load_repo_scenario(file, {scheme}));
  const Model fine =
      compile(load_repo_scenario(file, {"plant.nodes=384", "integrator.dt=1e-4", "integrator.scheme=ars222"}));
  Data dc = make_data(coarse), df = make_data(fine);
  Difference r;
  auto diff = [&](int ch, int i) { return std::abs(dc.plant.w[ch](i) - df.plant.w[ch](4 * i)); };
  while (step(coarse, dc) == RunStatus::kRunning || dc.status == RunStatus::kFinished) {
    for (int k = 0; k < 10; ++k) step(fine, df);
    if (dc.step % 50 == 0 && dc.plant.t - coarse.phases[dc.phase].t_start >= 0.2 - 1e-12)
      for (int ch = 0; ch < coarse.plant.n_channels; ++ch)
        for (int i = 0; i <= 96; ++i)
          if (diff(ch, i) > r.worst) {
            r.worst = diff(ch, i);
            r.worst_t = dc.plant.t;
            r.worst_node = i;
          }
    if (dc.status == RunStatus::kFinished) break;
  }
  EXPECT_EQ(dc.status, RunStatus::kFinished) << dc.message;
  for (int ch = 0; ch < coarse.plant.n_channels; ++ch)
    for (int i = 0; i <= 96; ++i) r.final = std::max(r.final, diff(ch, i));
  return r;
}

TEST_P(Accuracy, DefaultDiscretisationWithinOneMilliradianOfAConvergedRun) {
  // N = 96, dt = 1 ms against N = 384, dt = 0.1 ms: max |theta| difference on the coarse nodes from t = 0.2 s on.
  // Before that the law's initial torque step (tau(0) = tau_d + G k1 Delta omega~(0) = -8.6 N m) sends a damped
  // wave front down the arm, which any grid resolves only to first order (measured with tentacle run: 0.03 rad
  // at N = 96 and 0.008 rad at N = 384 at t = 0.02 s, the same at dt = 1e-4 s: a spatial error, not a temporal one).
  const Difference r = difference_to_converged("scenarios/paper/seq1.yaml", scheme());
  EXPECT_LT(r.worst, 1e-3) << "worst " << r.worst << " rad at t = " << r.worst_t << " s, node " << r.worst_node;
  EXPECT_LT(r.final, 1e-4);
  RecordProperty("max_difference_rad", std::to_string(r.worst));
  RecordProperty("at", "t = " + std::to_string(r.worst_t) + " s, node " + std::to_string(r.worst_node));
  RecordProperty("final_difference_rad", std::to_string(r.final));
}

TEST_P(Accuracy, Sequence2AndProblemBWithinOneMilliradianOfAConvergedRun) {
  // the same measure on the other paper scenarios; Sequence 2's lock and new law at t = 4 s start a second
  // wave front (0.008 rad at 4.05 s with either scheme), so its first 0.2 s are left out as well
  for (const char* file : {"scenarios/paper/seq2.yaml", "scenarios/paper/problem_b_coil.yaml"}) {
    const Difference r = difference_to_converged(file, scheme());
    EXPECT_LT(r.worst, 1e-3) << file << ": worst " << r.worst << " rad at t = " << r.worst_t << " s, node "
                             << r.worst_node;
    EXPECT_LT(r.final, 1e-4) << file;
    RecordProperty(std::string("max_difference_rad ") + file, std::to_string(r.worst));
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, ReferenceResults, ::testing::Values("ars222", "sbdf2"));
INSTANTIATE_TEST_SUITE_P(Schemes, Accuracy, ::testing::Values("ars222", "sbdf2"));

}  // namespace
}  // namespace tentacle

namespace tentacle {
namespace {

TEST(PaperLiteralScenarios, StopAsNumericalFailuresAndSaySo) {
  // the printed switches (neumann base, c = 850 with +C omega): the rigid mode grows at
  // lambda = (-b + sqrt(b^2 + 4 I_rho c)) / (2 I_rho) = 892 1/s (spec §3.1), so no controller saves the run
  for (const char* f : {"seq1", "seq2", "problem_b_coil"}) {
    const Model m = compile(testing::load_repo_scenario(std::string("scenarios/paper/literal/") + f + ".yaml"));
    Data d = make_data(m);
    testing::run_all(m, d);
    EXPECT_EQ(d.status, RunStatus::kDiverged) << f;
    // from |omega - omega_r| ~ 1 rad to max_angle = 1000 rad takes about ln(1000) / 892 s ~ 8 ms
    EXPECT_LT(d.t_fail, 0.05) << f;
    EXPECT_NE(d.message.find("max_angle"), std::string::npos) << d.message;
  }
}

// Issue 7, §1: Sequence 1 with segment 2 locked under the continuous law. The rigid suffix follows its last free
// node, so its sensors' feedback (a w and b v) acts there in every scheme: ARS222 and SBDF2 at dt = 2e-5 agree with
// RK4 converged at dt = 1e-6 (before the fold: theta(l) = -0.234 against +0.724), and the recorded torque is the
// law on the readings. The network reads the free interval [0, 0.5] (sensing_domain.hpp).
TEST(DistalLock, Sequence1WithSegment2LockedAgreesWithConvergedRk4) {
  const auto final_tip = [](const std::string& scheme, const std::string& dt, double* mismatch) {
    const Model m = compile(testing::load_repo_scenario(
        "scenarios/paper/seq1.yaml", {"phases[0].locked=[2]", "integrator.scheme=" + scheme, "integrator.dt=" + dt,
                                      "phases[0].duration=0.1", "output.snapshots=[]", "output.sample_every=0.1"}));
    EXPECT_DOUBLE_EQ(m.phases[0].network.domain_end, 0.5);
    Data d = make_data(m);
    *mismatch = 0.0;
    testing::run_all(m, d, [&](const Data& x) {
      const LinearLaw& L = x.law;
      const double law = L.offset[0] + L.dy[0].dot(x.exact.y[0]) + L.dy_rate[0].dot(x.exact.y_rate[0]);
      *mismatch = std::max(*mismatch, std::abs(applied_torque(m, x)[0] - law));
    });
    EXPECT_EQ(d.status, RunStatus::kFinished) << d.message;
    return d.plant.w[0](96);
  };
  double mis_ref = 0.0, mis_ars = 0.0, mis_bdf = 0.0;
  const double ref = final_tip("rk4", "1e-6", &mis_ref);
  const double ars = final_tip("ars222", "2e-5", &mis_ars);
  const double bdf = final_tip("sbdf2", "2e-5", &mis_bdf);
  EXPECT_NEAR(ars, ref, 1e-5);
  EXPECT_NEAR(bdf, ref, 5e-5);  // SBDF2's error constant is about 8x ARS222's
  for (double mis : {mis_ref, mis_ars, mis_bdf}) EXPECT_LT(mis, 1e-12);
}

}  // namespace
}  // namespace tentacle
