// O(N) articulated-body dynamics against an independently assembled dense M(q) q_dd = f solve, and
// energy conservation of the integrator.
#include <gtest/gtest.h>

#include <random>

#include "reference.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

ChainGeometry tilted_geometry(int dim) {
  ChainGeometry g;
  g.dimension = dim;
  g.length = 0.9;
  g.segments = {0.45, 0.9};
  g.base_position = Eigen::Vector3d(0.1, -0.2, 0.3);
  if (dim == 2) {
    g.base_rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
    g.gravity = Eigen::Vector3d(2.0, 1.0, -9.0);  // the Y part must be ignored by the planar model
  } else {
    g.base_rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    g.gravity = Eigen::Vector3d(1.5, -3.0, -8.0);
  }
  return g;
}

void expect_aba_matches_dense(int dim, int dofs, int links) {
  ChainSpec spec;
  spec.links = links;
  spec.joint_dofs = dofs;
  spec.tip_mass = 0.05;
  spec.actuator = ChainActuator::kTipCouple;
  const ChainModel m = compile_chain(spec, tilted_geometry(dim));
  ChainData d = make_chain_data(m);
  chain_ref::Ref r = chain_ref::from(m);
  if (dim == 2) r.g -= r.RB.col(1) * r.RB.col(1).dot(r.g);  // planar: in-plane gravity only
  std::mt19937 rng(42 + dim * 10 + dofs);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(m.n_dof), v(m.n_dof), tau(m.n_dof);
    for (int i = 0; i < m.n_dof; ++i) q(i) = 0.4 * U(rng), v(i) = 2.0 * U(rng), tau(i) = 0.5 * U(rng);
    const Eigen::VectorXd fast = chain_forward_dynamics(m, d, q, v, tau);
    const Eigen::VectorXd dense = chain_ref::accelerations(r, q, v, tau);
    EXPECT_LT((fast - dense).norm(), 1e-6 * (1.0 + dense.norm())) << "dim " << dim << " dofs " << dofs << " trial " << trial
                                                                 << "\nfast  " << fast.transpose().head(6)
                                                                 << "\ndense " << dense.transpose().head(6);
  }
}

}  // namespace

TEST(ChainDynamics, PlanarAbaEqualsDenseSolve) { expect_aba_matches_dense(2, 2, 6); }
TEST(ChainDynamics, UniversalJointAbaEqualsDenseSolve) { expect_aba_matches_dense(3, 2, 6); }
TEST(ChainDynamics, SphericalJointAbaEqualsDenseSolve) { expect_aba_matches_dense(3, 3, 6); }

TEST(ChainDynamics, KineticEnergyIsHalfVMV) {
  ChainSpec spec;
  spec.links = 6;
  spec.joint_dofs = 3;
  spec.tip_mass = 0.1;
  const ChainModel m = compile_chain(spec, tilted_geometry(3));
  ChainData d = make_chain_data(m);
  const chain_ref::Ref r = chain_ref::from(m);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(m.n_dof, -0.3, 0.5), v = Eigen::VectorXd::LinSpaced(m.n_dof, 1.0, -2.0);
  chain_set_state(m, d, q, v);
  const ChainEnergy e = chain_energy(m, d);
  EXPECT_NEAR(e.kinetic, 0.5 * v.dot(chain_ref::mass_matrix(r, q) * v), 1e-12);
  EXPECT_NEAR(e.gravity, chain_ref::potential(r, q), 1e-12);
}

namespace {

// Relative energy drift over `duration` of a large free swing with gravity, no damping/friction/actuation.
double energy_drift(int dim, int dofs, double dt, double duration) {
  ChainSpec spec;
  spec.links = 12;
  spec.joint_dofs = dofs;
  spec.joint_springs = ChainJointSprings::kGiven;  // equal springs: the mode frequencies quoted below
  spec.joint_stiffness = spec.EI * spec.links;
  spec.joint_damping = 0.0;
  spec.actuator = ChainActuator::kTipCouple;
  spec.integrator.max_substep = dt;
  ChainGeometry g = tilted_geometry(dim);
  const ChainModel m = compile_chain(spec, g);
  ChainData d = make_chain_data(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.n_dof);
  for (int k = 0; k < m.n_dof; ++k) q(k) = 0.15 * std::sin(0.7 * k + 0.3);
  chain_set_state(m, d, q, Eigen::VectorXd::Zero(m.n_dof));
  const double e0 = chain_energy(m, d).total();
  const double scale = chain_energy(m, d).elastic;
  const ChainInput u = make_chain_input(m);
  double worst = 0.0;
  for (int i = 0; i < static_cast<int>(std::lround(duration / dt)); ++i) {
    EXPECT_EQ(chain_step(m, d, dt, u), ChainStatus::kOk);
    worst = std::max(worst, std::abs(chain_energy(m, d).total() - e0) / scale);
  }
  return worst;
}

}  // namespace

// The free swing excites the stiffest joint modes (~1.5e3 rad/s at N = 12, twist ~2e3 rad/s); the
// steps resolve them (omega h < 0.4) so the second-order error constant shows.
TEST(ChainDynamics, MidpointConservesEnergyPlanar) {
  const double coarse = energy_drift(2, 2, 2e-4, 2.0), fine = energy_drift(2, 2, 1e-4, 2.0);
  EXPECT_LT(coarse, 2e-3);
  EXPECT_LT(fine, 0.35 * coarse);  // second order: about 1/4
}

TEST(ChainDynamics, MidpointConservesEnergySpatial) {
  const double coarse = energy_drift(3, 3, 1e-4, 1.0), fine = energy_drift(3, 3, 5e-5, 1.0);
  EXPECT_LT(coarse, 2e-3);
  EXPECT_LT(fine, 0.35 * coarse);
}

TEST(ChainDynamics, SpatialChainBentInOnePlaneIsThePlanarChain) {
  // theta-only actuation from rest: the 3-D universal-joint chain must stay in the XZ plane and
  // follow the hinge chain step for step (same masses, springs, dampers, gravity, couple).
  ChainSpec s;
  s.actuator = ChainActuator::kTipCouple;
  ChainGeometry g2, g3;
  g3.dimension = 3;
  const ChainModel m2 = compile_chain(s, g2), m3 = compile_chain(s, g3);
  ChainData d2 = make_chain_data(m2), d3 = make_chain_data(m3);
  ChainInput u2 = make_chain_input(m2), u3 = make_chain_input(m3);
  u2.torque = u3.torque = {1.2, 0.0};
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(chain_step(m2, d2, 2e-3, u2), ChainStatus::kOk);
    ASSERT_EQ(chain_step(m3, d3, 2e-3, u3), ChainStatus::kOk);
  }
  for (int j = 0; j < m2.n_links; ++j) {
    EXPECT_NEAR(d3.q(2 * j), d2.q(j), 1e-10) << "joint " << j;
    EXPECT_EQ(d3.q(2 * j + 1), 0.0);
    EXPECT_NEAR(d3.vertebrae[j].theta, d2.vertebrae[j].theta, 1e-10);
    EXPECT_NEAR(d3.vertebrae[j].q, M_PI / 2, 1e-12);
    EXPECT_NEAR((d3.joint_positions[j + 1] - d2.joint_positions[j + 1]).norm(), 0.0, 1e-10);
  }
}
