// Tendons: generalized forces from the routing geometry (against finite differences of the cable
// length built from hole positions), statics along the chain, slack cables, the DC-motor driver.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reference.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

// Total length of a cable with hole (hx, hy): base-plate hole -> every vertebra's lower and upper
// hole -> attached at the tip vertebra's upper face. World coordinates from the reference kinematics.
double cable_length(const chain_ref::Ref& r, double gap, const Eigen::Vector2d& hole, const Eigen::VectorXd& q) {
  const chain_ref::Kin k = chain_ref::kinematics(r, q);
  const Eigen::Vector3d h(hole.x(), hole.y(), 0.0);
  Eigen::Vector3d prev = r.pB + r.RB * (h - Eigen::Vector3d(0, 0, gap / 2));
  double len = 0.0;
  for (int i = 0; i < r.links; ++i) {
    const Eigen::Vector3d joint = k.com[i] - k.R[i].col(2) * (r.d / 2);
    const Eigen::Vector3d lower = joint + k.R[i] * (h + Eigen::Vector3d(0, 0, gap / 2));
    const Eigen::Vector3d upper = joint + k.R[i] * (h + Eigen::Vector3d(0, 0, r.d - gap / 2));
    len += (lower - prev).norm() + (upper - lower).norm();
    prev = upper;
  }
  return len;
}

ChainModel tendon_model(int dim, ChainActuator act = ChainActuator::kTendonIdeal, double pretension = 0.0) {
  ChainSpec s;
  s.links = 8;
  s.actuator = act;
  s.tendon.pretension = pretension;
  s.joint_springs = ChainJointSprings::kGiven;  // equal springs: every joint sees the same statics
  s.joint_stiffness = s.EI / (1.0 / s.links);
  ChainGeometry g;
  g.dimension = dim;
  g.gravity.setZero();
  g.segments = {0.5, 1.0};
  return compile_chain(s, g);
}

void expect_routing_forces(int dim) {
  const ChainModel m = tendon_model(dim);
  const chain_ref::Ref r = chain_ref::from(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  Eigen::VectorXd q(m.n_dof);
  for (int i = 0; i < m.n_dof; ++i) q(i) = U(rng);
  for (int c = 0; c < m.n_cables; ++c) {
    std::vector<double> t(m.n_cables, 0.0);
    t[c] = 40.0;
    const Eigen::VectorXd tau = chain_tendon_torques(m, q, t);
    for (int k = 0; k < m.n_dof; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(m.n_dof);
      e(k) = 1e-6;
      const double dl = (cable_length(r, m.gap, m.cable_hole[c], q + e) -
                         cable_length(r, m.gap, m.cable_hole[c], q - e)) / 2e-6;
      EXPECT_NEAR(tau(k), -40.0 * dl, 1e-6) << "cable " << c << " dof " << k;
    }
  }
}

}  // namespace

TEST(ChainTendon, PlanarForcesAreMinusTensionTimesLengthGradient) { expect_routing_forces(2); }
TEST(ChainTendon, SpatialForcesAreMinusTensionTimesLengthGradient) { expect_routing_forces(3); }

TEST(ChainTendon, StraightArmFeelsTensionTimesRadiusAtEveryJoint) {
  const ChainModel m = tendon_model(3);
  const Eigen::VectorXd tau = chain_tendon_torques(m, Eigen::VectorXd::Zero(m.n_dof), {10.0, 0.0, 0.0, 0.0});
  for (int j = 0; j < m.n_links; ++j) {
    EXPECT_NEAR(tau(2 * j), 10.0 * m.spec.tendon.cable_radius, 1e-12);  // theta bend, every joint
    EXPECT_NEAR(tau(2 * j + 1), 0.0, 1e-12);
  }
}

