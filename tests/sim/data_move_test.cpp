// A Data can be moved mid-run (into a std::vector, by move-assignment) and continues the run bit for bit.
#include <gtest/gtest.h>

#include <vector>

#include "sim_test_util.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;

// every sample angle and rate of both runs, and the applied torque, compared exactly
void expect_same(const Model& m, const Data& a, const Data& b, const char* what) {
  ASSERT_EQ(a.status, b.status) << what;
  ASSERT_EQ(a.step, b.step) << what;
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    const Eigen::VectorXd &wa = sample_angles(m, a, ch), &wb = sample_angles(m, b, ch);
    const Eigen::VectorXd &va = sample_rates(m, a, ch), &vb = sample_rates(m, b, ch);
    ASSERT_EQ(wa.size(), wb.size());
    for (Eigen::Index i = 0; i < wa.size(); ++i) {
      ASSERT_EQ(wa(i), wb(i)) << what << " angle " << i;
      ASSERT_EQ(va(i), vb(i)) << what << " rate " << i;
    }
    ASSERT_EQ(applied_torque(m, a)[ch], applied_torque(m, b)[ch]) << what;
  }
}

// runs `reference` unmoved; the other copy is moved into a vector after k1 steps and move-assigned after k2
void check_moves(const Model& m, int k1, int k2, int k_end, const char* what) {
  Data reference = make_data(m);
  Data d = make_data(m);
  for (int k = 0; k < k1; ++k) {
    step(m, reference);
    step(m, d);
  }
  std::vector<Data> store;
  store.push_back(std::move(d));
  store.reserve(8);  // reallocates: moves the Data again
  for (int k = k1; k < k2; ++k) {
    step(m, reference);
    step(m, store[0]);
  }
  Data moved = make_data(m);  // a fresh Data overwritten by move-assignment
  moved = std::move(store[0]);
  store.clear();
  for (int k = k2; k < k_end; ++k) {
    step(m, reference);
    step(m, moved);
  }
  ASSERT_GT(reference.step, 0);
  expect_same(m, reference, moved, what);
  EXPECT_EQ(reference.status, RunStatus::kRunning) << what;
}

TEST(DataMove, DistributedContinuousLawContinuesBitForBit) {
  // the continuous law lives in the plant's feedback rows (the former self-pointers)
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml"));
  ASSERT_TRUE(m.phases[0].spec.controller.timing == ControlTiming::kContinuous);
  check_moves(m, 40, 90, 200, "seq1 continuous");
}

TEST(DataMove, DistributedContinuousLawAcrossAPhaseChange) {
  const Model m = compile(load_repo_scenario("scenarios/paper/seq2.yaml"));
  const auto first = static_cast<int>(m.phases[0].n_steps);
  ASSERT_GT(m.phases.size(), 1u);
  check_moves(m, first - 5, first + 5, first + 60, "seq2 across the phase change");
}

TEST(DataMove, DistributedSampledLawContinuesBitForBit) {
  const Model m = compile(load_repo_scenario(
      "scenarios/paper/seq1.yaml", {"integrator.dt=5e-5", "controller.timing=sampled", "controller.rate_hz=10000"}));
  check_moves(m, 33, 101, 400, "seq1 sampled");
}

TEST(DataMove, ChainContinuesBitForBit) {
  const Model m = compile(load_repo_scenario("scenarios/paper/experiment.yaml"));
  ASSERT_TRUE(m.is_chain);
  check_moves(m, 30, 70, 150, "experiment (chain)");
}

}  // namespace
}  // namespace tentacle
