// validate() on specs built in code: each rule group, the tolerances, and reporting each problem once.
#include <gtest/gtest.h>

#include <limits>

#include "scenario/test_util.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

using test::base_spec;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string problems(const ScenarioSpec& s) { return validate(s).to_string(); }

TEST(Validate, DefaultsWithOnePhaseAreValid) { EXPECT_EQ(problems(base_spec()), ""); }

TEST(Validate, TheStructDefaultsAloneHaveNoPhase) {
  EXPECT_EQ(problems(ScenarioSpec{}), "phases = []: must list at least one phase\n");
}

TEST(Validate, NonFiniteNumbersAreReportedOnceAsMustBeFinite) {
  ScenarioSpec s = base_spec();
  s.plant.theta.EI = kNaN;
  s.integrator.dt = kInf;
  s.sensors.angle_network.positions = {0.0, kNaN, 1.0};
  s.controller.kappa_tip[0] = kNaN;
  s.phases[0].controller = s.controller;  // inherits the bad kappa_tip
  s.phases[0].controller.k1[0] = -kInf;   // and has a bad value of its own
  EXPECT_EQ(problems(s),
            "plant.theta.EI = nan: must be finite\n"
            "integrator.dt = inf: must be finite\n"
            "sensors.angle_network.positions[1] = nan: must be finite\n"
            "controller.kappa_tip[0] = nan: must be finite\n"
            "phases[0].controller.k1[0] = -inf: must be finite\n");
}

TEST(Validate, PlantKindChainRunsTheChainsOwnRules) {
  ScenarioSpec s = base_spec();
  s.plant.kind = PlantKind::kChain;
  EXPECT_EQ(problems(s), "");  // the default rig is valid
  s.plant.vertebrae = 1;  // the chain's link count (plant.chain.links was removed)
  const std::string p = problems(s);
  EXPECT_NE(p.find("plant.vertebrae = 1: must be >= 2 (the chain's rigid links)"), std::string::npos) << p;
}

TEST(Validate, SegmentEndsMustLieOnGridNodes) {
  ScenarioSpec s = base_spec();
  s.plant.length = 2.0;
  s.sensors.angle_network.positions = {0.0, 1.0, 2.0};
  s.plant.nodes = 96;
  s.plant.segments = {1.0, 2.0};  // node 48
  EXPECT_EQ(problems(s), "");
  s.plant.segments = {0.3, 2.0};  // 0.3 * 96 / 2 = 14.4
  EXPECT_EQ(problems(s),
            "plant.segments[0] = 0.3: must lie on a grid node (s * nodes / length = 14.399999999999999 is not an "
            "integer)\n");
  s.plant.nodes = 100;  // 0.3 * 100 / 2 = 15
  EXPECT_EQ(problems(s), "");
}

TEST(Validate, LastSegmentEndMatchesTheLengthToRoundOff) {
  ScenarioSpec s = base_spec();
  s.plant.length = 0.3;
  s.plant.segments = {0.1, 0.1 + 0.2};  // 0.30000000000000004
  s.sensors.angle_network.positions = {0.0, 0.3};
  EXPECT_EQ(problems(s), "");
  s.plant.segments = {0.1, 0.3 * (1 + 1e-10)};
  EXPECT_EQ(problems(s),
            "plant.segments = [0.1, 0.30000000003]: the last segment end must equal plant.length = 0.3\n"
            "plant.segments[1] = 0.30000000003: must lie on a grid node (s * nodes / length = 96.0000000096 is "
            "not an integer)\n");
}

TEST(Validate, DurationsAndPeriodsAreMultiplesOfDtWithinRoundOff) {
  ScenarioSpec s = base_spec();
  s.integrator.dt = 1e-4;
  s.phases[0].duration = 0.3;  // 0.3 / 1e-4 = 2999.9999999999995
  s.output.sample_every = 0.0007;
  s.sensors.tip_curvature.sampling.rate_hz = 2500;  // period 4e-4
  s.sensors.tip_curvature.sampling.delay = 3e-4;
  EXPECT_EQ(problems(s), "");
  s.phases[0].duration = 0.30005;
  s.output.sample_every = 0.00075;
  EXPECT_EQ(problems(s),
            "phases[0].duration = 0.30005: must be a positive integer multiple of integrator.dt = 1e-04\n"
            "output.sample_every = 0.00075: must be a positive integer multiple of integrator.dt = 1e-04\n");
}

TEST(Validate, ControlPeriodMustBeAMultipleOfDtOnlyWhenSampled) {
  ScenarioSpec s = base_spec();
  s.controller.rate_hz = 300;
  s.phases[0].controller = s.controller;
  EXPECT_EQ(problems(s), "");  // no controller: rate_hz unused
  s.controller.kind = ControllerKind::kTheorem1;
  s.phases[0].controller = s.controller;
  EXPECT_EQ(problems(s),
            "controller.rate_hz = 300: the control period 1/rate_hz = 0.0033333333333333335 s must be a positive "
            "integer multiple of integrator.dt = 0.001\n");
  s.controller.timing = ControlTiming::kContinuous;
  s.phases[0].controller = s.controller;
  EXPECT_EQ(problems(s), "");
}

TEST(Validate, LockedSegmentsFormAProximalOrDistalRun) {
  ScenarioSpec s = base_spec();
  s.plant.segments = {0.25, 0.5, 1.0};
  for (const std::vector<int>& ok : {std::vector<int>{}, {1}, {1, 2}, {2, 1}, {3}, {3, 2}, {1, 2, 3}}) {
    s.phases[0].locked = ok;
    EXPECT_EQ(problems(s), "") << testing::PrintToString(ok);
  }
  for (const std::vector<int>& bad : {std::vector<int>{2}, {1, 3}}) {
    s.phases[0].locked = bad;
    const std::string got = problems(s);
    EXPECT_NE(got.find("phases[0].locked = ["), std::string::npos) << got;
    EXPECT_NE(got.find(": the locked segments must be the first ones"), std::string::npos) << got;
    EXPECT_EQ(validate(s).items().size(), 1u) << got;
  }
}

