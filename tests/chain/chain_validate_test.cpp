// validate_chain lists every problem with its field name, value and rule; misuse throws.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {
bool has(const Diagnostics& d, const std::string& line) {
  const auto& it = d.items();
  return std::any_of(it.begin(), it.end(), [&](const Diagnostic& x) { return x.to_string() == line; });
}
}  // namespace

TEST(ChainValidate, DefaultsAreValid) {
  EXPECT_TRUE(validate_chain(ChainSpec{}, ChainGeometry{}).ok());
  ChainGeometry g3;
  g3.dimension = 3;
  EXPECT_TRUE(validate_chain(ChainSpec{}, g3).ok()) << validate_chain(ChainSpec{}, g3).to_string();
}

TEST(ChainValidate, ListsEveryProblem) {
  ChainSpec s;
  s.links = 1;
  s.joint_dofs = 4;
  s.EI = -1.0;
  s.joint_damping = -0.5;
  s.pneumatic.mu_static = 0.5;
  s.pneumatic.time_constant = 0.0;
  s.tendon.cable_radius = 0.05;
  s.motor.current_limit = std::nan("");
  s.film.adc_bits = 4;
  s.integrator.theta = 0.3;
  ChainGeometry g;
  g.dimension = 4;
  g.segments = {0.6, 0.5};
  const Diagnostics d = validate_chain(s, g);
  EXPECT_TRUE(has(d, "plant.dimension = 4: must be 2 or 3"));
  EXPECT_TRUE(has(d, "plant.segments[1] = 0.5: must be > 0.6 (strictly increasing, > 0)"));
  EXPECT_TRUE(has(d, "plant.segments[1] = 0.5: the last segment end must equal plant.length = 1"));
  EXPECT_TRUE(has(d, "plant.vertebrae = 1: must be >= 2 (the chain's rigid links)"));
  EXPECT_TRUE(has(d, "plant.chain.joint_dofs = 4: must be 2 (universal) or 3 (spherical)"));
  EXPECT_TRUE(has(d, "plant.chain.EI = -1: must be > 0"));
  EXPECT_TRUE(has(d, "plant.chain.joint_damping = -0.5: must be >= 0"));
  EXPECT_TRUE(has(d, "plant.chain.pneumatic.time_constant = 0: must be > 0"));
  EXPECT_TRUE(has(d, "plant.chain.pneumatic.mu_static = 0.5: must be >= plant.chain.pneumatic.mu_kinetic = 0.7"));
  EXPECT_TRUE(has(d, "plant.chain.tendon.cable_radius = 0.05: must be < plant.chain.vertebra_radius = 0.03 (holes inside the vertebra)"));
  EXPECT_TRUE(has(d, "plant.chain.motor.current_limit = nan: must be > 0"));
  EXPECT_TRUE(has(d, "plant.chain.film.adc_bits = 4: must be in [8, 24]"));
  EXPECT_TRUE(has(d, "plant.chain.integrator.theta = 0.3: must be in [0.5, 1]"));
  EXPECT_EQ(d.items().size(), 13u) << d.to_string();
}

TEST(ChainValidate, SegmentsHoldWholeVertebraeAndTheGapFits) {
  ChainSpec s;
  s.links = 10;
  s.gap = 0.2;
  ChainGeometry g;
  g.segments = {0.55, 1.0};
  const Diagnostics d = validate_chain(s, g);
  EXPECT_TRUE(has(d, "plant.segments[0] = 0.55: must be a multiple of the vertebra spacing 0.1 (segments hold whole vertebrae)"));
  EXPECT_TRUE(has(d, "plant.chain.gap = 0.2: must be < the vertebra spacing plant.length / plant.vertebrae = 0.1"));
  EXPECT_EQ(d.items().size(), 2u) << d.to_string();
}

TEST(ChainValidate, JointSpringsAreContinuumOrGiven) {
  ChainSpec s;
  s.joint_stiffness = 36.0;  // a given spring with continuum springs: a double meaning
  EXPECT_TRUE(has(validate_chain(s, ChainGeometry{}),
                  "plant.chain.joint_stiffness = 36: must be 0 (unset) with plant.chain.joint_springs = continuum "
                  "(springs from EI); set plant.chain.joint_springs = given for a rig with given joint springs"));
  s.joint_springs = ChainJointSprings::kGiven;
  EXPECT_TRUE(validate_chain(s, ChainGeometry{}).ok());
  s.joint_stiffness = 0.0;
  EXPECT_TRUE(has(validate_chain(s, ChainGeometry{}), "plant.chain.joint_stiffness = 0: must be > 0"));
}

TEST(ChainValidate, AutoGapScalesWithTheSpacingAndTheTipCoupleHasNoCables) {
  ChainSpec s;
  s.links = 200;  // the fixed 15 mm gap would exceed the 5 mm spacing
  ChainGeometry g;
  EXPECT_TRUE(validate_chain(s, g).ok()) << validate_chain(s, g).to_string();
  EXPECT_NEAR(compile_chain(s, g).gap, 0.36 / 200, 1e-15);
  s.links = 24;
  EXPECT_NEAR(compile_chain(s, g).gap, 0.015, 1e-15);
  s.tendon.cable_radius = 0.05;  // outside the vertebra: an error with tendons only
  EXPECT_FALSE(validate_chain(s, g).ok());
  s.actuator = ChainActuator::kTipCouple;
  EXPECT_TRUE(validate_chain(s, g).ok()) << validate_chain(s, g).to_string();
}

TEST(ChainValidate, PlanarBaseMustKeepTheYAxis) {
  ChainGeometry g;
  g.base_rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(has(validate_chain(ChainSpec{}, g), "plant.base_pose.rotation: 2-D chains move in the XZ plane: the rotation must keep the Y axis"));
  g.base_rotation(0, 0) = 2.0;
  EXPECT_TRUE(has(validate_chain(ChainSpec{}, g), "plant.base_pose.rotation: must be a proper rotation matrix (R^T R = I, det R = +1)"));
}

TEST(ChainValidate, CompileThrowsTheListAndStepRejectsMisuse) {
  ChainSpec s;
  s.EI = 0.0;
  try {
    compile_chain(s, ChainGeometry{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().to_string(), "plant.chain.EI = 0: must be > 0\n");
  }
  const ChainModel m = compile_chain(ChainSpec{}, ChainGeometry{});
  ChainData d = make_chain_data(m);
  ChainInput u;
  try {
    chain_step(m, d, 1e-3, u);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "chain_step: expected 2 segment pressures, got 0");
  }
  u = make_chain_input(m);
  EXPECT_THROW(chain_step(m, d, 0.0, u), std::invalid_argument);
  u.torque[0] = std::nan("");
  EXPECT_EQ(chain_step(m, d, 1e-3, u), ChainStatus::kNonFinite);
}
