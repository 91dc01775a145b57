// Reading and writing scenario files: round trips, the embedded default, phase merging, messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

using test::read_text;
using test::source_path;

const std::string kSeq1 = "scenarios/paper/seq1.yaml";

ScenarioSpec roundtrip(const ScenarioSpec& s) {
  Diagnostics d;
  ScenarioSpec back = parse_scenario(to_yaml(s), {}, d);
  EXPECT_TRUE(d.ok()) << d.to_string() << "\n--- yaml:\n" << to_yaml(s);
  return back;
}

// Every field away from its default (values chosen to need all 17 significant digits).
ScenarioSpec everything_changed() {
  ScenarioSpec s;
  s.name = "all: \"options\" \xC3\xBC\n2";
  s.description = "~";
  s.seed = 18446744073709551615ULL;
  PlantSpec& p = s.plant;
  p.kind = PlantKind::kChain;
  p.length = 1.0 / 3.0;
  p.dimension = 3;
  p.base = BaseCondition::kNeumann;
  p.c_sign = -1;
  p.gravity = GravityModel::kPhysical;
  p.theta = {2.0 / 7.0, 0.1 + 0.2, 1e-300, 12345678.9};
  p.q = {3e-3, 0.7, 0.0, 1.5};
  p.rho_b = 0.81;
  p.g = 9.81;
  p.area = 5e-4;
  p.segments = {0.1, 0.2, 1.0 / 3.0};
  p.vertebrae = 12;
  p.nodes = 120;
  p.initial = {InitialShapeSpec::Kind::kTable, {1.5, -2.5}, 3, {0.25, -0.125}, {0, 0.1, 1.0 / 3.0},
               {1.5, 1.4, 1.3}, {1.6, 1.7, 1.8}};
  p.chain.joint_springs = ChainJointSprings::kGiven;
  p.chain.joint_stiffness = 7.0;
  p.base_pose = {{0.1, 0.2, 0.3}, {0.0, 1.0 / 3.0, 0.0}};
  s.loads = {{LoadSpec::Kind::kPoint, 0.25, 0.0, -1.0, {1.0, 2.0, 3.0}},
             {LoadSpec::Kind::kDistributed, -1.0, 0.1, 0.9, {0.0, 0.0, -2.5}}};
  s.integrator = {IntegratorScheme::kRk4, 2e-4, 55.5};
  auto& a = s.sensors.angle_network;
  a.enabled = false;
  a.positions = {0.05, 0.3};
  a.width = 0.2;
  a.reading = AngleNetworkSpec::Reading::kPoint;
  a.sampling = {500, 2e-3, 1e-3, 2e-2, 1e-4};
  auto& t = s.sensors.tip_curvature;
  t.enabled = false;
  t.length = 1.0 / 24.0;
  t.sampling = {250, 4e-3, 3e-3, 4e-2, 2e-4};
  ControllerSpec& c = s.controller;
  c.kind = ControllerKind::kTheorem2;
  c.k1 = {25, 15};
  c.k2 = {8, 4};
  c.target = {TargetShapeSpec::Kind::kTable, {1, 2}, true, {1, 2, 3}, {4, 5, 6}, {0, 0.5, 1}};
  c.desired = DesiredMode::kTipEquilibrium;
  c.network = NetworkDomain::kWhole;
  c.kappa_tip = {10, 0.2};
  c.tau_desired = TauDesired::kReduced;
  c.timing = ControlTiming::kContinuous;
  c.rate_hz = 250;
  c.torque_limit = 2.5;
  c.torque_rate_limit = 30;
  c.M = 11;
  PhaseSpec ph1;
  ph1.name = "first";
  ph1.duration = 1.5;
  ph1.locked = {1};
  ph1.torque = {TorqueScheduleSpec::Kind::kRamp, {1, 2}, 0.5, {3, 4}, {5, 6}, 0.25, 0.75, {7, 8}, {9, 10}};
  ph1.controller = c;
  PhaseSpec ph2 = ph1;
  ph2.name = "second";
  ph2.locked = {2, 3};
  ph2.torque.kind = TorqueScheduleSpec::Kind::kStep;
  ph2.controller.kind = ControllerKind::kTheorem1;
  ph2.controller.target.kind = TargetShapeSpec::Kind::kVertebrae;
  ph2.controller.target.q = {};
  s.phases = {ph1, ph2};
  s.output = {2e-3, {0, 0.5, 3}, 0.125};
  return s;
}

