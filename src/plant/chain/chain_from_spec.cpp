#include "tentacle/plant/chain/chain_from_spec.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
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

bool world_objects_convertible(const WorldSpec& world) {
  for (const WorldObjectSpec& o : world.objects) {
    if (o.point.size() != 3 || o.normal.size() != 3 || o.axis.size() != 3) return false;
    const auto& dir = o.kind == WorldObjectSpec::Kind::kPlane ? o.normal : o.axis;
    if (!(std::hypot(dir[0], dir[1], dir[2]) > 0.0)) return false;
  }
  return true;
}

ChainGeometry chain_geometry(const PlantSpec& plant, const std::vector<LoadSpec>& loads, const WorldSpec* world) {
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
  if (world != nullptr) {
    if (!world_objects_convertible(*world)) throw std::invalid_argument("chain_geometry: invalid world.objects vectors");
    for (const WorldObjectSpec& o : world->objects) {
      if (!o.contact) continue;
      ContactObject c;
      c.kind = o.kind == WorldObjectSpec::Kind::kPlane    ? ContactObject::Kind::kPlane
               : o.kind == WorldObjectSpec::Kind::kSphere ? ContactObject::Kind::kSphere
                                                          : ContactObject::Kind::kCylinder;
      c.point = Eigen::Vector3d(o.point[0], o.point[1], o.point[2]);
      const auto& dir = o.kind == WorldObjectSpec::Kind::kPlane ? o.normal : o.axis;
      c.direction = Eigen::Vector3d(dir[0], dir[1], dir[2]).normalized();
      c.radius = o.radius;
      c.half_length = o.length > 0.0 ? 0.5 * o.length : std::numeric_limits<double>::infinity();
      if (o.length < 0.0 || std::isnan(o.length)) c.half_length = 0.5 * o.length;  // validate_chain names it
      c.friction = o.friction;
      g.objects.push_back(c);
    }
    const ContactSpec& cs = world->contact;
    g.contact = ContactSettings{cs.max_iterations, cs.tolerance, cs.drift_rate, cs.margin};
    g.arm_radius = cs.arm_radius;
  }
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
