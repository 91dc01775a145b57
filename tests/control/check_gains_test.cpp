// ScenarioSpec -> certificate targets, and the check_gains aggregate.
#include "tentacle/control/check_gains.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace tentacle {
namespace {

PhaseSpec phase(std::string name, ControllerKind kind, Channels k1, Channels k2, double M, std::vector<int> locked = {}) {
  PhaseSpec p;
  p.name = std::move(name);
  p.controller.kind = kind;
  p.controller.k1 = k1;
  p.controller.k2 = k2;
  p.controller.M = M;
  p.locked = std::move(locked);
  return p;
}

// Problem A Sequence 1 + Problem B + experiment Step 2 (segment 1 locked), 3-D.
ScenarioSpec paper_scenario() {
  ScenarioSpec s;
  s.name = "paper";
  s.plant.dimension = 3;
  s.plant.q.b = 0.07;  // distinguishable from theta
  s.phases = {phase("seq1", ControllerKind::kTheorem1, {20, 21}, {8, 9}, 10),
              phase("open", ControllerKind::kNone, {0, 0}, {0, 0}, 0),
              phase("probB", ControllerKind::kTheorem2, {25, 15}, {8, 4}, 0),
              phase("step2", ControllerKind::kTheorem2, {25, 15}, {8, 4}, 0, {1})};
  return s;
}

TEST(CertificateTargets, MapsPhasesChannelsAndTheMovingLength) {
  std::vector<std::string> notes;
  const auto t = certificate_targets(paper_scenario(), &notes);
  ASSERT_EQ(t.size(), 6u);  // 3 controlled phases x (theta, q)
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "phase 1 (open): no theorem1/theorem2 controller, not checked");
  // Lambda = pi^2 / w^2, w = 0.12012 m -> 684 (spec §4.1).
  EXPECT_NEAR(t[0].inputs.Lambda, std::numbers::pi * std::numbers::pi / (0.12012 * 0.12012), 1e-9);
  EXPECT_NEAR(t[0].inputs.Lambda, 684.0, 0.05);
  EXPECT_EQ(t[0].channel, 0);
  EXPECT_EQ(t[1].channel, 1);
  EXPECT_EQ(t[1].inputs.k1, 21.0);
  EXPECT_EQ(t[1].inputs.k2, 9.0);
  EXPECT_EQ(t[1].inputs.b, 0.07);
  EXPECT_EQ(t[0].inputs.b, 0.06);
  EXPECT_EQ(t[0].inputs.M, 10.0);
  EXPECT_EQ(t[2].phase_index, 2u);
  EXPECT_EQ(t[2].controller, ControllerKind::kTheorem2);
  EXPECT_EQ(t[2].inputs.l, 1.0);
  EXPECT_EQ(t[4].phase_name, "step2");
  EXPECT_DOUBLE_EQ(t[4].inputs.l, 0.5);  // segment 1 of [0, 0.5, 1] locked
  EXPECT_EQ(t[5].inputs.k1, 15.0);
}

TEST(CertificateTargets, PlanarScenarioChecksThetaOnlyAndNoPhasesUsesTheScenarioController) {
  ScenarioSpec s;
  s.controller.kind = ControllerKind::kTheorem1;
  std::vector<std::string> notes;
  const auto t = certificate_targets(s, &notes);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].phase_name, "scenario controller");
  EXPECT_EQ(notes.at(0), "no phases: the scenario-level controller is checked as one phase");
}

