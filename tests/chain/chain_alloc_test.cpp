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

namespace {

// Contact (docs/contact.md): a 3-D chain with tendons, a lock switching, a tip couple that coils it against a
// drum (cylinder) above a floor (plane) with friction, under gravity.
Eigen::VectorXd contact_run(long* allocations, int* touched) {
  ChainGeometry g;
  g.dimension = 3;
  ContactObject drum;
  drum.kind = ContactObject::Kind::kCylinder;
  drum.point = Eigen::Vector3d(-0.12, 0, 0.3);
  drum.direction = Eigen::Vector3d::UnitY();
  drum.radius = 0.06;
  drum.friction = 0.5;
  ContactObject floor;
  floor.point = Eigen::Vector3d(0, 0, -0.05);
  floor.friction = 0.3;
  ContactObject ball;
  ball.kind = ContactObject::Kind::kSphere;
  ball.point = Eigen::Vector3d(0.0, 0.15, 0.7);
  ball.radius = 0.08;
  ball.friction = 0.2;
  g.objects = {drum, floor, ball};
  g.arm_radius = {0.02, 0.02};
  ChainSpec s;
  s.joint_springs = ChainJointSprings::kGiven;
  s.joint_stiffness = s.EI / (1.0 / s.links);
  const ChainModel m = compile_chain(s, g);
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  tentacle::testing::AllocWindow window;
  *touched = 0;
  for (int i = 0; i < 1500; ++i) {
    u.torque = {i < 900 ? 0.8 : -0.3, 0.1};
    u.pressure = {i > 600 && i < 1100 ? m.spec.pneumatic.max_pressure : 0.0, 0.0};
    EXPECT_EQ(chain_step(m, d, 2e-3, u), ChainStatus::kOk) << "step " << i;
    *touched += d.stats.contacts;
  }
  *allocations = window.count();
  return d.q;
}

}  // namespace

TEST(ChainAllocation, ContactStepAllocatesNothingAndIsDeterministic) {
  long n = -1;
  int touched = 0, touched2 = 0;
  const Eigen::VectorXd a = contact_run(&n, &touched);
  EXPECT_EQ(n, 0);
  EXPECT_GT(touched, 100);  // the run does press on the objects
  long n2 = -1;
  const Eigen::VectorXd b = contact_run(&n2, &touched2);
  EXPECT_EQ(touched, touched2);
  EXPECT_EQ(a, b);  // bit-identical
}
