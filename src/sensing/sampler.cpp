#include "tentacle/sensing/sampler.hpp"

#include <cmath>
#include <numbers>

namespace tentacle {

double Rng::uniform() {
  // 53 random bits, shifted off zero
  return (static_cast<double>(gen_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform())), a = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

void SampledBank::configure(const SamplingSpec& spec, int n_values, int n_rates, double dt) {
  spec_ = spec;
  n_values_ = n_values;
  n_total_ = n_values + n_rates;
  period_steps_ = spec.rate_hz > 0 ? std::max(1, static_cast<int>(std::lround(1.0 / (spec.rate_hz * dt)))) : 1;
  delay_steps_ = static_cast<int>(std::lround(spec.delay / dt));
  ring_.assign(static_cast<std::size_t>(delay_steps_ + 1) * n_total_, 0.0);
  held_.assign(n_total_, 0.0);
  pushed_ = 0;
  last_step_ = -1;
}

bool SampledBank::ideal() const {
  return period_steps_ == 1 && delay_steps_ == 0 && spec_.noise_std == 0 && spec_.rate_noise_std == 0 &&
         spec_.quantization == 0;
}

void SampledBank::update(std::int64_t step, const double* exact, Rng& rng) {
  const int depth = delay_steps_ + 1;
  // a second update at the same step (a phase change re-reads the sensors) replaces the latest entry
  if (step == last_step_ && pushed_ > 0) --pushed_;
  last_step_ = step;
  // the delay line: before it fills, the oldest entry is the first sample
  const int slot = static_cast<int>(pushed_ % depth);
  for (int j = 0; j < n_total_; ++j) ring_[slot * n_total_ + j] = exact[j];
  if (pushed_ == 0)
    for (int k = 1; k < depth; ++k)
      for (int j = 0; j < n_total_; ++j) ring_[k * n_total_ + j] = exact[j];
  ++pushed_;
  if (step % period_steps_ != 0) return;
  const int old = static_cast<int>((pushed_ - 1 + depth - delay_steps_) % depth);  // delay_steps ago
  for (int j = 0; j < n_total_; ++j) {
    double x = ring_[old * n_total_ + j];
    const double sd = j < n_values_ ? spec_.noise_std : spec_.rate_noise_std;
    if (sd > 0) x += sd * rng.normal();
    if (j < n_values_ && spec_.quantization > 0) x = spec_.quantization * std::round(x / spec_.quantization);
    held_[j] = x;
  }
}

}  // namespace tentacle
