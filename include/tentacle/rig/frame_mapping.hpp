#pragma once
/// \file frame_mapping.hpp
/// Between the simulation's sensors and the rig's frames, both ways, with the core's sensor models (no second
/// copy of them):
///   - rig_layout: the frames a scenario's plant and sensors make (RigLayout);
///   - sense_frame: the simulated rig's sensor frame from a run's data: the delivered readings (after the sampling
///     model of sensing/sampler.hpp: rate, delay, noise, quantisation), the films' ADC counts (the held reading
///     re-digitised through the film's bridge and ADC, plant/chain/thick_film.hpp: exactly the counts the
///     delivered reading came from when the film's sampling adds no noise), the motor, the pressures, the angles;
///   - FrameReader: the runtime's Readings from a sensor frame: the angle network and tip readings as delivered,
///     the films calibrated from their counts (film_curvature_from_counts) and their rates from the core's
///     FilmRateEstimator at the film's sample instants.

#include <array>
#include <cstdint>

#include "tentacle/rig/frames.hpp"
#include "tentacle/sensing/readings.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::rig {

/// The frames of `m`: channels, network sensors, films and segments (chain), angle samples (chain: vertebrae;
/// distributed: nodes), tip sensor.
RigLayout rig_layout(const Model& m);

/// Fills `f` (made for rig_layout(m)) from the data; sequence, timestamp and flags are the caller's. No
/// allocation. The motor position is the pulley angle the cable travel implies, cable_radius (theta_tip -
/// pi/2) / pulley_radius (0 without tendons); the current is the motor model's (0 without a motor).
void sense_frame(const Model& m, const Data& d, SensorFrame& f) noexcept;

/// The film ADC counts that give the calibrated curvature `kappa` (rad/m), through the film's law, bridge and
/// converter (thick_film.hpp).
std::int32_t film_counts_of(const ChainThickFilmSpec& film, double kappa) noexcept;

/// The runtime's side: Readings from sensor frames. Allocates in the constructor only.
class FrameReader {
 public:
  explicit FrameReader(const Model& m);
  /// The readings of frame `f` at time t (s), step `step` (the control instant's integrator step): y, y_rate,
  /// kappa_m, kappa_m_rate copied, films calibrated from counts; at a film sample instant (step a multiple of the
  /// film's sample period) the film rate estimate advances, over the real interval since the last frame read (a
  /// lost frame is not taken for one period). Also the angle samples per channel (angles()). No
  /// allocation.
  const Readings& read(const SensorFrame& f, double t, std::int64_t step) noexcept;
  [[nodiscard]] const Readings& readings() const noexcept { return r_; }
  /// The angle samples of the last frame per channel (n_links each; a planar arm's second channel: zeros).
  [[nodiscard]] const std::array<Eigen::VectorXd, 2>& angles() const noexcept { return angles_; }
  /// Forgets the film rate history (a restart after the safe state).
  void reset_rates() noexcept { rate_.reset(); }

 private:
  const Model* m_;
  RigLayout layout_;
  Readings r_;
  std::array<Eigen::VectorXd, 2> angles_;
  FilmRateEstimator rate_;
  std::vector<double> film_now_;
  int film_period_steps_ = 1;
  std::int64_t film_last_step_ = -1;
};

}  // namespace tentacle::rig
