// Backbone kinematics against the exact-quadrature values of spec §2 (l = 1 m).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include <Eigen/Geometry>

#include "tentacle/kinematics/backbone.hpp"

namespace tentacle::kinematics {
namespace {

constexpr double kPi2 = std::numbers::pi / 2;

Vec3 tip_of(const std::function<double(double)>& th, const std::function<double(double)>& q, int n, double l = 1.0) {
  Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(n + 1, 0.0, l), t(n + 1), qq(n + 1);
  for (int i = 0; i <= n; ++i) {
    t(i) = th(s(i));
    qq(i) = q(s(i));
  }
  Eigen::Matrix<double, Eigen::Dynamic, 3> r(n + 1, 3);
  backbone(s, t, qq, Vec3::Zero(), r);
  return r.row(n).transpose();
}

void expect_tip(const std::function<double(double)>& th, const std::function<double(double)>& q, const Vec3& ref,
                double l = 1.0) {
  const Vec3 r = tip_of(th, q, 4000, l);
  EXPECT_NEAR(r.x(), ref.x(), 1e-5);
  EXPECT_NEAR(r.y(), ref.y(), 1e-5);
  EXPECT_NEAR(r.z(), ref.z(), 1e-5);
}

TEST(Backbone, StraightVerticalEndsAtUnitHeight) {
  expect_tip([](double) { return kPi2; }, [](double) { return kPi2; }, Vec3(0, 0, 1));
}

TEST(Backbone, Sequence1IdealShape) {
  auto th = [](double s) { return kPi2 - 5.3856 * s; };
  auto q = [](double) { return kPi2; };
  expect_tip(th, q, Vec3(0.06991, 0, -0.14517));
  expect_tip(th, q, Vec3(0.35297, 0, 0.08056), 0.5);
}

TEST(Backbone, Sequence2IdealShape) {
  auto th = [](double s) { return s <= 0.5 ? kPi2 - 5.3856 * s : kPi2 - 5.3856 * 0.5 + 5.3856 * (s - 0.5); };
  expect_tip(th, [](double) { return kPi2; }, Vec3(0.70595, 0, 0.16113));
  EXPECT_NEAR(th(1.0), kPi2, 1e-12);
}

TEST(Backbone, ProblemBConstantGradient) {
  expect_tip([](double s) { return kPi2 + 5 * s * s; }, [](double s) { return kPi2 + 0.1 * s * s; },
             Vec3(-0.26148, -0.03331, 0.18456));
}

TEST(Backbone, ConstantCurvature3D) {
  expect_tip([](double s) { return kPi2 + 10 * s; }, [](double s) { return kPi2 + 0.2 * s; },
             Vec3(-0.18252, -0.09967, -0.05301));
}

TEST(Backbone, TrapezoidRuleIsSecondOrder) {
  auto th = [](double s) { return kPi2 + 10 * s; };
  auto q = [](double s) { return kPi2 + 0.2 * s; };
  const Vec3 ref = tip_of(th, q, 64000);
  // observed order over a refinement sequence, the data printed on failure
  const double e1 = (tip_of(th, q, 50) - ref).norm(), e2 = (tip_of(th, q, 100) - ref).norm(),
               e3 = (tip_of(th, q, 200) - ref).norm();
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.05) << e1 << " " << e2 << " " << e3;
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.05) << e1 << " " << e2 << " " << e3;
}

TEST(Backbone, FrameIsRightHandedOrthonormal) {
  for (double th : {0.3, 1.2, 2.9})
    for (double q : {0.4, kPi2, 2.5}) {
      const Frame f = frame(th, q);
      EXPECT_NEAR(f.t.norm(), 1.0, 1e-14);
      EXPECT_NEAR(f.e_theta.dot(f.e_q), 0.0, 1e-14);
      EXPECT_NEAR((f.e_theta.cross(f.e_q) - f.t).norm(), 0.0, 1e-14);
      EXPECT_NEAR((tangent(th, q) - f.t).norm(), 0.0, 1e-15);
    }
}

TEST(Backbone, GeometricCurvatureAndChartSingularity) {
  // planar: |t_s| = |theta_s|; on a circle of latitude the curvature scales with sin q
  EXPECT_DOUBLE_EQ(geometric_curvature(-5.0, 0.0, kPi2), 5.0);
  EXPECT_NEAR(geometric_curvature(2.0, 0.0, std::numbers::pi / 6), 1.0, 1e-14);
  EXPECT_TRUE(chart_singular(0.0));
  EXPECT_TRUE(chart_singular(std::numbers::pi));
  EXPECT_FALSE(chart_singular(kPi2));
  // the numeric tangent derivative matches |t_s| for an arbitrary 3-D curve
  const double s = 0.3, h = 1e-6;
  auto th = [](double x) { return 1.0 + 2.0 * x; };
  auto q = [](double x) { return 0.8 + 0.5 * x; };
  const Vec3 ts = (tangent(th(s + h), q(s + h)) - tangent(th(s - h), q(s - h))) / (2 * h);
  EXPECT_NEAR(ts.norm(), geometric_curvature(2.0, 0.5, q(s)), 1e-8);
}

TEST(Backbone, SizeMismatchThrowsWithExpectedAndGot) {
  Eigen::VectorXd s(3), t(2), q(3);
  Eigen::Matrix<double, Eigen::Dynamic, 3> r(3, 3);
  try {
    backbone(s, t, q, Vec3::Zero(), r);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "backbone: theta has size 2, expected 3");
  }
}

}  // namespace
}  // namespace tentacle::kinematics
