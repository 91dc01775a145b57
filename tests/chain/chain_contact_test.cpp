// Contact with friction between the vertebrae and world objects (docs/contact.md), against what the plant code does
// not compute: the propped-cantilever beam formula, complementarity, energy, the capstan law, and the geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/plant/contact_objects.hpp"

using namespace tentacle;

namespace {

constexpr double kPi = std::numbers::pi;

// A horizontal cantilever along world +X (base turned about Y by pi/2), no gravity, EI = 1.5, length 1.
ChainSpec beam_spec(int links) {
  ChainSpec s;
  s.links = links;
  s.gap = 0.25 / links;
  s.actuator = ChainActuator::kTipCouple;
  s.joint_damping = 2.0;
  s.drag = 0.5;
  s.EI = 1.5;
  s.integrator.theta = 1.0;
  s.integrator.max_substep = 0.01;
  return s;
}

ChainGeometry beam_geometry(double tip_force) {
  ChainGeometry g;
  g.gravity.setZero();
  g.segments = {0.5, 1.0};
  g.base_rotation = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  if (tip_force != 0.0) g.loads.push_back(ArmLoad{false, 1.0, 1.0, Eigen::Vector3d(0, 0, -tip_force)});
  return g;
}

ContactObject plane_at(double z, double mu) {
  ContactObject o;
  o.kind = ContactObject::Kind::kPlane;
  o.point = Eigen::Vector3d(0, 0, z);
  o.direction = Eigen::Vector3d::UnitZ();
  o.friction = mu;
  return o;
}

void run(const ChainModel& m, ChainData& d, double seconds, double dt = 0.01) {
  const ChainInput u = make_chain_input(m);
  for (int i = 0; i < static_cast<int>(std::lround(seconds / dt)); ++i) ASSERT_EQ(chain_step(m, d, dt, u), ChainStatus::kOk);
}

double total_normal(const ChainData& d) {
  double s = 0.0;
  for (const auto& c : d.contacts) s += c.normal;
  return s;
}

}  // namespace

