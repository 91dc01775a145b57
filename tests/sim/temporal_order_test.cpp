// Temporal convergence of the IMEX schemes on the closed loop: both ARS(2,2,2) and SBDF2 are second order,
// so halving dt quarters the error against a run at dt / 8 on the same grid (N = 96: the spatial error is
// the same in every run and cancels). Measured on the paper's Sequence 1 (continuous Theorem 1 law through the
// angle-sensor network, gravity on) and across Sequence 2's lock, where SBDF2 must restart: without the
// restart its history would straddle the new law's torque jump, an O(dt) local error that makes it first
// order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_test_util.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;
using testing::run_all;

std::string exact(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// the final angles (theta, then q when 3-D) of `file` shortened by `durations`, at time step dt
Eigen::VectorXd final_angles(const std::string& file, const std::string& scheme, double dt,
                             const std::vector<std::string>& durations) {
  std::vector<std::string> ov{"integrator.scheme=" + scheme, "integrator.dt=" + exact(dt),
                              "output.sample_every=0.25", "output.snapshots=[]"};
  ov.insert(ov.end(), durations.begin(), durations.end());
  const Model m = compile(load_repo_scenario(file, ov));
  Data d = make_data(m);
  EXPECT_EQ(run_all(m, d), RunStatus::kFinished) << d.message;
  Eigen::VectorXd w(m.plant.n_channels * m.plant.n_nodes);
  for (int ch = 0; ch < m.plant.n_channels; ++ch) w.segment(ch * m.plant.n_nodes, m.plant.n_nodes) = d.plant.w[ch];
  return w;
}

struct Orders {
  double e[3];    // max |w - w_ref| at dt = 2e-3, 1e-3, 5e-4, rad
  double p1, p2;  // log2 of the successive error ratios
};

Orders measure(const std::string& file, const std::string& scheme, const std::vector<std::string>& durations) {
  const double dts[3] = {2e-3, 1e-3, 5e-4};
  const Eigen::VectorXd ref = final_angles(file, scheme, dts[2] / 8, durations);
  Orders o{};
  for (int k = 0; k < 3; ++k) o.e[k] = (final_angles(file, scheme, dts[k], durations) - ref).cwiseAbs().maxCoeff();
  o.p1 = std::log2(o.e[0] / o.e[1]);
  o.p2 = std::log2(o.e[1] / o.e[2]);
  return o;
}

class TemporalOrder : public ::testing::TestWithParam<const char*> {};

TEST_P(TemporalOrder, Sequence1ClosedLoopIsSecondOrder) {
  const Orders o = measure("scenarios/paper/seq1.yaml", GetParam(), {"phases[0].duration=1.0"});
  RecordProperty("errors", std::to_string(o.e[0]) + " " + std::to_string(o.e[1]) + " " + std::to_string(o.e[2]));
  EXPECT_NEAR(o.p1, 2.0, 0.1) << o.e[0] << " " << o.e[1];
  EXPECT_NEAR(o.p2, 2.0, 0.1) << o.e[1] << " " << o.e[2];
}

TEST_P(TemporalOrder, Sequence2LockKeepsSecondOrder) {
  // 0.5 s of Sequence 1, then segment 1 locked and the new law for 0.5 s
  const Orders o =
      measure("scenarios/paper/seq2.yaml", GetParam(), {"phases[0].duration=1.0", "phases[1].duration=1.0"});
  RecordProperty("errors", std::to_string(o.e[0]) + " " + std::to_string(o.e[1]) + " " + std::to_string(o.e[2]));
  EXPECT_NEAR(o.p1, 2.0, 0.1) << o.e[0] << " " << o.e[1];
  EXPECT_NEAR(o.p2, 2.0, 0.1) << o.e[1] << " " << o.e[2];
}

TEST_P(TemporalOrder, ProblemBStiffTipFeedbackIsSecondOrder) {
  // 3-D, law (4.5) on the tip curvature sensor: closed-loop eigenvalues near -3.7e7 1/s, damped by the
  // L-stable implicit part while the smooth part converges at second order
  const Orders o = measure("scenarios/paper/problem_b_coil.yaml", GetParam(), {"phases[0].duration=1.0"});
  RecordProperty("errors", std::to_string(o.e[0]) + " " + std::to_string(o.e[1]) + " " + std::to_string(o.e[2]));
  EXPECT_NEAR(o.p1, 2.0, 0.1) << o.e[0] << " " << o.e[1];
  EXPECT_NEAR(o.p2, 2.0, 0.1) << o.e[1] << " " << o.e[2];
}

INSTANTIATE_TEST_SUITE_P(Schemes, TemporalOrder, ::testing::Values("ars222", "sbdf2"));

}  // namespace
}  // namespace tentacle
