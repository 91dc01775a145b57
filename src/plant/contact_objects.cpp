// Analytic capsule-object distances (contact_objects.hpp).
#include "tentacle/plant/contact_objects.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace tentacle {

namespace {

// Any unit vector perpendicular to the unit u.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& u) {
  const Eigen::Vector3d e = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return u.cross(e).normalized();
}

// Closest point of segment [a, b] to the point c: parameter in [0, 1].
double closest_on_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  return l2 > 0.0 ? std::clamp((c - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
}

// Closest points of segment [a, b] (parameter s in [0, 1]) and the axis p + t u, |t| <= h (h may be inf).
void segment_axis(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                  double h, double& s, double& t) {
  const Eigen::Vector3d d1 = b - a, r = a - p;
  const double A = d1.squaredNorm(), B = d1.dot(u), C = r.dot(d1), F = r.dot(u);
  const double den = A - B * B;  // |u| = 1
  s = (A > 0.0 && den > 1e-14 * A) ? std::clamp((B * F - C) / den, 0.0, 1.0) : 0.0;
  for (int pass = 0; pass < 2; ++pass) {  // alternate projections settle in two passes for segment/segment
    t = std::clamp(F + s * B, -h, h);
    if (A > 0.0) s = std::clamp((t * B - C) / A, 0.0, 1.0);
  }
  t = std::clamp(F + s * B, -h, h);
}

ContactGeometry from_points(const Eigen::Vector3d& x, const Eigen::Vector3d& y, double R, double r,
                            const Eigen::Vector3d& fallback) {
  ContactGeometry g;
  const Eigen::Vector3d d = x - y;
  const double n = d.norm();
  g.normal = n > 1e-12 ? Eigen::Vector3d(d / n) : fallback;
  g.gap = n - R - r;
  g.point = x - r * g.normal;
  return g;
}

}  // namespace

ContactGeometry capsule_contact(const ContactObject& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) noexcept {
  switch (o.kind) {
    case ContactObject::Kind::kPlane: {
      const double da = o.direction.dot(a - o.point), db = o.direction.dot(b - o.point);
      const Eigen::Vector3d& x = db < da ? b : a;
      ContactGeometry g;
      g.normal = o.direction;
      g.gap = std::min(da, db) - r;
      g.point = x - r * o.direction;
      return g;
    }
    case ContactObject::Kind::kSphere: {
      const Eigen::Vector3d x = a + closest_on_segment(a, b, o.point) * (b - a);
      return from_points(x, o.point, o.radius, r, Eigen::Vector3d::UnitZ());
    }
    case ContactObject::Kind::kCylinder: {
      double s = 0.0, t = 0.0;
      segment_axis(a, b, o.point, o.direction, o.half_length, s, t);
      const Eigen::Vector3d x = a + s * (b - a), y = o.point + t * o.direction;
      return from_points(x, y, o.radius, r, perpendicular(o.direction));
    }
  }
  return {};
}

double object_distance(const ContactObject& o, const Eigen::Vector3d& x) noexcept {
  return capsule_contact(o, x, x, 0.0).gap;
}

}  // namespace tentacle
