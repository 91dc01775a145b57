// Statics of the distributed plant: exact circular arcs, the analytic solution with the C term, locking.
#include <gtest/gtest.h>

#include <string>

#include <cmath>
#include <numbers>

#include "tentacle/kinematics/backbone.hpp"
#include "tentacle/plant/distributed_plant.hpp"
#include "tentacle/plant/distributed_statics.hpp"

namespace tentacle {
namespace {

constexpr double kPi2 = std::numbers::pi / 2;

PlantSpec arm(double c, int nodes = 96) {
  PlantSpec p;
  p.gravity = GravityModel::kOff;
  p.theta.c = c;
  p.nodes = nodes;
  return p;
}

// runs the dynamics to rest under a constant tip torque
DistributedData settle(const DistributedModel& m, double tau, int layout_switch_step = -1, int layout = 0,
                       int steps = 20000) {
  DistributedData d = make_distributed_data(m);
  BoundaryTorque u;
  u.offset = {tau, 0.0};
  for (int k = 0; k < steps; ++k) {
    if (k == layout_switch_step) set_layout(m, d, layout);
    EXPECT_EQ(step_distributed(m, d, u), PlantStatus::kOk);
  }
  return d;
}

TEST(DistributedStatics, TipTorqueGivesUniformCurvatureAndTheExactCircularArc) {
  PlantSpec p = arm(0.0);
  p.theta.b = 0.03;  // near critical damping of the first mode: rest within seconds
  IntegratorSpec integ;
  const DistributedModel m = compile_distributed(p, integ, {{}});
  const double tau = -0.3, kappa = tau / p.theta.EI;
  const DistributedData d = settle(m, tau);
  for (int i = 0; i < m.n_nodes; ++i) EXPECT_NEAR(d.w[0](i), kPi2 + kappa * m.s(i), 1e-9);
  // the tip of the arc of curvature kappa from the vertical: (cos(pi/2 + k l) - 0)/k ... exact
  const double l = p.length;
  Eigen::Matrix<double, Eigen::Dynamic, 3> r(m.n_nodes, 3);
  kinematics::backbone(m.s, d.w[0], d.w[1], kinematics::Vec3::Zero(), r);
  const double x = (std::sin(kPi2 + kappa * l) - 1.0) / kappa, z = -(std::cos(kPi2 + kappa * l)) / kappa;
  EXPECT_NEAR(r(m.n_nodes - 1, 0), x, 2e-4);  // trapezoid rule on the nodes, O(ds^2)
  EXPECT_NEAR(r(m.n_nodes - 1, 2), z, 2e-4);
}

TEST(DistributedStatics, StaticSolverMatchesTheAnalyticSolutionWithTheCTermAtSecondOrder) {
  // EI w'' + c (w - w_r) = 0, w(0) = w_r, EI w'(l) = tau  =>  w - w_r = tau sin(k s) / (EI k cos(k l)), k^2 = c/EI
  const int Ns[3] = {48, 96, 192};
  double err[3];
  for (int j = 0; j < 3; ++j) {
    const PlantSpec p = arm(0.085, Ns[j]);
    const DistributedModel m = compile_distributed(p, IntegratorSpec{}, {{}});
    std::array<Eigen::VectorXd, 2> w{Eigen::VectorXd::Constant(m.n_nodes, kPi2), Eigen::VectorXd::Constant(m.n_nodes, kPi2)};
    const double tau = -0.35, k = std::sqrt(0.085 / 0.1);
    ASSERT_TRUE(solve_static(m, 0, {tau, 0.0}, w).ok);
    err[j] = 0.0;
    for (int i = 0; i < m.n_nodes; ++i)
      err[j] = std::max(err[j], std::abs(w[0](i) - kPi2 - tau * std::sin(k * m.s(i)) / (0.1 * k * std::cos(k))));
  }
  const std::string data = "max errors at N = 48, 96, 192: " + std::to_string(err[0]) + " " + std::to_string(err[1]) +
                           " " + std::to_string(err[2]) + " rad";
  EXPECT_LT(err[1], 1e-4) << data;  // accuracy at the default grid
  EXPECT_NEAR(std::log2(err[0] / err[1]), 2.0, 0.15) << data;  // observed order over the refinement sequence
  EXPECT_NEAR(std::log2(err[1] / err[2]), 2.0, 0.15) << data;
}

TEST(DistributedLocking, LockedSegmentHoldsAndTheFreeSegmentMatchesTheAnalyticStatics) {
  PlantSpec p = arm(0.085);
  p.theta.b = 0.03;
  const DistributedModel m = compile_distributed(p, IntegratorSpec{}, {{}, {1}});
  const double tau1 = -0.2, tau2 = 0.3;
  DistributedData d = make_distributed_data(m);
  BoundaryTorque u;
  u.offset = {tau1, 0.0};
  for (int k = 0; k < 8000; ++k) step_distributed(m, d, u);
  set_layout(m, d, 1);
  const Eigen::VectorXd locked = d.w[0].head(49);
  u.offset = {tau2, 0.0};
  for (int k = 0; k < 15000; ++k) ASSERT_EQ(step_distributed(m, d, u), PlantStatus::kOk);
  // the locked segment did not move
  EXPECT_EQ((d.w[0].head(49) - locked).cwiseAbs().maxCoeff(), 0.0);
  // the free segment: w - w_r = A cos(k x) + B sin(k x), x = s - s1, w(s1) = lock, EI w'(l) = tau2
  const double kk = std::sqrt(0.085 / 0.1), s1 = 0.5, L = 0.5;
  const double A = locked(48) - kPi2, B = (tau2 / 0.1 + A * kk * std::sin(kk * L)) / (kk * std::cos(kk * L));
  for (int i = 48; i < m.n_nodes; ++i) {
    const double x = m.s(i) - s1;
    EXPECT_NEAR(d.w[0](i), kPi2 + A * std::cos(kk * x) + B * std::sin(kk * x), 2e-4) << i;
  }
}

TEST(DistributedLocking, DistalLockPassesTheCoupleAndRotatesRigidly) {
  PlantSpec p = arm(0.0);
  p.theta.b = 0.03;
  const DistributedModel m = compile_distributed(p, IntegratorSpec{}, {{2}});
  const DistributedData d = settle(m, -0.2);
  // proximal segment: uniform curvature tau / EI; the locked straight distal segment keeps its shape
  for (int i = 0; i <= 48; ++i) EXPECT_NEAR(d.w[0](i), kPi2 - 2.0 * m.s(i), 1e-9);
  for (int i = 49; i < m.n_nodes; ++i) EXPECT_NEAR(d.w[0](i), d.w[0](48), 1e-12);
}

TEST(DistributedLocking, LayoutsOfEveryPattern) {
  const PlantSpec p = arm(0.085);
  EXPECT_EQ(make_layout(p, {}).first_free, 1);
  EXPECT_EQ(make_layout(p, {}).last_free, 96);
  EXPECT_EQ(make_layout(p, {1}).first_free, 49);
  EXPECT_EQ(make_layout(p, {2}).last_free, 48);
  EXPECT_TRUE(make_layout(p, {1, 2}).all_locked);
  PlantSpec neu = p;
  neu.base = BaseCondition::kNeumann;
  EXPECT_TRUE(make_layout(neu, {}).neumann_left);
  EXPECT_EQ(make_layout(neu, {}).first_free, 0);
}

}  // namespace
}  // namespace tentacle
