// SBDF2's restart rule (distributed_plant.hpp): a step without history is exactly one ARS222 step, and a
// torque jump (a new held command, or a schedule step) restarts the multistep history, so an open-loop run
// with a jump keeps second order. Without the restart the BDF2 formula would difference across the jump:
// y_{n+1} off by O(dt * jump), first order.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {
namespace {

PlantSpec arm() {
  PlantSpec p;  // gravity (paper model) on, clamped base, N = 96 by default
  p.nodes = 48;
  return p;
}

DistributedModel model(IntegratorScheme scheme, double dt) {
  IntegratorSpec integ;
  integ.scheme = scheme;
  integ.dt = dt;
  return compile_distributed(arm(), integ, {{}});
}

TEST(Sbdf2Restart, FirstStepIsExactlyAnArs222Step) {
  const DistributedModel ms = model(IntegratorScheme::kSbdf2, 1e-3), ma = model(IntegratorScheme::kArs222, 1e-3);
  DistributedData ds = make_distributed_data(ms), da = make_distributed_data(ma);
  BoundaryTorque u;
  u.offset = {-0.3, 0.0};
  ASSERT_EQ(step_distributed(ms, ds, u), PlantStatus::kOk);
  ASSERT_EQ(step_distributed(ma, da, u), PlantStatus::kOk);
  EXPECT_EQ(ds.w[0], da.w[0]);
  EXPECT_EQ(ds.v[0], da.v[0]);
  // the second step is a BDF2 step: it differs (both are second order, with different errors)
  step_distributed(ms, ds, u);
  step_distributed(ma, da, u);
  EXPECT_NE(ds.w[0], da.w[0]);
  // restart_history makes the next step one-step again: from equal states, equal results
  da = ds;
  restart_history(ds);
  DistributedData da2 = make_distributed_data(ma);
  da2.w = ds.w;
  da2.v = ds.v;
  da2.t = ds.t;
  step_distributed(ms, ds, u);
  step_distributed(ma, da2, u);
  EXPECT_EQ(ds.w[0], da2.w[0]);
}

TEST(Sbdf2Restart, ScheduleJumpsOnlyAtAStep) {
  TorqueScheduleSpec s;
  s.kind = TorqueScheduleSpec::Kind::kStep;
  s.at = 0.1;
  s.before = {0.0, 0.0};
  s.after = {-0.2, 0.0};
  const TorqueSchedule step(s);
  EXPECT_TRUE(step.jumps_in(0.099, 0.1));  // (t0, t1]: the step at t = at is seen at t1 = at
  EXPECT_FALSE(step.jumps_in(0.1, 0.101));
  EXPECT_FALSE(step.jumps_in(0.098, 0.099));
  s.after = s.before;
  EXPECT_FALSE(TorqueSchedule(s).jumps_in(0.099, 0.1));  // no change, no jump
  s.kind = TorqueScheduleSpec::Kind::kRamp;
  s.start = 0.0;
  s.end = 0.2;
  s.to = {1.0, 0.0};
  EXPECT_FALSE(TorqueSchedule(s).jumps_in(0.0, 0.2));  // continuous
}

// max |w(0.6 s) - w_ref| of an open-loop run whose held torque command jumps from -0.1 to -0.4 N m at t = 0.1 s
double jump_error(double dt) {
  auto run = [&](double h) {
    const DistributedModel m = model(IntegratorScheme::kSbdf2, h);
    DistributedData d = make_distributed_data(m);
    const int steps = static_cast<int>(std::lround(0.6 / h)), jump = static_cast<int>(std::lround(0.1 / h));
    BoundaryTorque u;
    for (int k = 0; k < steps; ++k) {
      u.offset = {k < jump ? -0.1 : -0.4, 0.0};
      EXPECT_EQ(step_distributed(m, d, u), PlantStatus::kOk);
    }
    return d.w[0];
  };
  return (run(dt) - run(dt / 8)).cwiseAbs().maxCoeff();
}

TEST(Sbdf2Restart, HeldCommandJumpKeepsSecondOrder) {
  const double e1 = jump_error(2e-3), e2 = jump_error(1e-3), e3 = jump_error(5e-4);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1) << e2 << " " << e3;
}

TEST(Sbdf2Restart, ScheduleStepRestartsWithAnArs222Step) {
  // a schedule evaluated at the stage times is first order at its jump for every scheme (the step that ends at
  // `at` sees the new value at its end); what SBDF2 adds is the restart: the step after is one ARS222 step
  const double dt = 1e-3;
  TorqueScheduleSpec s;
  s.kind = TorqueScheduleSpec::Kind::kStep;
  s.at = 0.05;
  s.before = {-0.1, 0.0};
  s.after = {-0.4, 0.0};
  const TorqueSchedule sched(s);
  BoundaryTorque u;
  u.schedule = &sched;
  const DistributedModel ms = model(IntegratorScheme::kSbdf2, dt), ma = model(IntegratorScheme::kArs222, dt);
  DistributedData d = make_distributed_data(ms);
  auto step_at = [&](const DistributedModel& m, DistributedData& x, int k) {
    x.t = k * dt;  // as the simulation keeps it
    EXPECT_EQ(step_distributed(m, x, u), PlantStatus::kOk);
  };
  for (int k = 0; k < 50; ++k) step_at(ms, d, k);  // the last of these ends at t = at
  for (int extra = 0; extra < 2; ++extra) {
    DistributedData a = make_distributed_data(ma);
    a.w = d.w;
    a.v = d.v;
    step_at(ms, d, 50 + extra);
    step_at(ma, a, 50 + extra);
    if (extra == 0) EXPECT_EQ(d.w[0], a.w[0]) << "the step after the jump is an ARS222 step";
    if (extra == 1) EXPECT_NE(d.w[0], a.w[0]) << "and the one after that a BDF2 step";
  }
}
}  // namespace
}  // namespace tentacle
