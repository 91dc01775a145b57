// External loads: tip defaults and the base rotation vector (plant/loads.hpp).
#include "tentacle/plant/loads.hpp"

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace tentacle {

std::vector<ArmLoad> resolve_loads(const std::vector<LoadSpec>& loads, double length) {
  std::vector<ArmLoad> out;
  out.reserve(loads.size());
  for (const LoadSpec& l : loads) {
    if (l.force.size() != 3)
      throw std::invalid_argument("resolve_loads: force must have 3 components, got " + std::to_string(l.force.size()));
    ArmLoad a;
    a.force = Eigen::Vector3d(l.force[0], l.force[1], l.force[2]);
    if (l.kind == LoadSpec::Kind::kPoint) {
      a.s_begin = a.s_end = l.s < 0.0 ? length : l.s;
    } else {
      a.distributed = true;
      a.s_begin = l.s_begin;
      a.s_end = l.s_end < 0.0 ? length : l.s_end;
    }
    out.push_back(a);
  }
  return out;
}

Eigen::Matrix3d rotation_from_vector(const std::vector<double>& rv) {
  if (rv.size() != 3)
    throw std::invalid_argument("rotation_from_vector: expected 3 components, got " + std::to_string(rv.size()));
  const Eigen::Vector3d v(rv[0], rv[1], rv[2]);
  const double angle = v.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, v / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

}  // namespace tentacle
