// The Theorem 1 design (controller_design.hpp): the secant for tau_d must end on a small residual. A network whose
// weighted state does not move with the torque makes the secant stagnate (F(t1) == F(t0)); the design must fail
// with a message saying so, not report success with an arbitrary torque (issue 7, §1).
#include <gtest/gtest.h>

#include <numbers>

#include "tentacle/control/controller_design.hpp"
#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {
namespace {

TEST(DesignTheorem1, AStagnatingSecantIsAFailureWithItsReason) {
  PlantSpec p;
  p.nodes = 48;
  IntegratorSpec integ;
  const DistributedModel m = compile_distributed(p, integ, {{1}});  // segment 1 locked: nodes 0..24 frozen
  const std::array<Eigen::VectorXd, 2> w_now = initial_shape(m);  // straight
  // all the weight on the frozen lock node s = 0.5: the WSV is the same whatever the torque
  AngleNetworkModel net;
  net.n_sensors = 1;
  net.positions = {0.5};
  net.width = 0.1;
  net.chi_int = {1.0};
  net.chi_bar = 1.0;
  net.chi_tip = 1.0;
  net.G = 1.0;
  net.wsv = Eigen::VectorXd::Zero(m.n_nodes);
  net.wsv(24) = 1.0;
  ControllerSpec c;
  c.kind = ControllerKind::kTheorem1;
  c.desired = DesiredMode::kWsvEquilibrium;
  c.target.kind = TargetShapeSpec::Kind::kConstantCurvature;
  c.target.kappa = {-5.0, 0.0};  // literal target at s = 0.5: pi/2 - 2.5, the frozen node stays at pi/2
  const Theorem1Design d = design_theorem1(m, 0, net, c, w_now);
  EXPECT_FALSE(d.ok);
  EXPECT_NE(d.message.find("desired state: the secant iteration for tau_d stagnated (channel theta"),
            std::string::npos)
      << d.message;
  EXPECT_NE(d.message.find("F(tau) = 2.5 rad"), std::string::npos) << d.message;
}

TEST(DesignTheorem1, AReachableTargetConvergesToASmallResidual) {
  // the same plant and target with the weight on a free node: the secant converges and the design holds
  PlantSpec p;
  p.nodes = 48;
  IntegratorSpec integ;
  const DistributedModel m = compile_distributed(p, integ, {{1}});
  const std::array<Eigen::VectorXd, 2> w_now = initial_shape(m);
  AngleNetworkModel net;
  net.n_sensors = 1;
  net.positions = {1.0};
  net.chi_int = {1.0};
  net.chi_bar = 1.0;
  net.chi_tip = 1.0;
  net.G = 1.0;
  net.wsv = Eigen::VectorXd::Zero(m.n_nodes);
  net.wsv(48) = 1.0;
  ControllerSpec c;
  c.kind = ControllerKind::kTheorem1;
  c.target.kappa = {-1.0, 0.0};
  const Theorem1Design d = design_theorem1(m, 0, net, c, w_now);
  ASSERT_TRUE(d.ok) << d.message;
  EXPECT_NEAR(net.wsv.dot(d.omega_d[0]), net.wsv.dot(d.omega_lit[0]), 1e-9);
}

}  // namespace
}  // namespace tentacle