TEST(Validate, AngleNetworkMustReachTheTip) {
  ScenarioSpec s = base_spec();
  s.sensors.angle_network.width = 0.12012;        // support half-width 0.06006
  s.sensors.angle_network.positions = {0.0, 0.94};  // |1 - 0.94| = 0.06 < 0.06006
  EXPECT_EQ(problems(s), "");
  s.sensors.angle_network.positions = {0.0, 0.9399};  // 0.0601 > 0.06006: chi(l) = 0
  EXPECT_EQ(problems(s),
            "sensors.angle_network.positions = [0, 0.9399]: no sensor weight reaches the tip s = l (chi(l) = 0), "
            "law (4.2) is undefined\n");
  s.sensors.angle_network.enabled = false;
  EXPECT_EQ(problems(s), "");
}

TEST(Validate, InheritedControllerProblemsAreReportedUnderControllerOnly) {
  ScenarioSpec s = base_spec();
  s.controller.k1 = {-1, 20};
  s.phases[0].controller = s.controller;
  PhaseSpec second = s.phases[0];
  second.controller.k1 = {-2, 20};
  s.phases.push_back(second);
  EXPECT_EQ(problems(s),
            "controller.k1[0] = -1: must be >= 0\n"
            "phases[1].controller.k1[0] = -2: must be >= 0\n");
}

TEST(Validate, ContinuousTimingNeedsTheUsedSensorIdeal) {
  ScenarioSpec s = base_spec();
  s.sensors.tip_curvature.sampling.quantization = 1e-3;  // not used by theorem1
  s.controller.kind = ControllerKind::kTheorem1;
  s.controller.timing = ControlTiming::kContinuous;
  s.phases[0].controller = s.controller;
  EXPECT_EQ(problems(s), "");
  s.controller.kind = ControllerKind::kTheorem2;
  s.phases[0].controller = s.controller;
  EXPECT_EQ(problems(s),
            "controller.timing = continuous: needs an ideal sensor, but sensors.tip_curvature.sampling.quantization = "
            "0.001 (must be 0; use timing sampled)\n");
  s.controller.timing = ControlTiming::kSampled;
  s.phases[0].controller = s.controller;
  EXPECT_EQ(problems(s), "");
}

TEST(Validate, TargetRulesApplyOnlyToTheorem1) {
  ScenarioSpec s = base_spec();
  s.phases[0].controller.target.kind = TargetShapeSpec::Kind::kVertebrae;  // empty theta
  EXPECT_EQ(problems(s), "");
  s.phases[0].controller.kind = ControllerKind::kTheorem1;
  EXPECT_EQ(problems(s),
            "phases[0].controller.target.theta = []: must list theta_i^d, i = 1..n (target kind vertebrae)\n");
}

TEST(Validate, InitialTableMustCoverTheArm) {
  ScenarioSpec s = base_spec();
  s.plant.initial.kind = InitialShapeSpec::Kind::kTable;
  s.plant.initial.s = {0.0, 0.5, 1.0};
  s.plant.initial.theta = {1.5, 1.0, 0.5};
  EXPECT_EQ(problems(s), "");
  s.plant.initial.s = {0.0, 0.5, 0.99};
  EXPECT_EQ(problems(s), "plant.initial.s = [0, 0.5, 0.99]: must cover [0, 1] (plant.length = 1)\n");
}

TEST(Validate, TorqueRulesFollowTheScheduleKind) {
  ScenarioSpec s = base_spec();
  s.phases[0].torque.start = 2.0;
  s.phases[0].torque.end = 2.0;  // unused while the kind is constant
  s.phases[0].torque.at = -1;
  EXPECT_EQ(problems(s), "");
  s.phases[0].torque.kind = TorqueScheduleSpec::Kind::kRamp;
  EXPECT_EQ(problems(s), "phases[0].torque.end = 2: must be > phases[0].torque.start = 2\n");
  s.phases[0].torque.kind = TorqueScheduleSpec::Kind::kStep;
  EXPECT_EQ(problems(s), "phases[0].torque.at = -1: must be >= 0\n");
}

TEST(Validate, SnapshotsLieWithinTheTotalDuration) {
  ScenarioSpec s = base_spec();
  s.phases[0].duration = 1.5;
  s.phases.push_back(s.phases[0]);
  s.phases[1].duration = 2.5;
  s.output.snapshots = {0.0, 4.0};
  EXPECT_EQ(problems(s), "");
  s.output.snapshots = {0.0, 4.001};
  EXPECT_EQ(problems(s), "output.snapshots[1] = 4.001: must be in [0, 4] (the total duration of the phases, s)\n");
}

TEST(Validate, IntegerRanges) {
  ScenarioSpec s = base_spec();
  s.plant.dimension = 3;
  s.plant.c_sign = -1;
  s.plant.nodes = 100000;
  s.plant.segments = {1.0};
  EXPECT_EQ(problems(s), "");
  s.plant.dimension = 1;
  s.plant.c_sign = 2;
  s.plant.nodes = 100001;
  EXPECT_EQ(problems(s),
            "plant.dimension = 1: must be 2 or 3\n"
            "plant.c_sign = 2: must be +1 or -1\n"
            "plant.nodes = 100001: must be in [8, 100000] (the upper bound is limits.max_nodes)\n");
}

}  // namespace
}  // namespace tentacle
