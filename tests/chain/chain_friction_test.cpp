// Pneumatic joint friction: a locked segment holds below its friction limit (exactly: no creep),
// slips above it, and releases cleanly when the pressure drops.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

struct Rig {
  ChainModel m;
  ChainData d;
  ChainInput u;
  double k, tau_s, tau_k;  // joint spring, static and kinetic friction limits at full pressure
};

Rig make_rig(int dim = 2) {
  ChainSpec s;
  s.actuator = ChainActuator::kTipCouple;
  s.joint_damping = 3.0;  // settle faster than the rig's 5 % (not a friction parameter)
  s.joint_springs = ChainJointSprings::kGiven;  // the rig's equal joint springs k = EI / d
  s.joint_stiffness = s.EI / (1.0 / s.links);
  ChainGeometry g;
  g.dimension = dim;
  g.gravity.setZero();
  Rig r{compile_chain(s, g), {}, {}, 0, 0, 0};
  r.d = make_chain_data(r.m);
  r.u = make_chain_input(r.m);
  const auto& p = s.pneumatic;
  const double normal = p.max_pressure * p.piston_area - p.spring_preload;
  r.k = s.joint_stiffness;
  r.tau_s = p.mu_static * normal * p.friction_radius;
  r.tau_k = p.mu_kinetic * normal * p.friction_radius;
  return r;
}

// Runs `seconds`, ramping the theta torque linearly to `to` over the first `ramp` seconds.
int run(Rig& r, double seconds, double to = NAN, double ramp = 0.0) {
  const double dt = 1e-3, from = r.u.torque[0];
  if (std::isnan(to)) to = from;
  int switches = 0;
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) {
    const double t = (i + 1) * dt;
    r.u.torque[0] = t >= ramp ? to : from + (to - from) * t / ramp;
    EXPECT_EQ(chain_step(r.m, r.d, dt, r.u), ChainStatus::kOk);
    switches += r.d.stats.mode_switches;
  }
  return switches;
}

}  // namespace

TEST(ChainFriction, LockedSegmentHoldsBelowItsLimitWithoutCreep) {
  Rig r = make_rig();
  r.u.torque = {2.0, 0.0};
  run(r, 6.0);  // bend freely
  r.u.pressure = {r.m.spec.pneumatic.max_pressure, 0.0};
  run(r, 1.0);  // lock segment 1 (pressure settles, ~20 time constants)
  const Eigen::VectorXd locked = r.d.q.head(12);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(r.d.stick[j], 1) << "joint " << j;
  run(r, 6.0, 2.0 - 0.8 * r.tau_s, 2.0);  // a slow moment change below the limit (no dynamic overshoot)
  EXPECT_EQ((r.d.q.head(12) - locked).cwiseAbs().maxCoeff(), 0.0);  // exactly frozen
  for (int j = 12; j < 24; ++j) EXPECT_NEAR(r.d.q(j), r.u.torque[0] / r.k, 1e-6) << "joint " << j;
}

TEST(ChainFriction, LockedSegmentSlipsAboveItsLimit) {
  Rig r = make_rig();
  r.u.pressure = {r.m.spec.pneumatic.max_pressure, 0.0};
  run(r, 1.0);
  const double tau = 1.3 * r.tau_s;
  run(r, 6.0, tau, 2.0);
  for (int j = 0; j < 12; ++j) {
    // It slipped and is stuck again at rest, where the static bound |tau - k q| <= tau_s holds.
    EXPECT_EQ(r.d.stick[j], 1) << "joint " << j;
    EXPECT_GE(r.d.q(j), (tau - r.tau_s) / r.k - 1e-9) << "joint " << j;
    EXPECT_LE(r.d.q(j), (tau + r.tau_s) / r.k + 1e-9) << "joint " << j;
  }
  for (int j = 12; j < 24; ++j) EXPECT_NEAR(r.d.q(j), tau / r.k, 1e-6);
}

TEST(ChainFriction, ReleasesCleanlyWithoutChattering) {
  Rig r = make_rig();
  r.u.pressure = {r.m.spec.pneumatic.max_pressure, 0.0};
  run(r, 1.0);
  run(r, 4.0, 0.8 * r.tau_s, 2.0);
  EXPECT_EQ(r.d.q.head(12).cwiseAbs().maxCoeff(), 0.0);
  r.u.pressure = {0.0, 0.0};
  // The joints break loose as the pressure falls; a few re-stick while friction is still there,
  // but no joint switches more than a few times (chattering would switch every step).
  const int during = run(r, 0.5);
  EXPECT_GE(during, 1);
  EXPECT_LE(during, 36);
  const int after = run(r, 8.0);  // friction gone (p A < preload after ~0.15 s): no switching at all
  EXPECT_EQ(after, 0);
  for (int j = 0; j < 24; ++j) EXPECT_NEAR(r.d.q(j), r.u.torque[0] / r.k, 1e-4) << "joint " << j;
}

TEST(ChainFriction, SpatialLockHoldsBothChannels) {
  Rig r = make_rig(3);
  r.u.pressure = {r.m.spec.pneumatic.max_pressure, 0.0};
  run(r, 1.0);
  for (int i = 0; i < 2000; ++i) {  // ramp both channels over 2 s
    r.u.torque = {0.6 * r.tau_s * (i + 1) / 2000.0, -0.6 * r.tau_s * (i + 1) / 2000.0};
    ASSERT_EQ(chain_step(r.m, r.d, 1e-3, r.u), ChainStatus::kOk);
  }
  run(r, 4.0);
  EXPECT_EQ(r.d.q.head(24).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(r.d.q.tail(24).cwiseAbs().minCoeff(), 0.5 * 0.6 * r.tau_s / r.k);
}
