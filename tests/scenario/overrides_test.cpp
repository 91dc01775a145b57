// --set overrides: applied to the YAML tree before reading, paths checked against the key tree.
#include <gtest/gtest.h>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"

namespace tentacle {
namespace {

ScenarioSpec seq1_with(const std::vector<std::string>& overrides, Diagnostics& d) {
  return parse_scenario(default_scenario_yaml(), overrides, d);
}

TEST(Overrides, SetExistingValues) {
  Diagnostics d;
  const ScenarioSpec s = seq1_with({"plant.theta.EI=0.2", "phases[0].duration=3", "controller.k1=[25,15]",
                                    "sensors.angle_network.positions=[0,1]", "name = renamed run"},
                                   d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(s.plant.theta.EI, 0.2);
  EXPECT_EQ(s.phases[0].duration, 3.0);
  EXPECT_EQ(s.controller.k1, (Channels{25, 15}));
  EXPECT_EQ(s.phases[0].controller.k1, (Channels{25, 15}));  // the phase inherits the override
  EXPECT_EQ(s.sensors.angle_network.positions, (std::vector<double>{0, 1}));
  EXPECT_EQ(s.name, "renamed run");
}

TEST(Overrides, LaterOverridesWin) {
  Diagnostics d;
  const ScenarioSpec s = seq1_with({"integrator.dt=2e-3", "integrator.dt=5e-4"}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(s.integrator.dt, 5e-4);
}

TEST(Overrides, ValidPathsAbsentFromTheFileAreCreated) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario("name: x\n",
                                        {"plant.q.EI=0.3", "sensors.tip_curvature.sampling.delay=0.002",
                                         "controller.target={kind: vertebrae, theta: [1, 2]}"},
                                        d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(s.plant.q.EI, 0.3);
  EXPECT_EQ(s.plant.theta.EI, ChannelParams{}.EI);
  EXPECT_EQ(s.sensors.tip_curvature.sampling.delay, 0.002);
  EXPECT_EQ(s.controller.target.kind, TargetShapeSpec::Kind::kVertebrae);
  EXPECT_EQ(s.controller.target.theta, (std::vector<double>{1, 2}));
}

TEST(Overrides, ImplicitMainPhaseIsPhaseZero) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario("", {"phases[0].duration=2", "phases[0].controller.kind=theorem2"}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  ASSERT_EQ(s.phases.size(), 1u);
  EXPECT_EQ(s.phases[0].name, "main");
  EXPECT_EQ(s.phases[0].duration, 2.0);
  EXPECT_EQ(s.phases[0].controller.kind, ControllerKind::kTheorem2);
  EXPECT_EQ(s.controller.kind, ControllerKind::kNone);
}

TEST(Overrides, OverrideValueIsReadWithTheUsualChecks) {
  Diagnostics d;
  seq1_with({"plant.nodes=abc", "plant.base=fixed"}, d);
  EXPECT_EQ(d.to_string(),
            "plant.base = fixed: must be one of clamped, neumann\n"
            "plant.nodes = abc: must be an integer\n");
}

struct BadOverride {
  std::string text;
  std::string message;
};

class BadOverrides : public testing::TestWithParam<BadOverride> {};

TEST_P(BadOverrides, AreNamed) {
  Diagnostics d;
  const ScenarioSpec s = seq1_with({GetParam().text}, d);
  EXPECT_EQ(d.to_string(), GetParam().message + "\n");
  Diagnostics clean;
  EXPECT_EQ(s, seq1_with({}, clean)) << "a rejected override must change nothing";
}

INSTANTIATE_TEST_SUITE_P(
    Overrides, BadOverrides,
    testing::Values(
        BadOverride{"plant.theta.EII=0.2", "--set plant.theta.EII: unknown key (did you mean 'EI'?)"},
        BadOverride{"plnt.nodes=10", "--set plnt: unknown key (did you mean 'plant'?)"},
        BadOverride{"phases[2].duration=1", "--set phases[2]: index out of range (the scenario has 1 entry)"},
        BadOverride{"phases[0].controler.k1=1", "--set phases[0].controler: unknown key (did you mean 'controller'?)"},
        BadOverride{"plant[0].nodes=1", "--set plant: is not a list: it takes no index"},
        BadOverride{"phases.duration=1", "--set phases: is a list: give an index, e.g. phases[0]"},
        BadOverride{"plant.length.x=1", "--set plant.length: is a value: it has no keys inside"},
        BadOverride{"plant.nodes", "--set plant.nodes: malformed override (expected path=value)"},
        BadOverride{"plant..nodes=3", "--set plant..nodes: malformed path (expected keys joined by '.', indices as [i])"},
        BadOverride{"phases[x].duration=3",
                    "--set phases[x].duration: malformed path (expected keys joined by '.', indices as [i])"},
        BadOverride{"controller.k1=[1,", "--set controller.k1 = [1,: the value is not valid YAML (end of sequence flow not found)"}));

}  // namespace
}  // namespace tentacle
