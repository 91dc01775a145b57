// External loads (docs/loads.md) on both plants: the end-load cantilever on a horizontal base against
// the elastica (elastica.hpp), a distributed load equal to the weight reproduces physical gravity, and
// loads on a straight vertical arm.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "elastica.hpp"
#include "tentacle/kinematics/backbone.hpp"
#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/plant/distributed_plant.hpp"
#include "tentacle/plant/loads.hpp"

using namespace tentacle;

namespace {

constexpr double kEI = 1.5;
const std::vector<double> kHorizontal{0.0, M_PI / 2, 0.0};  // base +Z along world +X

LoadSpec point(std::vector<double> f, double s = -1.0) {
  LoadSpec l;
  l.force = std::move(f);
  l.s = s;
  return l;
}
LoadSpec distributed(std::vector<double> f, double a = 0.0, double b = -1.0) {
  LoadSpec l;
  l.kind = LoadSpec::Kind::kDistributed;
  l.force = std::move(f);
  l.s_begin = a;
  l.s_end = b;
  return l;
}

// ---- distributed plant: a heavily damped arm relaxed to rest, tip position in the world frame ----
PlantSpec arm(int nodes, GravityModel gravity, std::vector<double> rotation) {
  PlantSpec p;
  p.nodes = nodes;
  p.segments = {0.5, 1.0};
  p.gravity = gravity;
  p.g = 9.81;
  p.c_sign = -1;
  for (ChannelParams* c : {&p.theta, &p.q}) c->EI = kEI, c->c = 0.0, c->I_rho = 1e-3, c->b = 0.12;  // ~critical in mode 1
  p.base_pose.rotation = std::move(rotation);
  return p;
}

struct ArmRun {
  DistributedModel m;
  DistributedData d;
};

ArmRun relax(const PlantSpec& p, const std::vector<LoadSpec>& loads, double seconds = 2.0) {
  IntegratorSpec integ;
  integ.dt = 1e-3;
  ArmRun r{compile_distributed(p, integ, {{}}), {}};
  set_distributed_loads(r.m, resolve_loads(loads, p.length));
  r.d = make_distributed_data(r.m);
  const BoundaryTorque u;
  for (int i = 0; i < static_cast<int>(seconds / integ.dt); ++i) EXPECT_EQ(step_distributed(r.m, r.d, u), PlantStatus::kOk);
  EXPECT_LT(r.d.v[0].cwiseAbs().maxCoeff(), 1e-9) << "not at rest";
  return r;
}

Eigen::Vector3d arm_tip(const ArmRun& r) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> x(r.m.n_nodes, 3);
  kinematics::backbone(r.m.s, r.d.w[0], r.d.w[1], kinematics::Vec3::Zero(), x);
  kinematics::to_world(r.m.base_rotation, r.m.base_position, x);
  return x.row(r.m.n_nodes - 1).transpose();
}

// ---- chain: damped stepping to rest ----
ChainSpec chain(int links, double linear_density) {
  ChainSpec s;
  s.links = links;
  s.gap = 0.25 / links;
  s.EI = kEI;
  s.linear_density = linear_density;
  s.actuator = ChainActuator::kTipCouple;
  s.joint_damping = 1.0;
  s.integrator.theta = 1.0;
  s.integrator.max_substep = 0.01;
  return s;
}

ChainGeometry chain_geometry_for(const std::vector<LoadSpec>& loads, bool horizontal, bool gravity) {
  ChainGeometry g;
  g.segments = {1.0};
  g.gravity = gravity ? Eigen::Vector3d(0, 0, -9.81) : Eigen::Vector3d::Zero();
  if (horizontal) g.base_rotation = rotation_from_vector(kHorizontal);
  g.loads = resolve_loads(loads, 1.0);
  return g;
}

ChainData settle(const ChainModel& m) {
  ChainData d = make_chain_data(m);
  const ChainInput u = make_chain_input(m);
  for (int i = 0; i < 20000; ++i) {
    EXPECT_EQ(chain_step(m, d, 0.05, u), ChainStatus::kOk);
    if (i > 20 && d.v.cwiseAbs().maxCoeff() < 1e-11) break;
  }
  EXPECT_LT(d.v.cwiseAbs().maxCoeff(), 1e-11);
  return d;
}

}  // namespace

TEST(Loads, ResolveFillsTheTipDefaults) {
  const auto r = resolve_loads({point({1, 2, 3}), point({0, 0, 1}, 0.25), distributed({0, 0, -1}, 0.5)}, 2.0);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].s_begin, 2.0);
  EXPECT_EQ(r[1].s_begin, 0.25);
  EXPECT_TRUE(r[2].distributed);
  EXPECT_EQ(r[2].s_begin, 0.5);
  EXPECT_EQ(r[2].s_end, 2.0);
  EXPECT_THROW(resolve_loads({point({1, 2})}, 1.0), std::invalid_argument);
}