TEST(ScenarioYaml, Seq1FileRoundTripsExactly) {
  Diagnostics d;
  const ScenarioSpec s = load_scenario_file(source_path(kSeq1), {}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(roundtrip(s), s);
  // and the resolved text is a fixed point
  EXPECT_EQ(to_yaml(roundtrip(s)), to_yaml(s));
}

TEST(ScenarioYaml, Seq1ValuesAreTheSpecNumbers) {
  Diagnostics d;
  const ScenarioSpec s = load_scenario_file(source_path(kSeq1), {}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  // spec §8: c_theta = 8.5e-2 (erratum E20), w = 0.12012, kappa = -12 pi / 7 rad/m, k1 = 20, k2 = 8
  EXPECT_EQ(s.plant.theta.c, 8.5e-2);
  EXPECT_EQ(s.sensors.angle_network.width, 0.12012);
  EXPECT_NEAR(s.controller.target.kappa[0], -12.0 * std::numbers::pi / 7.0, 1e-14);
  EXPECT_EQ(s.controller.kind, ControllerKind::kTheorem1);
  EXPECT_EQ(s.controller.timing, ControlTiming::kContinuous);
  ASSERT_EQ(s.phases.size(), 1u);
  EXPECT_EQ(s.phases[0].name, "sequence1");
  EXPECT_EQ(s.phases[0].controller, s.controller);
  EXPECT_EQ(s.output.snapshots, (std::vector<double>{0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0}));
  EXPECT_TRUE(validate(s).ok()) << validate(s).to_string();
}

TEST(ScenarioYaml, EveryOptionNonDefaultRoundTripsExactly) {
  const ScenarioSpec s = everything_changed();
  // guard: the fixture really changes each section (operator== is field by field)
  const ScenarioSpec def;
  EXPECT_NE(s.plant.theta, def.plant.theta);
  EXPECT_NE(s.plant.initial, def.plant.initial);
  EXPECT_NE(s.sensors.angle_network.sampling, def.sensors.angle_network.sampling);
  EXPECT_NE(s.controller.target, def.controller.target);
  EXPECT_NE(s.output, def.output);
  const ScenarioSpec back = roundtrip(s);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.plant.length, 1.0 / 3.0);
  EXPECT_EQ(back.plant.theta.EI, 0.1 + 0.2);
  EXPECT_EQ(back.phases[1].controller.kind, ControllerKind::kTheorem1);
  EXPECT_EQ(back, s);
}

TEST(ScenarioYaml, DefaultScenarioIsTheSeq1File) {
  EXPECT_EQ(default_scenario_yaml(), read_text(source_path(kSeq1)));
  Diagnostics d1, d2;
  const ScenarioSpec a = parse_scenario(default_scenario_yaml(), {}, d1);
  const ScenarioSpec b = load_scenario_file(source_path(kSeq1), {}, d2);
  EXPECT_TRUE(d1.ok()) << d1.to_string();
  EXPECT_EQ(a, b);
}

TEST(ScenarioYaml, EmptyTextGivesTheStructDefaultsAndOneMainPhase) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario("", {}, d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  ScenarioSpec expected;
  PhaseSpec main;
  main.name = "main";
  main.duration = 4.0;
  expected.phases = {main};
  EXPECT_EQ(s, expected);
}

TEST(ScenarioYaml, ChannelsAcceptAScalarForBothChannels) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario("controller: {k1: 7.5, k2: [1, 2]}\n", {}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(s.controller.k1, (Channels{7.5, 7.5}));
  EXPECT_EQ(s.controller.k2, (Channels{1.0, 2.0}));
}

TEST(ScenarioYaml, PhaseControllerMergesKeyByKeyOverTheScenarioController) {
  const std::string text = R"(
controller:
  kind: theorem1
  k1: [20, 20]
  target: {kind: vertebrae, theta: [1.0, 2.0], relative: false}
phases:
  - {name: a, duration: 1}
  - name: b
    duration: 2
    locked: [1]
    controller:
      k1: 5
      target: {relative: true}
)";
  Diagnostics d;
  const ScenarioSpec s = parse_scenario(text, {}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_EQ(s.phases[0].controller, s.controller);
  const ControllerSpec& b = s.phases[1].controller;
  EXPECT_EQ(b.kind, ControllerKind::kTheorem1);
  EXPECT_EQ(b.k1, (Channels{5, 5}));
  EXPECT_EQ(b.k2, s.controller.k2);
  EXPECT_EQ(b.target.kind, TargetShapeSpec::Kind::kVertebrae);
  EXPECT_EQ(b.target.theta, (std::vector<double>{1.0, 2.0}));
  EXPECT_TRUE(b.target.relative);
  EXPECT_FALSE(s.controller.target.relative);
  EXPECT_EQ(s.phases[1].locked, (std::vector<int>{1}));
}

TEST(ScenarioYaml, InheritedControllerProblemsAreReportedOnce) {
  const std::string text = "controller: {k1: abc}\nphases:\n  - {name: a}\n  - {name: b, controller: {k2: x}}\n";
  Diagnostics d;
  parse_scenario(text, {}, d);
  EXPECT_EQ(d.to_string(),
            "controller.k1 = abc: must be a number or a 2-list [theta, q]\n"
            "phases[1].controller.k2 = x: must be a number or a 2-list [theta, q]\n");
}

TEST(ScenarioYaml, RejectedValuesKeepTheirDefaults) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario("plant: {nodes: abc, lenght: 2, g: 9.5}\n", {}, d);
  EXPECT_EQ(d.to_string(),
            "plant.nodes = abc: must be an integer\n"
            "plant.lenght: unknown key (did you mean 'length'?)\n");
  EXPECT_EQ(s.plant.nodes, PlantSpec{}.nodes);
  EXPECT_EQ(s.plant.length, PlantSpec{}.length);
  EXPECT_EQ(s.plant.g, 9.5);
}

