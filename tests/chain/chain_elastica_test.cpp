// The chain as a discretised continuum (joint_springs = continuum) converges to the classical
// elastica at second order in 1 / N: the self-weight cantilever (w l^3 / EI = 3) and the end-load
// cantilever (P l^2 / EI = 1), clamped horizontally. Reference: elastica.hpp (shooting + RK4),
// itself checked against Bisshopp & Drucker's table.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "elastica.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

constexpr double kG = 9.81, kEI = 1.5;

// Horizontal clamp: the base +Z (rest direction) along world +X, gravity along world -Z.
ChainGeometry horizontal(int links) {
  ChainGeometry g;
  g.segments = {1.0};
  g.gravity = Eigen::Vector3d(0, 0, -kG);
  g.base_rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  (void)links;
  return g;
}

ChainSpec cantilever(int links, double linear_density, double tip_mass) {
  ChainSpec s;
  s.links = links;
  s.gap = 0.25 / links;
  s.EI = kEI;
  s.linear_density = linear_density;
  s.tip_mass = tip_mass;
  s.actuator = ChainActuator::kTipCouple;
  s.joint_damping = 1.0;
  s.integrator.theta = 1.0;  // damped stepping towards the equilibrium
  s.integrator.max_substep = 0.01;
  return s;
}

// Steps at rest input until the chain is still; returns the world tip position.
Eigen::Vector3d settle(const ChainModel& m) {
  ChainData d = make_chain_data(m);
  const ChainInput u = make_chain_input(m);
  for (int i = 0; i < 20000; ++i) {
    EXPECT_EQ(chain_step(m, d, 0.05, u), ChainStatus::kOk);
    if (i > 20 && d.v.cwiseAbs().maxCoeff() < 1e-11) break;
  }
  EXPECT_LT(d.v.cwiseAbs().maxCoeff(), 1e-11) << "did not settle, N = " << m.n_links;
  return d.joint_positions[m.n_links];
}

struct Case {
  double linear_density, tip_mass;
  elastica::Tip ref;
};

void expect_second_order(const Case& c, const char* name) {
  std::vector<double> e_defl, e_short;
  for (int n : {25, 50, 100, 200}) {
    const ChainModel m = compile_chain(cantilever(n, c.linear_density, c.tip_mass), horizontal(n));
    const Eigen::Vector3d tip = settle(m);
    e_defl.push_back(-tip.z() / c.ref.deflection - 1.0);
    e_short.push_back((1.0 - tip.x()) / c.ref.shortening - 1.0);
    std::printf("%s N = %3d: deflection %+.3e, shortening %+.3e (relative errors)\n", name, n, e_defl.back(),
                e_short.back());
  }
  // Within 0.5 % at N = 100, order 2 observed on every doubling.
  EXPECT_LT(std::abs(e_defl[2]), 0.005) << name;
  EXPECT_LT(std::abs(e_short[2]), 0.005) << name;
  for (std::size_t i = 1; i < e_defl.size(); ++i) {
    EXPECT_NEAR(std::log2(e_defl[i - 1] / e_defl[i]), 2.0, 0.15) << name << " deflection, doubling " << i;
    EXPECT_NEAR(std::log2(e_short[i - 1] / e_short[i]), 2.0, 0.15) << name << " shortening, doubling " << i;
  }
}

}  // namespace

TEST(Elastica, ShootingMatchesBisshoppDruckerEndLoadTable) {
  // Bisshopp & Drucker, Q. Appl. Math. 3 (1945) 272, table for P l^2 / EI = 1:
  // vertical tip deflection 0.30172 l, horizontal tip coordinate 0.94358 l.
  const elastica::Tip t = elastica::Cantilever{1.0, 1.0, 1.0, 0.0}.solve();
  EXPECT_NEAR(t.deflection, 0.30172, 2e-5);
  EXPECT_NEAR(1.0 - t.shortening, 0.94358, 2e-5);
  // Small loads: the linear cantilever P l^3 / (3 EI) and w l^4 / (8 EI).
  const double tip_load = elastica::Cantilever{1.0, 1.0, 1e-4, 0.0}.solve().deflection;
  const double weight = elastica::Cantilever{1.0, 1.0, 0.0, 1e-4}.solve().deflection;
  EXPECT_NEAR(tip_load, 1e-4 / 3, 1e-10);
  EXPECT_NEAR(weight, 1e-4 / 8, 1e-10);
}

TEST(ChainElastica, SelfWeightCantileverConvergesAtSecondOrder) {
  const double w = 3.0 * kEI;  // w l^3 / EI = 3 with l = 1
  expect_second_order({w / kG, 0.0, elastica::Cantilever{1.0, kEI, 0.0, w}.solve()}, "self-weight");
}

TEST(ChainElastica, EndLoadCantileverConvergesAtSecondOrder) {
  const double p = kEI;  // P l^2 / EI = 1; a tip mass on a (nearly) massless chain
  expect_second_order({1e-7, p / kG, elastica::Cantilever{1.0, kEI, p + 1e-7 * kG, 0.0}.solve()}, "end-load");
}

TEST(ChainElastica, GivenSpringsKeepTheRigsJointsAndConvergeAtFirstOrder) {
  // joint_springs = given, k = EI / d on every joint (the clamp joint included): the rig as built,
  // first order as a model of the continuum.
  const double w = 3.0 * kEI;
  const elastica::Tip ref = elastica::Cantilever{1.0, kEI, 0.0, w}.solve();
  std::vector<double> err;
  for (int n : {25, 50, 100}) {
    ChainSpec s = cantilever(n, w / kG, 0.0);
    s.joint_springs = ChainJointSprings::kGiven;
    s.joint_stiffness = kEI * n;
    const ChainModel m = compile_chain(s, horizontal(n));
    for (int k = 0; k < m.n_dof; ++k) EXPECT_EQ(m.stiffness(k), kEI * n);
    err.push_back(-settle(m).z() / ref.deflection - 1.0);
  }
  for (std::size_t i = 1; i < err.size(); ++i) EXPECT_NEAR(std::log2(err[i - 1] / err[i]), 1.0, 0.15);
}