TEST(Loads, EndLoadCantileverOnBothPlantsMatchesTheElastica) {
  const double P = kEI;  // P l^2 / EI = 1
  const elastica::Tip ref = elastica::Cantilever{1.0, kEI, P, 0.0}.solve();
  const std::vector<LoadSpec> loads{point({0, 0, -P})};
  // distributed plant: no weight, horizontal clamp, second-order grid
  const ArmRun a = relax(arm(100, GravityModel::kOff, kHorizontal), loads);
  const Eigen::Vector3d ta = arm_tip(a);
  std::printf("distributed N = 100: deflection %+.3e, shortening %+.3e\n", -ta.z() / ref.deflection - 1,
              (1 - ta.x()) / ref.shortening - 1);
  EXPECT_NEAR(-ta.z() / ref.deflection, 1.0, 1e-3);
  EXPECT_NEAR((1.0 - ta.x()) / ref.shortening, 1.0, 2e-3);
  EXPECT_NEAR(a.d.w[0](a.m.n_nodes - 1), M_PI / 2 - ref.angle, 2e-3 * ref.angle);  // base-frame angle
  // chain: continuum springs, (nearly) massless vertebrae, within 0.5 % at N = 100
  const ChainModel m = compile_chain(chain(100, 1e-9), chain_geometry_for(loads, true, true));
  const Eigen::Vector3d tc = settle(m).joint_positions[100];
  std::printf("chain N = 100: deflection %+.3e, shortening %+.3e\n", -tc.z() / ref.deflection - 1,
              (1 - tc.x()) / ref.shortening - 1);
  EXPECT_NEAR(-tc.z() / ref.deflection, 1.0, 5e-3);
  EXPECT_NEAR((1.0 - tc.x()) / ref.shortening, 1.0, 5e-3);
}

TEST(Loads, DistributedLoadEqualToTheWeightReproducesPhysicalGravity) {
  // distributed plant, vertical and horizontal base: the weight rho_b g as a load, gravity off
  for (const auto& rot : {std::vector<double>{0, 0, 0}, kHorizontal}) {
    PlantSpec p = arm(96, GravityModel::kPhysical, rot);
    p.rho_b = 0.5;
    for (ChannelParams* c : {&p.theta, &p.q}) c->b = 0.02;  // a dynamic comparison, not only the rest state
    p.initial.kind = InitialShapeSpec::Kind::kConstantCurvature;
    p.initial.kappa = {0.8, 0.0};
    const ArmRun g = relax(p, {}, 0.0);
    ArmRun gr = g;
    PlantSpec q = p;
    q.gravity = GravityModel::kOff;
    ArmRun l = relax(q, {distributed({0, 0, -p.rho_b * p.g})}, 0.0);
    const BoundaryTorque u;
    for (int i = 0; i < 500; ++i) {
      ASSERT_EQ(step_distributed(gr.m, gr.d, u), PlantStatus::kOk);
      ASSERT_EQ(step_distributed(l.m, l.d, u), PlantStatus::kOk);
    }
    EXPECT_GT((gr.d.w[0] - g.d.w[0]).cwiseAbs().maxCoeff(), 1e-2) << "the arm moved";
    EXPECT_LT((gr.d.w[0] - l.d.w[0]).cwiseAbs().maxCoeff(), 1e-12);
  }
  // chain: vertebra weights vs the same load on a massive chain with gravity off (same inertia)
  std::vector<double> tip;
  for (bool as_load : {false, true}) {
    ChainSpec s = chain(24, 0.8);
    s.joint_damping = 0.05;
    s.integrator.theta = 0.5;
    s.integrator.max_substep = 1e-3;
    ChainGeometry g = chain_geometry_for(as_load ? std::vector<LoadSpec>{distributed({0, 0, -0.8 * 9.81})} : std::vector<LoadSpec>{},
                                         true, !as_load);
    const ChainModel m = compile_chain(s, g);
    ChainData d = make_chain_data(m);
    const ChainInput u = make_chain_input(m);
    for (int i = 0; i < 500; ++i) ASSERT_EQ(chain_step(m, d, 1e-3, u), ChainStatus::kOk);
    tip.push_back(d.joint_positions[24].z());
  }
  EXPECT_LT(tip[0], -0.05);  // it fell
  EXPECT_NEAR(tip[0], tip[1], 1e-12);
}

TEST(Loads, StraightVerticalArm) {
  // an axial compressive tip load below the buckling load (pi^2 EI / (4 l^2) = 3.7 N) keeps it
  // straight; a small lateral tip load gives the linear cantilever P l^3 / (3 EI).
  const double lateral = 1e-3;
  const ArmRun a = relax(arm(96, GravityModel::kOff, {0, 0, 0}), {point({0, 0, -2.0})}, 0.5);
  EXPECT_LT((a.d.w[0].array() - M_PI / 2).abs().maxCoeff(), 1e-12);
  const ArmRun b = relax(arm(96, GravityModel::kOff, {0, 0, 0}), {point({lateral, 0, 0})});
  EXPECT_NEAR(arm_tip(b).x() / (lateral / (3 * kEI)), 1.0, 2e-3);
  // a point load at mid-span: w(s) of a cantilever loaded at a = 0.5: tip = P a^2 (3 l - a) / (6 EI)
  const ArmRun c = relax(arm(96, GravityModel::kOff, {0, 0, 0}), {point({lateral, 0, 0}, 0.5)});
  EXPECT_NEAR(arm_tip(c).x() / (lateral * 0.25 * 2.5 / (6 * kEI)), 1.0, 2e-3);
  // the chain: the same checks
  const ChainData ca = settle(compile_chain(chain(48, 0.8), chain_geometry_for({point({0, 0, -2.0})}, false, false)));
  EXPECT_LT(ca.q.cwiseAbs().maxCoeff(), 1e-12);
  const ChainData cb = settle(compile_chain(chain(48, 0.8), chain_geometry_for({point({lateral, 0, 0})}, false, false)));
  EXPECT_NEAR(cb.joint_positions[48].x() / (lateral / (3 * kEI)), 1.0, 2e-3);
  const ChainData cc = settle(compile_chain(chain(48, 0.8), chain_geometry_for({point({lateral, 0, 0}, 0.5)}, false, false)));
  EXPECT_NEAR(cc.joint_positions[48].x() / (lateral * 0.25 * 2.5 / (6 * kEI)), 1.0, 2e-3);
}
