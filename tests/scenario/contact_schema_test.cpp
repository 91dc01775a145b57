// world.objects / world.contact (docs/contact.md): read, written back exactly, checked; the start-in-contact warning.
#include <gtest/gtest.h>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

const char* kGrasp = R"(
plant: {kind: chain, dimension: 3, gravity: off}
world:
  objects:
    - {kind: cylinder, name: drum, point: [-0.1, 0, 0.2], axis: [0, 2, 0], radius: 0.07, friction: 0.4}
    - {kind: plane, point: [0, 0, -0.5]}
    - {kind: sphere, name: ball, point: [1, 1, 1], radius: 0.1, contact: false}
  contact: {max_iterations: 50, arm_radius: [0.02, 0.03]}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
)";

TEST(ContactSchema, ReadsWritesAndValidatesObjects) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario(kGrasp, {}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  ASSERT_EQ(s.world.objects.size(), 3u);
  EXPECT_EQ(s.world.objects[0].kind, WorldObjectSpec::Kind::kCylinder);
  EXPECT_EQ(s.world.objects[0].axis, (std::vector<double>{0, 2, 0}));
  EXPECT_DOUBLE_EQ(s.world.objects[0].friction, 0.4);
  EXPECT_EQ(s.world.objects[1].friction, 0.5);  // the default
  EXPECT_FALSE(s.world.objects[2].contact);
  EXPECT_EQ(s.world.contact.max_iterations, 50);
  EXPECT_EQ(s.world.contact.arm_radius, (std::vector<double>{0.02, 0.03}));
  const Diagnostics v = validate(s);
  EXPECT_TRUE(v.ok()) << v.to_string();
  EXPECT_TRUE(v.warnings().empty()) << v.warnings_to_string();
  Diagnostics d2;
  EXPECT_EQ(parse_scenario(to_yaml(s), {}, d2), s);  // exact round trip
  EXPECT_TRUE(d2.ok()) << d2.to_string();
  // --set reaches list items
  Diagnostics d3;
  const ScenarioSpec o = parse_scenario(kGrasp, {"world.objects[0].radius=0.05"}, d3);
  ASSERT_TRUE(d3.ok()) << d3.to_string();
  EXPECT_DOUBLE_EQ(o.world.objects[0].radius, 0.05);
}

TEST(ContactSchema, AnArmStartingInContactIsAWarning) {
  // the straight arm (radius 0.03) along +Z touches a sphere of radius 0.1 centred 0.13 m to its side
  Diagnostics d;
  const ScenarioSpec s = parse_scenario(R"(
plant: {kind: chain, dimension: 3, gravity: off}
world:
  objects:
    - {kind: sphere, name: ball, point: [0.13, 0, 0.5], radius: 0.1}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
)",
                                        {}, d);
  ASSERT_TRUE(d.ok()) << d.to_string();
  const Diagnostics v = validate(s);
  EXPECT_TRUE(v.ok()) << v.to_string();
  EXPECT_EQ(v.warnings_to_string(), "warning: world.objects[0] = 0: the arm starts in contact with the object (vertebra 11)\n");
}

}  // namespace
}  // namespace tentacle
