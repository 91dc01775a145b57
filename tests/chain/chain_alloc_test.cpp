// chain_step allocates nothing and is deterministic. Counts every global operator new of this thread while
// chain_step runs (the shared counting harness, tests/support/alloc_counter.hpp).
#include <gtest/gtest.h>

#define TENTACLE_ALLOC_COUNTER_IMPLEMENTATION  // this executable's one definition of the counting operator new
#include "support/alloc_counter.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

// A busy run: tendons + motor, friction switching on and off, both channels in 3-D.
Eigen::VectorXd busy_run(int dim, long* allocations) {
  ChainGeometry g;
  g.dimension = dim;
  // the rig with its given joint springs k = EI / d on every joint (as scenarios/paper/experiment.yaml).
  // Known: with continuum springs (2 EI / d at the clamp) this 3-D run's friction iteration does not
  // converge at the torque reversal under a locked segment (step 806): reported, not hidden here.
  ChainSpec s;
  s.joint_springs = ChainJointSprings::kGiven;
  s.joint_stiffness = s.EI / (1.0 / s.links);
  const ChainModel m = compile_chain(s, g);
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  tentacle::testing::AllocWindow window;
  for (int i = 0; i < 1500; ++i) {
    u.torque = {i < 700 ? 1.5 : -0.5, dim == 3 ? 0.3 : 0.0};
    u.pressure = {i > 400 && i < 1000 ? m.spec.pneumatic.max_pressure : 0.0, 0.0};
    EXPECT_EQ(chain_step(m, d, 2e-3, u), ChainStatus::kOk);  // two substeps each
  }
  *allocations = window.count();
  return d.q;
}

}  // namespace

TEST(ChainAllocation, StepAllocatesNothingPlanar) {
  long n = -1;
  busy_run(2, &n);
  EXPECT_EQ(n, 0);
}

TEST(ChainAllocation, StepAllocatesNothingSpatial) {
  long n = -1;
  busy_run(3, &n);
  EXPECT_EQ(n, 0);
}

TEST(ChainAllocation, RunsAreBitIdentical) {
  long n = 0;
  const Eigen::VectorXd a = busy_run(3, &n), b = busy_run(3, &n);
  EXPECT_TRUE((a.array() == b.array()).all());
}