TEST(ContactGeometry, DistancesOfEachObjectKind) {
  const Eigen::Vector3d a(0, 0, 1), b(1, 0, 1);
  const ContactGeometry p = capsule_contact(plane_at(0.0, 0.0), a, Eigen::Vector3d(1, 0, 0.5), 0.1);
  EXPECT_NEAR(p.gap, 0.4, 1e-12);
  EXPECT_NEAR(p.point.x(), 1.0, 1e-12);
  ContactObject s;
  s.kind = ContactObject::Kind::kSphere;
  s.point = Eigen::Vector3d(0.5, 0, 0);
  s.radius = 0.3;
  const ContactGeometry sg = capsule_contact(s, a, b, 0.1);
  EXPECT_NEAR(sg.gap, 1.0 - 0.3 - 0.1, 1e-12);
  EXPECT_NEAR((sg.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  ContactObject c;
  c.kind = ContactObject::Kind::kCylinder;
  c.point = Eigen::Vector3d(0.3, 5.0, 0);
  c.direction = Eigen::Vector3d::UnitY();
  c.radius = 0.2;
  EXPECT_NEAR(capsule_contact(c, a, b, 0.1).gap, 1.0 - 0.2 - 0.1, 1e-12);
  c.half_length = 1.0;  // finite: the axis ends at y = 4, the segment at y = 0 is 4 away along the axis
  EXPECT_NEAR(capsule_contact(c, a, b, 0.1).gap, std::hypot(4.0, 1.0) - 0.3, 1e-12);
  // a segment crossing the axis obliquely
  c.half_length = std::numeric_limits<double>::infinity();
  const ContactGeometry x = capsule_contact(c, Eigen::Vector3d(0.3, -1, 0.5), Eigen::Vector3d(0.3, 1, 0.7), 0.0);
  EXPECT_NEAR(x.gap, 0.5 - 0.2, 1e-9);  // the segment end nearest the axis
}

TEST(ChainContact, CantileverOnAPlaneMatchesThePropFormula) {
  // A tip load F bends the cantilever by F l^3 / (3 EI) when free; a plane delta below the tip's rest line holds
  // the tip at delta, so the plane carries R = F - 3 EI delta / l^3 (linear beam, small deflection).
  const double F = 0.03, EI = 1.5, r = 0.01;
  const ChainModel free_m = compile_chain(beam_spec(24), beam_geometry(F));
  ChainData free_d = make_chain_data(free_m);
  run(free_m, free_d, 20.0);
  const double free_deflection = -free_d.joint_positions.back().z();
  EXPECT_NEAR(free_deflection, F / (3 * EI), 0.01 * F / (3 * EI));

  const double delta = 0.5 * F / (3 * EI);
  ChainGeometry g = beam_geometry(F);
  g.objects.push_back(plane_at(-delta - r, 0.0));
  g.arm_radius = {r, r};
  const ChainModel m = compile_chain(beam_spec(24), g);
  ChainData d = make_chain_data(m);
  run(m, d, 20.0);
  const double R = total_normal(d);
  EXPECT_NEAR(R, F - 3 * EI * delta, 0.02 * F);
  EXPECT_EQ(d.stats.contacts, 1);
  EXPECT_GT(d.contacts.back().normal, 0.0);  // the tip vertebra carries it
  EXPECT_NEAR(d.joint_positions.back().z(), -delta, 1e-4 * delta + 1e-9);
  EXPECT_EQ(d.stats.contact_unconverged, 0);
}

TEST(ChainContact, ComplementarityHoldsAtEveryStep) {
  // a chain falling under gravity onto a table with friction. Per step (one substep) and vertebra, with the
  // Jacobian rebuilt here from the joint positions at the start of the step (the configuration the solve uses) and
  // the end-of-step joint rates: lambda_n >= 0; the normal velocity v_n >= b, b = -gap / h for a gap >= 0 (the
  // contact may close the gap within the step, not cross it) and -drift_rate gap / h for a penetration;
  // lambda_n (v_n - b) = 0; |lambda_t| <= mu lambda_n; and a resting contact (gap <= 0) has v_n >= 0.
  ChainSpec s = beam_spec(12);
  s.integrator.theta = 0.5;
  s.integrator.max_substep = 1e-3;
  ChainGeometry g = beam_geometry(0.0);
  g.gravity = Eigen::Vector3d(0, 0, -9.81);
  g.objects.push_back(plane_at(-0.15, 0.4));
  g.arm_radius = {0.01, 0.01};
  const ChainModel m = compile_chain(s, g);
  ChainData d = make_chain_data(m);
  const ChainInput u = make_chain_input(m);
  const double h = 1e-3;
  int touched = 0, resting = 0;
  double worst_gap_velocity = 0.0, worst_product = 0.0;
  for (int step = 0; step < 1500; ++step) {
    const std::vector<Eigen::Vector3d> joints = d.joint_positions;  // the start of the step
    ASSERT_EQ(chain_step(m, d, h, u), ChainStatus::kOk) << "step " << step;
    ASSERT_EQ(d.stats.contact_unconverged, 0) << "step " << step;
    for (int i = 0; i < m.n_links; ++i) {
      const ContactSample& c = d.contacts[i];
      EXPECT_GE(c.normal, 0.0);
      EXPECT_LE(c.tangential, 0.4 * c.normal * (1 + 1e-9) + 1e-9);
      if (c.gap > m.geometry.contact.margin) continue;
      Eigen::Vector3d vel = Eigen::Vector3d::Zero();  // 2-D: joint j turns about -Y through joint j
      for (int j = 0; j <= i; ++j) vel += d.v(j) * Eigen::Vector3d(0, -1, 0).cross(c.point - joints[j]);
      const double vn = vel.z(), b = c.gap >= 0.0 ? -c.gap / h : -m.geometry.contact.drift_rate * c.gap / h;
      EXPECT_GE(vn - b, -1e-6) << "step " << step << " vertebra " << i;
      worst_gap_velocity = std::min(worst_gap_velocity, vn - b);
      worst_product = std::max(worst_product, std::abs(c.normal * (vn - b)));
      if (c.normal > 0.0) ++touched;
      if (c.normal > 0.0 && c.gap <= 0.0) {
        ++resting;
        EXPECT_GE(vn, -1e-6) << "step " << step << " vertebra " << i;
      }
    }
  }
  EXPECT_GT(touched, 1000);
  EXPECT_GT(resting, 100);
  EXPECT_LT(worst_product, 1e-6) << "lambda_n (v_n - b) up to " << worst_product << " W";
  EXPECT_LT(d.stats.max_penetration, 1e-3);
}

TEST(ChainContact, FrictionlessContactCreatesNoEnergy) {
  // no damping, no drag, no friction: a swinging chain hits a frictionless sphere; the energy never rises
  ChainSpec s = beam_spec(12);
  s.joint_damping = 0.0;
  s.drag = 0.0;
  s.integrator.theta = 0.5;
  s.integrator.max_substep = 5e-4;
  ChainGeometry g = beam_geometry(0.0);
  g.gravity = Eigen::Vector3d(0, 0, -9.81);
  ContactObject o;
  o.kind = ContactObject::Kind::kSphere;
  o.point = Eigen::Vector3d(0.6, 0, -0.45);
  o.radius = 0.15;
  g.objects.push_back(o);
  const ChainModel m = compile_chain(s, g);
  ChainData d = make_chain_data(m);
  const ChainInput u = make_chain_input(m);
  const double e0 = chain_energy(m, d).total();
  double worst = -1e9, scale = 0.0;
  int touched = 0;
  for (int step = 0; step < 1500; ++step) {
    ASSERT_EQ(chain_step(m, d, 1e-3, u), ChainStatus::kOk);
    touched += d.stats.contacts;
    const ChainEnergy e = chain_energy(m, d);
    worst = std::max(worst, e.total() - e0);
    scale = std::max(scale, std::abs(e.gravity));
  }
  EXPECT_GT(touched, 0);
  EXPECT_LT(worst, 1e-3 * scale) << "energy created: " << worst << " J of " << e0;
}
