#pragma once
/// \file backbone.hpp
/// Backbone kinematics of the paper's Section 2, with the corrected (2.2) (spec §2, erratum E1).
///
/// The orientation of the backbone at arc length s is omega(s) = (theta(s), q(s)) (2.1). The unit tangent is
///   t = (cos(theta) sin(q), cos(q), sin(theta) sin(q)),
/// and the backbone is r(s) = r(0) + int_0^s t ds (every component integrated; the printed y row of (2.2)
/// lacks its integral). Frame: world X, Y, Z with Z up; straight and vertical is theta = q = pi/2.
/// In the planar case (q = pi/2) t = (cos theta, 0, sin theta): theta is measured from +X in the XOZ plane.
///
/// The paper's "curvatures" (2.3)-(2.8) are angle rates: kappa = (theta_s, q_s), kappa' = (theta_ss, q_ss).
/// The geometric curvature of the curve is |t_s| = sqrt(q_s^2 + sin^2(q) theta_s^2); both agree when planar.
/// The chart is singular where sin q = 0 (tangent along +-Y): theta is undefined there (spec §2).

#include <Eigen/Core>

namespace tentacle::kinematics {

using Vec3 = Eigen::Vector3d;

/// Unit tangent t(theta, q) of (2.2).
Vec3 tangent(double theta, double q);

/// Right-handed orthonormal frame (e_theta, e_q, t) with e_theta x e_q = t (spec §2):
/// e_theta = (-sin th, 0, cos th), e_q = (cos th cos q, -sin q, sin th cos q). Twist-free; for display.
struct Frame {
  Vec3 e_theta, e_q, t;
};
Frame frame(double theta, double q);

/// Geometric curvature |t_s| = sqrt(q_s^2 + sin^2(q) theta_s^2), 1/m.
double geometric_curvature(double theta_s, double q_s, double q);

/// True where the angle chart is singular, |sin q| < tol (default 1e-6).
bool chart_singular(double q, double tol = 1e-6);

/// Backbone positions by the trapezoid rule on a grid s_0 < s_1 < ... (any spacing):
/// r_0 = r0, r_{n+1} = r_n + (s_{n+1} - s_n) (t_n + t_{n+1}) / 2.
/// Shapes: s, theta, q of size n; r is (n x 3). Throws std::invalid_argument on size mismatch. No allocation.
void backbone(const Eigen::Ref<const Eigen::VectorXd>& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
              const Eigen::Ref<const Eigen::VectorXd>& q, const Vec3& r0,
              Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3>> r);

/// Backbone points from the base frame to the world frame, in place: r_i <- position + rotation r_i
/// (r as from backbone() with r0 = 0; the base pose of plant.base_pose). The identity pose (rotation
/// exactly I, position exactly 0) leaves r untouched, bit for bit. No allocation.
void to_world(const Eigen::Matrix3d& rotation, const Vec3& position, Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3>> r);

/// First derivative d f / ds on a uniform grid of spacing ds, second order everywhere
/// (central inside, one-sided three-point at both ends). Sizes equal, >= 3. No allocation.
void derivative(const Eigen::Ref<const Eigen::VectorXd>& f, double ds, Eigen::Ref<Eigen::VectorXd> df);

/// Second derivative on a uniform grid: central inside, and the ends copied from their neighbours
/// (first order there). Sizes equal, >= 3. No allocation.
void second_derivative(const Eigen::Ref<const Eigen::VectorXd>& f, double ds, Eigen::Ref<Eigen::VectorXd> d2f);

}  // namespace tentacle::kinematics
