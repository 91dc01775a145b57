#pragma once
// Spatial vector algebra (Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch. 2) in two
// flavours with one interface, so the articulated-body pass is written once:
//   Planar:  motion (omega, v_x, v_y) in the base XZ plane (2-D x = base X, 2-D y = base Z), omega
//            about base -Y (counter-clockwise from X to Z); 3x3 matrices.
//   Spatial: motion (omega, v), force (n, f); 6x6 matrices.
// Transforms are dense matrices B_X_A (motion, A -> B coordinates), forces go back with X^T.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tentacle::chain_internal {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

/// Rotation of a child frame relative to its parent for joint axis `axis` and angle `a`
/// (0: about -Y, 1: about +X, 2: about +Z), 3-D.
inline Eigen::Matrix3d axis_rotation(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0: r << c, 0, -s, 0, 1, 0, s, 0, c; break;   // R_y(-a)
    case 1: r << 1, 0, 0, 0, c, -s, 0, s, c; break;   // R_x(a)
    default: r << c, -s, 0, s, c, 0, 0, 0, 1; break;  // R_z(a)
  }
  return r;
}

/// Unit axis of DOF kind `axis` in its parent frame.
inline Eigen::Vector3d axis_vector(int axis) {
  switch (axis) {
    case 0: return {0, -1, 0};
    case 1: return {1, 0, 0};
    default: return {0, 0, 1};
  }
}

struct Planar {
  static constexpr int D = 3;
  using Vec = Eigen::Vector3d;
  using Mat = Eigen::Matrix3d;
  // B_X_A for a child rotated by angle a (about -Y) and offset by `up` along the parent's axis.
  static Mat joint_xform(int /*axis*/, double a, double up) {
    const double c = std::cos(a), s = std::sin(a);
    Mat x;  // E = R(a)^T; r = (0, up): v_B = E (v_A + omega (-r_y, r_x))
    x << 1, 0, 0, c * (-up), c, s, -s * (-up), -s, c;
    return x;
  }
  static Vec motion_axis(int /*axis*/) { return Vec(1, 0, 0); }
  static Mat crm(const Vec& v) {
    Mat m;
    m << 0, 0, 0, v(2), 0, -v(0), -v(1), v(0), 0;
    return m;
  }
  static Mat crf(const Vec& v) { return -crm(v).transpose(); }
  // Base acceleration that models gravity: a_0 = -g (2-D components of the base-frame gravity).
  static Vec gravity_accel(const Eigen::Vector3d& g_base) { return Vec(0, -g_base.x(), -g_base.z()); }
  // Angular velocity (base coordinates, 3-D) of a body with planar motion v.
  static Eigen::Vector3d omega3(const Vec& v, const Eigen::Matrix3d&) { return {0, -v(0), 0}; }
  // A body couple n (base coordinates, 3-D) in body coordinates, as a force vector.
  static Vec couple(const Eigen::Vector3d& n_base, const Eigen::Matrix3d&) { return Vec(-n_base.y(), 0, 0); }
  static Vec angular_drag(const Vec& v, double c) { return Vec(-c * v(0), 0, 0); }
  // Forces f_j (base coordinates) at heights z_j on the body axis, given as F = sum f_j and G = sum z_j f_j:
  // body force (n, f_x, f_z) with n = -(R^T G)_x (the moment e_z x R^T G about -Y).
  static Vec load(const Eigen::Vector3d& f_base, const Eigen::Vector3d& g_base, const Eigen::Matrix3d& r_base_body) {
    const Eigen::Vector3d f = r_base_body.transpose() * f_base, g = r_base_body.transpose() * g_base;
    return Vec(-g.x(), f.x(), f.z());
  }
};

struct Spatial {
  static constexpr int D = 6;
  using Vec = Eigen::Matrix<double, 6, 1>;
  using Mat = Eigen::Matrix<double, 6, 6>;
  static Mat joint_xform(int axis, double a, double up) {
    const Eigen::Matrix3d e = axis_rotation(axis, a).transpose();
    Mat x = Mat::Zero();
    x.topLeftCorner<3, 3>() = e;
    x.bottomRightCorner<3, 3>() = e;
    x.bottomLeftCorner<3, 3>() = -e * skew(Eigen::Vector3d(0, 0, up));
    return x;
  }
  static Vec motion_axis(int axis) {
    Vec s = Vec::Zero();
    s.head<3>() = axis_vector(axis);
    return s;
  }
  static Mat crm(const Vec& v) {
    Mat m = Mat::Zero();
    const Eigen::Matrix3d w = skew(v.head<3>());
    m.topLeftCorner<3, 3>() = w;
    m.bottomRightCorner<3, 3>() = w;
    m.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
    return m;
  }
  static Mat crf(const Vec& v) { return -crm(v).transpose(); }
  static Vec gravity_accel(const Eigen::Vector3d& g_base) {
    Vec a = Vec::Zero();
    a.tail<3>() = -g_base;
    return a;
  }
  static Eigen::Vector3d omega3(const Vec& v, const Eigen::Matrix3d& r_base_body) { return r_base_body * v.head<3>(); }
  static Vec couple(const Eigen::Vector3d& n_base, const Eigen::Matrix3d& r_base_body) {
    Vec f = Vec::Zero();
    f.head<3>() = r_base_body.transpose() * n_base;
    return f;
  }
  static Vec angular_drag(const Vec& v, double c) {
    Vec f = Vec::Zero();
    f.head<3>() = -c * v.head<3>();
    return f;
  }
  static Vec load(const Eigen::Vector3d& f_base, const Eigen::Vector3d& g_base, const Eigen::Matrix3d& r_base_body) {
    Vec f;
    f.tail<3>() = r_base_body.transpose() * f_base;
    f.head<3>() = Eigen::Vector3d::UnitZ().cross(r_base_body.transpose() * g_base);
    return f;
  }
};

/// Spatial inertia (body frame) of mass m with COM c and principal central moments j (x, y, z).
inline Eigen::Matrix<double, 6, 6> spatial_inertia(double m, const Eigen::Vector3d& c, const Eigen::Vector3d& j) {
  Eigen::Matrix<double, 6, 6> in = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d cx = skew(c);
  in.topLeftCorner<3, 3>() = Eigen::Matrix3d(j.asDiagonal()) + m * cx * cx.transpose();
  in.topRightCorner<3, 3>() = m * cx;
  in.bottomLeftCorner<3, 3>() = m * cx.transpose();
  in.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return in;
}

/// Planar inertia of mass m with COM (cx, cy) (2-D coordinates) and central moment jz.
inline Eigen::Matrix3d planar_inertia(double m, double cx, double cy, double jz) {
  Eigen::Matrix3d in;
  in << jz + m * (cx * cx + cy * cy), -m * cy, m * cx, -m * cy, m, 0, m * cx, 0, m;
  return in;
}

}  // namespace tentacle::chain_internal
