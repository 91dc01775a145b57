#include "tentacle/rig/frames.hpp"

namespace tentacle::rig {

SensorFrame make_sensor_frame(const RigLayout& l) {
  SensorFrame f;
  const auto n = static_cast<std::size_t>(l.n_channels * l.n_sensors);
  f.angles.assign(static_cast<std::size_t>(l.n_channels * l.n_links), 0.0);
  f.y.assign(n, 0.0);
  f.y_rate.assign(n, 0.0);
  f.film_counts.assign(static_cast<std::size_t>(l.n_films), 0);
  f.pressure.assign(static_cast<std::size_t>(l.n_segments), 0.0);
  return f;
}

CommandFrame make_command_frame(const RigLayout& l) {
  CommandFrame c;
  c.pressure.assign(static_cast<std::size_t>(l.n_segments), 0.0);
  return c;
}

}  // namespace tentacle::rig
