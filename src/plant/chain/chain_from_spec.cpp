#include "tentacle/plant/chain/chain_from_spec.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace tentacle {

namespace {
std::string vec_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s + "]";
}
}  // namespace

Diagnostics validate_chain_pose(const PlantSpec& plant) {
  Diagnostics d;
  const ChainSpec& c = plant.chain;
  const std::pair<const char*, const std::vector<double>*> items[] = {
      {"plant.chain.gravity_direction", &c.gravity_direction},
      {"plant.chain.base_position", &c.base_position},
      {"plant.chain.base_rotation", &c.base_rotation}};
  for (const auto& [name, v] : items)
    if (v->size() != 3) d.add(name, vec_text(*v), "must have 3 components (x, y, z)");
  if (c.gravity_direction.size() == 3 &&
      std::hypot(c.gravity_direction[0], c.gravity_direction[1], c.gravity_direction[2]) == 0.0)
    d.add("plant.chain.gravity_direction", vec_text(c.gravity_direction), "must not be the zero vector");
  return d;
}

ChainGeometry chain_geometry(const PlantSpec& plant) {
  if (!validate_chain_pose(plant).ok()) throw std::invalid_argument("chain_geometry: invalid pose vectors");
  const ChainSpec& c = plant.chain;
  ChainGeometry g;
  g.length = plant.length;
  g.segments = plant.segments;
  g.dimension = plant.dimension;
  const Eigen::Vector3d dir(c.gravity_direction[0], c.gravity_direction[1], c.gravity_direction[2]);
  g.gravity = plant.gravity == GravityModel::kOff ? Eigen::Vector3d::Zero() : Eigen::Vector3d(plant.g * dir.normalized());
  g.base_position = Eigen::Vector3d(c.base_position[0], c.base_position[1], c.base_position[2]);
  const Eigen::Vector3d rv(c.base_rotation[0], c.base_rotation[1], c.base_rotation[2]);
  const double angle = rv.norm();
  g.base_rotation = angle > 0 ? Eigen::AngleAxisd(angle, rv / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  return g;
}

std::vector<double> phase_pressures(const PlantSpec& plant, const PhaseSpec& phase) {
  if (!phase.pressure.empty()) return phase.pressure;
  std::vector<double> p(plant.segments.size(), 0.0);
  for (int k : phase.locked)
    if (k >= 1 && k <= static_cast<int>(p.size())) p[k - 1] = plant.chain.pneumatic.max_pressure;
  return p;
}

}  // namespace tentacle