TEST(CertificateTargets, BadFieldsAreListedWithTheirScenarioPaths) {
  ScenarioSpec s = paper_scenario();
  s.sensors.angle_network.width = 0.0;
  s.plant.theta.EI = -0.1;
  s.plant.c_sign = 2;
  s.phases[0].controller.k2 = {-1.0, 8.0};
  s.phases[3].locked = {3};
  try {
    certificate_targets(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    // validate()'s messages (check_gains runs the scenario's rules, it has no copy of them)
    const std::string got = e.diagnostics().to_string();
    for (const char* line : {"plant.c_sign = 2: must be +1 or -1\n", "plant.theta.EI = -0.1: must be > 0\n",
                             "sensors.angle_network.width = 0: must be > 0\n",
                             "phases[0].controller.k2[0] = -1: must be >= 0\n",
                             "phases[3].locked[0] = 3: must be a segment index in 1..2\n"})
      EXPECT_NE(got.find(line), std::string::npos) << line << "in:\n" << got;
  }
}

// check_gains runs validate() (issue 7 §3), so a rule it never had of its own is reported too.
TEST(CertificateTargets, RunsTheScenarioRules) {
  ScenarioSpec s = paper_scenario();
  s.output.sample_every = -1.0;
  s.sensors.angle_network.width = 1e300;
  try {
    certificate_targets(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string got = e.diagnostics().to_string();
    EXPECT_NE(got.find("output.sample_every = -1: must be >= 0\n"), std::string::npos) << got;
    EXPECT_NE(got.find("sensors.angle_network.width = 1e+300: must be 0 or of magnitude"), std::string::npos) << got;
  }
}

TEST(CheckGains, PaperScenarioFailsOnlyTheorem1AtM10) {
  const CheckGainsResult r = check_gains(paper_scenario());
  ASSERT_EQ(r.checks.size(), 6u);
  EXPECT_FALSE(r.corrected_hold());
  EXPECT_FALSE(r.checks[0].corrected.holds());  // k2 = 8 < M - b at M = 10
  EXPECT_TRUE(r.checks[0].printed.holds());
  for (std::size_t i = 2; i < 6; ++i) EXPECT_TRUE(r.checks[i].corrected.holds()) << i;
  // A failing corrected certificate comes with the smallest certified gains, which do certify.
  ASSERT_TRUE(r.checks[0].suggestion.has_value());
  ASSERT_TRUE(r.checks[0].suggestion->found);
  CertificateChannel fixed = r.checks[0].target.inputs;
  fixed.k1 = r.checks[0].suggestion->k1;
  fixed.k2 = r.checks[0].suggestion->k2;
  EXPECT_TRUE(certify(CertificateVariant::kTheorem1Corrected, fixed).holds());
  EXPECT_FALSE(r.checks[2].suggestion.has_value());
  EXPECT_FALSE(r.checks[2].synthesis.has_value());
  // Poles of the reduced models, solved here: Theorem 1 I s^2 + (b + k2) s + (EI Lambda - c + k1) = 0 (-10.97),
  // Theorem 2 (l^2 I/2) s^2 + (l^2 b/2 + K2) s + (K1 - l^2 c/2) = 0 on the moving length of phase 2 (-3.11)
  const auto slow_root = [](double a, double b, double c) { return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a); };
  const CertificateChannel& i0 = r.checks[0].target.inputs;
  const double S = i0.EI * i0.Lambda - i0.c;
  EXPECT_NEAR(r.checks[0].poles.slow.real(), slow_root(i0.I_rho, i0.b + i0.k2, S + i0.k1), 1e-9);
  EXPECT_NEAR(r.checks[0].poles.slow.real(), -10.97, 5e-3);
  const CertificateChannel& i2 = r.checks[2].target.inputs;
  const double l2 = i2.l * i2.l;
  EXPECT_NEAR(r.checks[2].poles.slow.real(),
              slow_root(l2 * i2.I_rho / 2, l2 * i2.b / 2 + i2.k2, i2.k1 - l2 * i2.c / 2), 1e-9);
  EXPECT_NEAR(r.checks[2].poles.slow.real(), -3.11, 5e-3);

  ScenarioSpec ok = paper_scenario();
  ok.phases[0].controller.k2 = {30, 30};
  const CheckGainsResult r2 = check_gains(ok, 0.2);
  EXPECT_TRUE(r2.corrected_hold());
  ASSERT_TRUE(r2.checks[0].synthesis.has_value());
  EXPECT_TRUE(r2.checks[0].synthesis->found);
  EXPECT_GE(r2.checks[0].synthesis->gamma, 0.2);
}

TEST(CheckGains, RejectsABadSynthesisGamma) {
  try {
    check_gains(paper_scenario(), 0.0);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "check_gains: expected a synthesis gamma > 0 and finite, got 0");
  }
}

// A law whose sensor lies on a locked segment has no feedback: not certified, an input error naming it (the
// certificate is computed on the free interval [s_a, s_b] only; sensing/sensing_domain.hpp).
TEST(CertificateTargets, ASensorOnALockedSegmentIsAnInputError) {
  ScenarioSpec s;
  s.plant.dimension = 3;
  s.phases = {phase("coil", ControllerKind::kTheorem2, {25, 15}, {8, 4}, 0, {2}),
              phase("net", ControllerKind::kTheorem1, {20, 20}, {8, 8}, 0, {2})};
  s.sensors.angle_network.positions = {0.0, 1.0};  // nothing reaches s_b = 0.5
  try {
    (void)certificate_targets(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.diagnostics().to_string();
    EXPECT_NE(m.find("phases[0].controller.kind = theorem2: the tip curvature sensor (at s = 1) lies on locked "
                     "segment 2 (locked = [2]): it reads a rigid part and law (4.5) has no feedback"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("phases[1].controller.kind = theorem1: no angle-sensor weight reaches s_b = 0.5"), std::string::npos)
        << m;
    EXPECT_NE(m.find("on locked segments: sensors.angle_network.positions[1] = 1 (segment 2)"), std::string::npos) << m;
  }
  // with a sensor at s_b = 0.5 the Theorem 1 phase is checked (and the proximal lock of Theorem 2 too)
  s.sensors.angle_network.positions = {0.0, 0.5, 1.0};
  s.phases[0].locked = {1};
  EXPECT_EQ(certificate_targets(s).size(), 4u);
}

}  // namespace
}  // namespace tentacle
