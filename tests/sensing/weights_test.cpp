// Sensor weights (3.11)-(3.13) and the integrals (3.10), spec §4.1; the tip curvature functional.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tentacle/scenario/validate.hpp"
#include "tentacle/sensing/angle_network.hpp"
#include "tentacle/sensing/sampler.hpp"
#include "tentacle/sensing/tip_curvature.hpp"

namespace tentacle {
namespace {

constexpr double kPi = std::numbers::pi;

BackboneBasis nodes(int N, double l = 1.0) {
  BackboneBasis b;
  b.s = Eigen::VectorXd::LinSpaced(N + 1, 0.0, l);
  return b;
}

TEST(SensorWeights, EigenfunctionOfTheSecondDerivativeInsideEachSupport) {
  const double w = 0.12012, xi = 0.5, Lambda = kPi * kPi / (w * w), h = 1e-4;
  EXPECT_NEAR(Lambda, 684.0, 0.1);  // Section 5: Lambda = 684
  for (double x : {-0.05, -0.02, 0.0, 0.013, 0.055}) {
    const double s = xi + x;
    const double d2 = (sensor_weight(s + h, xi, w) - 2 * sensor_weight(s, xi, w) + sensor_weight(s - h, xi, w)) / (h * h);
    EXPECT_NEAR(d2, -Lambda * sensor_weight(s, xi, w), 1e-4 * Lambda);
  }
  // zero at the support edges, peak A = 1 at the sensor, zero slope there (3.13)
  EXPECT_NEAR(sensor_weight(xi + w / 2, xi, w), 0.0, 1e-15);
  EXPECT_EQ(sensor_weight(xi + w / 2 + 1e-9, xi, w), 0.0);
  EXPECT_DOUBLE_EQ(sensor_weight(xi, xi, w), 1.0);
}

TEST(SensorWeights, Section5NetworkIntegralsAndGain) {
  AngleNetworkSpec spec;  // xi = (0, 0.5, 1), w = 0.12012
  const double w = spec.width;
  const AngleNetworkModel net = compile_angle_network(spec, nodes(96), 0.0, 1.0);
  // half bump, full bump, half bump: chi_bar = 4 w / pi (spec §4.1)
  EXPECT_NEAR(net.chi_int[0], w / kPi, 1e-15);
  EXPECT_NEAR(net.chi_int[1], 2 * w / kPi, 1e-15);
  EXPECT_NEAR(net.chi_bar, 4 * w / kPi, 1e-15);
  EXPECT_NEAR(net.chi_bar, 0.15294, 1e-5);
  EXPECT_DOUBLE_EQ(net.chi_tip, 1.0);
  EXPECT_NEAR(net.G, 0.15294, 1e-5);
  // exact for piecewise-linear omega: a linear field's WSV is its weighted mean position, 0.5 m
  Eigen::VectorXd lin = nodes(96).s;
  EXPECT_NEAR(net.wsv.dot(lin), 0.5, 1e-14);
  EXPECT_NEAR(net.wsv.sum(), 1.0, 1e-14);
  // the weights integrate a smooth field to quadrature accuracy: int chi^1 cos(s) ds, analytically
  Eigen::VectorXd f = lin.array().cos();
  const double a = 0.5 - w / 2, b = 0.5 + w / 2, k = kPi / w;
  // int_a^b cos(k (s - 1/2)) cos(s) ds
  auto F = [&](double s) {
    const double u = s - 0.5;
    return 0.5 * (std::sin((k + 1) * u + 0.5) / (k + 1) + std::sin((k - 1) * u - 0.5) / (k - 1));
  };
  EXPECT_NEAR(net.W[1].dot(f), F(b) - F(a), 2e-6);  // piecewise-linear interpolation error O(ds^2)
}

TEST(SensorWeights, Sequence2NetworkOnTheActiveDomainIsTwoHalfBumps) {
  AngleNetworkSpec spec;
  const AngleNetworkModel net = compile_angle_network(spec, nodes(96), 0.5, 1.0);
  EXPECT_EQ(net.chi_int[0], 0.0);  // the sensor at 0 lies in the locked segment
  EXPECT_NEAR(net.chi_bar, 2 * spec.width / kPi, 1e-15);
  EXPECT_NEAR(net.G, 0.07647, 1e-5);
}

TEST(SensorWeights, PointReadingsUseTheValueAtTheSensorTimesTheWeightIntegral) {
  AngleNetworkSpec spec;
  spec.reading = AngleNetworkSpec::Reading::kPoint;
  const AngleNetworkModel net = compile_angle_network(spec, nodes(96), 0.0, 1.0);
  Eigen::VectorXd f = nodes(96).s.array().square();
  EXPECT_NEAR(net.W[1].dot(f), 0.25 * 2 * spec.width / kPi, 1e-15);
}

TEST(SensorWeights, ChiAtTheTipMustNotVanish) {
  ScenarioSpec s;
  s.phases.push_back(PhaseSpec{});
  s.sensors.angle_network.positions = {0.0, 0.5, 0.8};
  const Diagnostics d = validate(s);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.to_string().find("sensors.angle_network.positions = [0, 0.5, 0.8]: no sensor weight reaches the tip"),
            std::string::npos)
      << d.to_string();
}

TEST(TipCurvatureSensor, ReadsTheChordCurvatureOverOneVertebra) {
  const TipCurvatureModel t = compile_tip_curvature(1.0 / 24, nodes(96), 1.0);
  Eigen::VectorXd w = nodes(96).s.array().square();  // omega = s^2: chord slope over [l - L, l]
  const double L = 1.0 / 24;
  EXPECT_NEAR(t.P.dot(w), (1.0 - (1 - L) * (1 - L)) / L, 1e-12);
}

TEST(Sampler, RateDelayNoiseAndQuantisation) {
  SamplingSpec sp;
  sp.rate_hz = 250;  // every 4 steps of 1 ms
  sp.delay = 2e-3;   // 2 steps
  sp.quantization = 0.5;
  SampledBank bank;
  bank.configure(sp, 1, 0, 1e-3);
  Rng rng(1);
  std::vector<double> seen;
  for (int k = 0; k < 12; ++k) {
    const double x = static_cast<double>(k);  // exact signal = step index
    bank.update(k, &x, rng);
    seen.push_back(bank.held()[0]);
  }
  // samples at steps 0, 4, 8 of the value 2 steps earlier (the first value before that), held, rounded to 0.5
  const std::vector<double> expect{0, 0, 0, 0, 2, 2, 2, 2, 6, 6, 6, 6};
  EXPECT_EQ(seen, expect);
  // noise: seeded, reproducible, and of the requested spread
  SamplingSpec ns;
  ns.noise_std = 0.1;
  SampledBank a, b;
  a.configure(ns, 1, 0, 1e-3);
  b.configure(ns, 1, 0, 1e-3);
  Rng ra(7), rb(7);
  double sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double x = 0.0;
    a.update(k, &x, ra);
    b.update(k, &x, rb);
    ASSERT_EQ(a.held()[0], b.held()[0]);
    sum2 += a.held()[0] * a.held()[0];
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.1, 0.003);
}

}  // namespace
}  // namespace tentacle

namespace tentacle {
namespace {

TEST(TipCurvatureSensor, OnVertebraSpansReadsTheLastJointOverOneSpacing) {
  // 24 spans of 1/24: l - L_s = 1 - 1/24 is the end of span 22 only up to round-off
  BackboneBasis b;
  b.kind = BackboneBasis::Kind::kSpans;
  b.start = Eigen::VectorXd::LinSpaced(24, 0.0, 23.0 / 24);
  b.end = b.start.array() + 1.0 / 24;
  const TipCurvatureModel t = compile_tip_curvature(1.0 / 24, b, 1.0);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(24);
  theta(23) = 0.1;
  theta(22) = 0.04;
  EXPECT_NEAR(t.P.dot(theta), (0.1 - 0.04) * 24, 1e-12);
}

}  // namespace
}  // namespace tentacle
