// Energy: with b = 0, h off and tau = 0 the semi-discrete system conserves its discrete energy exactly, and a
// one-step scheme of order p changes it only through its numerical dissipation: for a linear oscillator
// |R(i nu)|^2 = 1 - C nu^(p+2) + ..., a loss of O(dt^(p+2)) per step, O(dt^(p+1)) over a fixed time.
// So the drift over 0.5 s falls as dt^3 for ARS(2,2,2) (p = 2) and as dt^5 for RK4 (p = 4).
// SBDF2 (multistep): y' = i omega y gives the principal root of (3/2 - z) x^2 - 2 x + 1/2 = 0, z = i nu,
// nu = omega dt: x = 1 + z + z^2/2 + z^3/2 + z^4/8 + ..., so |x|^2 = 1 - nu^4/2 + O(nu^6) (the parasitic root
// ~ 1/3 dies out). The sampled mode sin((n - 1/2) pi s / l) is an exact eigenvector of the discrete operator
// (the mirror ghost node keeps it), so the relative loss after T is omega_h^4 dt^3 T / 2, omega_h the discrete
// frequency: order 3, with a known constant.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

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

// the drift at dt, dt/2, dt/4 and the two observed orders (data printed on failure)
struct Drifts {
  double e[3];
  double p1, p2;
  std::string data;
};
Drifts drifts(IntegratorScheme scheme, double dt, BaseCondition base) {
  Drifts d{};
  for (int k = 0; k < 3; ++k) d.e[k] = energy_drift(scheme, dt / (1 << k), base);
  d.p1 = std::log2(d.e[0] / d.e[1]);
  d.p2 = std::log2(d.e[1] / d.e[2]);
  d.data = "relative drifts at dt, dt/2, dt/4 (dt = " + std::to_string(dt) + "): " + std::to_string(d.e[0]) + " " +
           std::to_string(d.e[1]) + " " + std::to_string(d.e[2]);
  return d;
}

TEST(DistributedEnergy, Ars222DriftFallsAsDtCubed) {
  const Drifts d = drifts(IntegratorScheme::kArs222, 2e-4, BaseCondition::kClamped);
  EXPECT_LT(d.e[1], 1e-3) << d.data;
  EXPECT_NEAR(d.p1, 3.0, 0.2) << d.data;
  EXPECT_NEAR(d.p2, 3.0, 0.2) << d.data;
}

TEST(DistributedEnergy, Sbdf2DriftFallsAsDtCubedWithTheDerivedConstant) {
  const double dts[2] = {2e-4, 1e-4};
  double drift[2];
  for (int k = 0; k < 2; ++k) drift[k] = energy_drift(IntegratorScheme::kSbdf2, dts[k], BaseCondition::kClamped);
  const Drifts o = drifts(IntegratorScheme::kSbdf2, 2e-4, BaseCondition::kClamped);
  EXPECT_NEAR(o.p1, 3.0, 0.1) << o.data;
  EXPECT_NEAR(o.p2, 3.0, 0.1) << o.data;
  // omega_h^2 = (EI (2 - 2 cos(k ds)) / ds^2 - c) / I_rho for mode 2, N = 48 (b = 0)
  const ChannelParams cp;
  const double ds = 1.0 / 48, kk = 1.5 * std::numbers::pi;
  const double w2 = (cp.EI * (2.0 - 2.0 * std::cos(kk * ds)) / (ds * ds) - cp.c) / cp.I_rho;
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(drift[k] / (w2 * w2 * std::pow(dts[k], 3) * 0.5 / 2), 1.0, 0.02) << dts[k];
}

TEST(DistributedEnergy, Rk4DriftFallsAsDtToTheFifth) {
  const Drifts d = drifts(IntegratorScheme::kRk4, 2e-4, BaseCondition::kNeumann);
  EXPECT_LT(d.e[2], 1e-6) << d.data;
  EXPECT_NEAR(d.p1, 5.0, 0.3) << d.data;
  EXPECT_NEAR(d.p2, 5.0, 0.3) << d.data;
}

}  // namespace
}  // namespace tentacle
