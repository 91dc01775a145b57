#pragma once
/// \file contact_objects.hpp
/// Rigid world objects the arm can touch (issue 13), resolved from the scenario's `world.objects`, and the
/// analytic distance from a vertebra (a capsule: the segment between two joints, swept by the arm radius r)
/// to each of them. Shared by the plants (the chain uses it; the distributed plant's penalty contact is to come).
///
/// Objects (world frame, SI):
///  - kPlane:    { x : n . (x - point) = 0 }, n the unit outward normal; the arm stays on the +n side.
///  - kSphere:   centre `point`, radius R.
///  - kCylinder: axis through `point` along the unit `axis`, radius R; half_length = infinity for an
///               infinite cylinder, else the axis is the segment point +- half_length axis and the object is
///               the capsule around it (finite cylinders have rounded ends in contact: documented, docs/contact.md).
/// Distance: for a capsule with axis segment [a, b] and radius r, the signed gap
///     g = min over x in [a, b] of dist(x, object) - r,
/// with the witness x* on the arm axis, the unit normal n (from the object towards the arm) and the contact
/// point on the arm's surface c = x* - r n. Plane: the lower endpoint (ties: a); sphere: the point of [a, b]
/// closest to the centre; cylinder: the closest points of [a, b] and the axis (line or segment).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <vector>

namespace tentacle {

struct ContactObject {
  enum class Kind { kPlane, kSphere, kCylinder };
  Kind kind = Kind::kPlane;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< plane: a point on it; sphere: centre; cylinder: on the axis
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< plane: unit outward normal; cylinder: unit axis
  double radius = 0.0;        ///< sphere, cylinder: R, m, > 0
  double half_length = std::numeric_limits<double>::infinity();  ///< cylinder: half the axis length, m (inf: infinite)
  double friction = 0.0;      ///< Coulomb coefficient mu >= 0 (0: frictionless)
};

/// Solver settings of the velocity-level contact (docs/contact.md).
struct ContactSettings {
  int max_iterations = 100;   ///< projected Gauss-Seidel sweeps per solve (the cap), >= 1
  double tolerance = 1.0e-8;  ///< m/s, > 0: a solve has converged when no contact's own velocity changed by more than
                              ///< this in a sweep (W_rr |dP_r|); the substep's fixed point then accepts velocity
                              ///< updates of this size too (the joint rates' own tolerance is far tighter)
  double drift_rate = 0.2;    ///< fraction of a penetration removed per substep (Baumgarte at velocity level), [0, 1]
  double margin = 0.01;       ///< gap below which a (vertebra, object) pair enters the solve, m, >= 0
};

/// Gap, normal and witness of a capsule [a, b] of radius r against one object (see the file comment).
struct ContactGeometry {
  double gap = 0.0;                                  ///< signed gap g, m (< 0: penetration)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit, from the object towards the arm
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< contact point on the arm's surface c = x* - r n
};
ContactGeometry capsule_contact(const ContactObject& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) noexcept;

/// The signed distance of a point x to the object's surface, m (< 0 inside).
double object_distance(const ContactObject& o, const Eigen::Vector3d& x) noexcept;

}  // namespace tentacle
