#include "tentacle/kinematics/backbone.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tentacle::kinematics {

Vec3 tangent(double theta, double q) {
  const double sq = std::sin(q);
  return {std::cos(theta) * sq, std::cos(q), std::sin(theta) * sq};
}

Frame frame(double theta, double q) {
  const double ct = std::cos(theta), st = std::sin(theta), cq = std::cos(q), sq = std::sin(q);
  return {Vec3(-st, 0.0, ct), Vec3(ct * cq, -sq, st * cq), Vec3(ct * sq, cq, st * sq)};
}

double geometric_curvature(double theta_s, double q_s, double q) {
  const double sq = std::sin(q);
  return std::sqrt(q_s * q_s + sq * sq * theta_s * theta_s);
}

bool chart_singular(double q, double tol) { return std::abs(std::sin(q)) < tol; }

namespace {
void require_same(Eigen::Index a, Eigen::Index b, const char* what) {
  if (a != b)
    throw std::invalid_argument(std::string(what) + " has size " + std::to_string(a) + ", expected " +
                                std::to_string(b));
}
}  // namespace

void backbone(const Eigen::Ref<const Eigen::VectorXd>& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
              const Eigen::Ref<const Eigen::VectorXd>& q, const Vec3& r0,
              Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3>> r) {
  const Eigen::Index n = s.size();
  require_same(theta.size(), n, "backbone: theta");
  require_same(q.size(), n, "backbone: q");
  require_same(r.rows(), n, "backbone: r rows");
  if (n == 0) return;
  r.row(0) = r0.transpose();
  // planar arms (q = pi/2 everywhere) and other constant q: sin q and cos q once, a sincos of theta per node;
  // the same numbers as tangent() per node (the same libm calls on the same arguments)
  bool constant_q = true;
  for (Eigen::Index i = 1; i < n && constant_q; ++i) constant_q = q(i) == q(0);
  if (constant_q) {
    const double sq = std::sin(q(0)), cq = std::cos(q(0));
    double x = r0.x(), y = r0.y(), z = r0.z();
    double cp = std::cos(theta(0)) * sq, sp = std::sin(theta(0)) * sq;
    for (Eigen::Index i = 1; i < n; ++i) {
      const double c = std::cos(theta(i)) * sq, sn = std::sin(theta(i)) * sq;
      const double h = 0.5 * (s(i) - s(i - 1));
      x += h * (cp + c);
      y += h * (cq + cq);
      z += h * (sp + sn);
      r(i, 0) = x;
      r(i, 1) = y;
      r(i, 2) = z;
      cp = c;
      sp = sn;
    }
    return;
  }
  Vec3 t_prev = tangent(theta(0), q(0));
  for (Eigen::Index i = 1; i < n; ++i) {
    const Vec3 t_i = tangent(theta(i), q(i));
    r.row(i) = r.row(i - 1) + (0.5 * (s(i) - s(i - 1))) * (t_prev + t_i).transpose();
    t_prev = t_i;
  }
}

void derivative(const Eigen::Ref<const Eigen::VectorXd>& f, double ds, Eigen::Ref<Eigen::VectorXd> df) {
  const Eigen::Index n = f.size();
  require_same(df.size(), n, "derivative: output");
  if (n < 3) throw std::invalid_argument("derivative: needs >= 3 samples, got " + std::to_string(n));
  const double inv2 = 0.5 / ds;
  df(0) = (-3.0 * f(0) + 4.0 * f(1) - f(2)) * inv2;
  for (Eigen::Index i = 1; i + 1 < n; ++i) df(i) = (f(i + 1) - f(i - 1)) * inv2;
  df(n - 1) = (3.0 * f(n - 1) - 4.0 * f(n - 2) + f(n - 3)) * inv2;
}

void second_derivative(const Eigen::Ref<const Eigen::VectorXd>& f, double ds, Eigen::Ref<Eigen::VectorXd> d2f) {
  const Eigen::Index n = f.size();
  require_same(d2f.size(), n, "second_derivative: output");
  if (n < 3) throw std::invalid_argument("second_derivative: needs >= 3 samples, got " + std::to_string(n));
  const double inv = 1.0 / (ds * ds);
  for (Eigen::Index i = 1; i + 1 < n; ++i) d2f(i) = (f(i + 1) - 2.0 * f(i) + f(i - 1)) * inv;
  d2f(0) = d2f(1);
  d2f(n - 1) = d2f(n - 2);
}

void to_world(const Eigen::Matrix3d& rotation, const Vec3& position, Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, 3>> r) {
  if (rotation.isIdentity(0.0) && position.isZero(0.0)) return;
  for (Eigen::Index i = 0; i < r.rows(); ++i) r.row(i) = (position + rotation * r.row(i).transpose()).transpose();
}

}  // namespace tentacle::kinematics