TEST(ChainTendon, NegativeTensionIsSlack) {
  const ChainModel m = tendon_model(2);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(m.n_dof, 0.1);
  EXPECT_EQ(chain_tendon_torques(m, q, {-5.0, 0.0}).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ChainTendon, StaticsFollowTheRoutingGeometryAlongTheChain) {
  // Planar joint: hole at x = h, lower point (h, -g/2), upper point R(a) (h, g/2) (2-D (x, z)).
  const double tau = 0.4, t0 = 10.0;  // dT = 16 N < 2 T0: both cables stay taut
  const ChainModel m = tendon_model(2, ChainActuator::kTendonIdeal, t0);
  const double r = m.spec.tendon.cable_radius, g = m.gap, k = m.spec.joint_stiffness, dT = tau / r;
  auto length = [&](double h, double a) {
    const double x = h * std::cos(a) - 0.5 * g * std::sin(a) - h, z = h * std::sin(a) + 0.5 * g * std::cos(a) + 0.5 * g;
    return std::hypot(x, z);
  };
  auto residual = [&](double a) {  // spring + both cables (T+ at x = -r, T- at x = +r)
    const double e = 1e-7;
    const double dlp = (length(-r, a + e) - length(-r, a - e)) / (2 * e), dlm = (length(r, a + e) - length(r, a - e)) / (2 * e);
    return -k * a - (t0 + dT / 2) * dlp - (t0 - dT / 2) * dlm;
  };
  double lo = 0.0, hi = 0.2;
  for (int i = 0; i < 200; ++i) (residual(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  ChainSpec s = m.spec;
  s.joint_damping = 2.0, s.drag = 0.5, s.integrator.theta = 1.0, s.integrator.max_substep = 0.01;
  const ChainModel md = compile_chain(s, m.geometry);
  ChainData d = make_chain_data(md);
  ChainInput u = make_chain_input(md);
  u.torque = {tau, 0.0};
  for (int i = 0; i < 3000; ++i) ASSERT_EQ(chain_step(md, d, 0.01, u), ChainStatus::kOk);
  for (int j = 0; j < md.n_links; ++j) EXPECT_NEAR(d.q(j), 0.5 * (lo + hi), 1e-9) << "joint " << j;
  EXPECT_NEAR(d.cable_tension[0], t0 + dT / 2, 1e-12);
  EXPECT_NEAR(d.cable_tension[1], t0 - dT / 2, 1e-12);
}

TEST(ChainTendon, WithoutPretensionTheOpposingCableIsSlack) {
  const ChainModel m = tendon_model(2, ChainActuator::kTendonIdeal, 0.0);
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {-0.5, 0.0};
  ASSERT_EQ(chain_step(m, d, 1e-3, u), ChainStatus::kOk);
  EXPECT_EQ(d.cable_tension[0], 0.0);
  EXPECT_NEAR(d.cable_tension[1], 0.5 / m.spec.tendon.cable_radius, 1e-12);
}

TEST(ChainMotor, CurrentLagLimitAndTension) {
  ChainSpec s;
  s.links = 8;
  s.EI = 10.0;  // stiff: the saturated 7.5 N m stays a small bend
  s.tendon.pretension = 0.0;
  s.motor.coulomb_friction = 0.0;
  s.motor.viscous_friction = 0.0;
  ChainGeometry g;
  g.gravity.setZero();
  const ChainModel m = compile_chain(s, g);
  const auto& mo = s.motor;
  const double per_amp = mo.gear_ratio * mo.torque_constant / mo.pulley_radius * s.tendon.cable_radius;  // N m / A
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {1.0, 0.0};
  const double te = mo.electrical_time_constant;
  for (int i = 0; i < 10; ++i) ASSERT_EQ(chain_step(m, d, te / 10, u), ChainStatus::kOk);
  EXPECT_NEAR(d.current[0], (1.0 / per_amp) * (1 - std::exp(-1.0)), 1e-12);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(chain_step(m, d, te / 2, u), ChainStatus::kOk);
  EXPECT_NEAR(d.applied_torque[0], 1.0, 1e-9);  // no friction: the driver delivers the command
  u.torque = {50.0, 0.0};
  for (int i = 0; i < 100; ++i) ASSERT_EQ(chain_step(m, d, te / 2, u), ChainStatus::kOk);
  EXPECT_NEAR(d.current[0], mo.current_limit, 1e-9);
  EXPECT_NEAR(d.applied_torque[0], mo.current_limit * per_amp, 1e-9);
  EXPECT_NEAR(d.cable_tension[0], mo.current_limit * per_amp / s.tendon.cable_radius, 1e-6);
}

TEST(ChainMotor, FrictionOpposesThePulleyMotion) {
  ChainSpec s;
  s.links = 8;
  ChainGeometry g;
  g.gravity.setZero();
  const ChainModel m = compile_chain(s, g);
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {1.0, 0.0};
  double worst = 0.0;  // while the + cable is being wound in, the arm gets less than commanded
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(chain_step(m, d, 1e-3, u), ChainStatus::kOk);
    if (i > 10) worst = std::max(worst, d.applied_torque[0]);
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(worst, 1.0 - 1.1 * s.motor.coulomb_friction / s.motor.pulley_radius * s.tendon.cable_radius - 0.05);
}
