// The meta's world: every world object with the name of its output columns (object<i> when unnamed), the arm's
// contact radius per segment, the base pose; a scenario without objects gives empty lists and the identity pose.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tentacle/view/run_meta.hpp"

namespace tentacle::test {
namespace {

TEST(RunMeta, WorldObjectsArmRadiusAndBasePose) {
  ScenarioSpec spec;
  spec.plant.kind = PlantKind::kChain;
  spec.plant.base_pose.position = {0.1, -0.2, 0.3};
  spec.plant.base_pose.rotation = {0.0, 1.5, 0.0};
  WorldObjectSpec plane;
  plane.name = "table";
  plane.normal = {0.0, 0.0, 1.0};
  plane.friction = 0.3;
  WorldObjectSpec cyl;
  cyl.kind = WorldObjectSpec::Kind::kCylinder;
  cyl.point = {-0.1, 0.0, 0.2};
  cyl.axis = {0.0, 1.0, 0.0};
  cyl.radius = 0.07;
  cyl.length = 0.4;
  cyl.contact = false;
  spec.world.objects = {plane, cyl};
  spec.world.contact.arm_radius = {0.02, 0.015};
  const auto m = nlohmann::json::parse(view::run_meta_json(spec, {}));
  const auto& o = m["world"]["objects"];
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0]["kind"], "plane");
  EXPECT_EQ(o[0]["name"], "table");
  EXPECT_EQ(o[0]["normal"], nlohmann::json::array({0.0, 0.0, 1.0}));
  EXPECT_EQ(o[0]["friction"], 0.3);
  EXPECT_EQ(o[0]["contact"], true);
  EXPECT_EQ(o[1]["kind"], "cylinder");
  EXPECT_EQ(o[1]["name"], "object1");  // as its columns would be named (src/sim/monitor.cpp)
  EXPECT_EQ(o[1]["point"], nlohmann::json::array({-0.1, 0.0, 0.2}));
  EXPECT_EQ(o[1]["axis"], nlohmann::json::array({0.0, 1.0, 0.0}));
  EXPECT_EQ(o[1]["radius"], 0.07);
  EXPECT_EQ(o[1]["length"], 0.4);
  EXPECT_EQ(o[1]["contact"], false);
  EXPECT_EQ(m["world"]["arm_radius"], nlohmann::json::array({0.02, 0.015}));
  EXPECT_EQ(m["base_pose"]["position"], nlohmann::json::array({0.1, -0.2, 0.3}));
  EXPECT_EQ(m["base_pose"]["rotation"], nlohmann::json::array({0.0, 1.5, 0.0}));
  EXPECT_TRUE(m["world"]["cylinder"].is_null());
}

TEST(RunMeta, NoObjectsByDefault) {
  const auto m = nlohmann::json::parse(view::run_meta_json(ScenarioSpec{}, {}));
  EXPECT_EQ(m["world"]["objects"], nlohmann::json::array());
  EXPECT_EQ(m["world"]["arm_radius"], nlohmann::json::array());
  EXPECT_EQ(m["base_pose"]["rotation"], nlohmann::json::array({0.0, 0.0, 0.0}));
}

}  // namespace
}  // namespace tentacle::test
