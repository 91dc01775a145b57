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
      {"plant.base_pose.position", &plant.base_pose.position},
      {"plant.base_pose.rotation", &plant.base_pose.rotation}};
  for (const auto& [name, v] : items)
    if (v->size() != 3) d.add(name, vec_text(*v), "must have 3 components (x, y, z)");
  if (c.gravity_direction.size() == 3 &&
      std::hypot(c.gravity_direction[0], c.gravity_direction[1], c.gravity_direction[2]) == 0.0)
    d.add("plant.chain.gravity_direction", vec_text(c.gravity_direction), "must not be the zero vector");
  return d;
}

ChainSpec chain_spec(const PlantSpec& plant) {
  ChainSpec c = plant.chain;
  c.links = plant.vertebrae;
  c.linear_density = plant.rho_b;
  return c;
}

ChainGeometry chain_geometry(const PlantSpec& plant, const std::vector<LoadSpec>& loads) {
  if (!validate_chain_pose(plant).ok()) throw std::invalid_argument("chain_geometry: invalid pose vectors");
  const ChainSpec& c = plant.chain;
  ChainGeometry g;
  g.length = plant.length;
  g.segments = plant.segments;
  g.dimension = plant.dimension;
  const Eigen::Vector3d dir(c.gravity_direction[0], c.gravity_direction[1], c.gravity_direction[2]);
  g.gravity = plant.gravity == GravityModel::kOff ? Eigen::Vector3d::Zero() : Eigen::Vector3d(plant.g * dir.normalized());
  const auto& bp = plant.base_pose.position;
  g.base_position = Eigen::Vector3d(bp[0], bp[1], bp[2]);
  g.base_rotation = rotation_from_vector(plant.base_pose.rotation);
  g.loads = resolve_loads(loads, plant.length);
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
