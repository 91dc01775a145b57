// Energy: with b = 0, h off and tau = 0 the semi-discrete system conserves its discrete energy exactly, and a
// one-step scheme of order p changes it only through its numerical dissipation: for a linear oscillator
// |R(i nu)|^2 = 1 - C nu^(p+2) + ..., a loss of O(dt^(p+2)) per step, O(dt^(p+1)) over a fixed time.
// So the drift over 0.5 s falls as dt^3 for ARS(2,2,2) (p = 2) and as dt^5 for RK4 (p = 4).
#include <gtest/gtest.h>

#include <cmath>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {
namespace {

double energy_drift(IntegratorScheme scheme, double dt, BaseCondition base) {
  PlantSpec p;
  p.gravity = GravityModel::kOff;
  p.theta.b = 0.0;
  p.base = base;
  p.nodes = 48;
  p.initial.kind = InitialShapeSpec::Kind::kMode;
  p.initial.mode = 2;
  p.initial.amplitude = {0.05, 0.0};
  IntegratorSpec integ;
  integ.scheme = scheme;
  integ.dt = dt;
  const DistributedModel m = compile_distributed(p, integ, {{}});
  DistributedData d = make_distributed_data(m);
  const double e0 = energy(m, d, {0, 0});
  BoundaryTorque u;
  const int steps = static_cast<int>(std::lround(0.5 / dt));
  for (int k = 0; k < steps; ++k) step_distributed(m, d, u);
  return std::abs(energy(m, d, {0, 0}) - e0) / std::abs(e0);
}

TEST(DistributedEnergy, Ars222DriftFallsAsDtCubed) {
  const double e1 = energy_drift(IntegratorScheme::kArs222, 2e-4, BaseCondition::kClamped);
  const double e2 = energy_drift(IntegratorScheme::kArs222, 1e-4, BaseCondition::kClamped);
  EXPECT_LT(e2, 1e-3);
  EXPECT_NEAR(std::log2(e1 / e2), 3.0, 0.2);
}

TEST(DistributedEnergy, Rk4DriftFallsAsDtToTheFifth) {
  const double e1 = energy_drift(IntegratorScheme::kRk4, 1e-4, BaseCondition::kNeumann);
  const double e2 = energy_drift(IntegratorScheme::kRk4, 5e-5, BaseCondition::kNeumann);
  EXPECT_LT(e2, 1e-6);
  EXPECT_NEAR(std::log2(e1 / e2), 5.0, 0.3);
}

}  // namespace
}  // namespace tentacle