TEST(ScenarioYaml, UnknownKeyWithNothingCloseListsTheKnownKeys) {
  Diagnostics d;
  parse_scenario("integrator: {stepsize: 1}\n", {}, d);
  EXPECT_EQ(d.to_string(), "integrator.stepsize: unknown key (known keys: scheme, dt, max_angle)\n");
}

TEST(ScenarioYaml, UnreadableFileNamesThePath) {
  const auto missing = (std::filesystem::temp_directory_path() / "tentacle-no-such-dir" / "x.yaml").string();
  Diagnostics d;
  const ScenarioSpec s = load_scenario_file(missing, {}, d);
  EXPECT_EQ(d.to_string(), missing + ": cannot read the scenario file\n");
  EXPECT_EQ(s.phases.size(), 1u);
  Diagnostics d2;
  const auto dir = std::filesystem::temp_directory_path().string();
  load_scenario_file(dir, {}, d2);
  EXPECT_EQ(d2.to_string(), dir + ": cannot read the scenario file\n");
}

TEST(ScenarioYaml, ResolvedYamlIsBlockStyleWithFlowLists) {
  const std::string y = to_yaml(everything_changed());
  EXPECT_NE(y.find("\nplant:\n  kind: chain\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n  segments: [0.1, 0.2, 0.3333333333333333]\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n    locked: [2, 3]\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\nseed: 18446744073709551615\n"), std::string::npos) << y;
}

}  // namespace
}  // namespace tentacle
