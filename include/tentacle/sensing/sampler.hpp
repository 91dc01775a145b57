#pragma once
/// \file sampler.hpp
/// The sampling model shared by every sensor: sample rate, transport delay, Gaussian noise, quantisation.
///
/// A bank holds n scalar signals (value readings and rate readings) that share one SamplingSpec.
/// Every integrator step the exact signals are pushed into a delay line; at each sample instant
/// (every `period_steps` steps, starting at step 0) the held outputs become the exact signals of
/// `delay_steps` steps earlier (the initial values before that), plus N(0, std^2) noise, value readings
/// then rounded to the quantisation step. Between instants the outputs are held (zero-order hold).
/// Noise comes from the run's Rng in a fixed order, so a seed gives bit-identical runs.

#include <cstdint>
#include <random>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// Deterministic normal deviates (Box-Muller on mt19937_64: portable, unlike std::normal_distribution).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : gen_(seed) {}
  double uniform();  ///< in (0, 1)
  double normal();   ///< N(0, 1)

 private:
  std::mt19937_64 gen_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

class SampledBank {
 public:
  /// Allocates for n_values value signals and n_rates rate signals; dt is the integrator step.
  void configure(const SamplingSpec& spec, int n_values, int n_rates, double dt);
  /// Pushes the exact signals of step `step` (values then rates, n_values + n_rates doubles) and updates
  /// the held outputs at sample instants. A repeated step replaces its entry. No allocation.
  void update(std::int64_t step, const double* exact, Rng& rng);
  /// Held outputs (values then rates).
  [[nodiscard]] const std::vector<double>& held() const { return held_; }
  /// True when the bank passes the signals through unchanged (rate 0, no delay, noise or quantisation).
  [[nodiscard]] bool ideal() const;
  [[nodiscard]] int period_steps() const { return period_steps_; }

 private:
  SamplingSpec spec_;
  int n_values_ = 0, n_total_ = 0, period_steps_ = 1, delay_steps_ = 0;
  std::vector<double> ring_;  // (delay_steps + 1) x n_total
  std::vector<double> held_;
  std::int64_t pushed_ = 0;
  std::int64_t last_step_ = -1;
};

}  // namespace tentacle
