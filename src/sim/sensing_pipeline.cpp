// The sensing stage of the step pipeline: exact readings through each sensor's functional, then its
// sampling model (sensing/sampler.hpp); the thick-film sensors of the chain read their own bridge + ADC.
#include <algorithm>

#include "pipeline.hpp"

namespace tentacle {

const Eigen::VectorXd& sample_angles(const Model& m, const Data& d, int ch) {
  return m.is_chain ? d.chain_w[ch] : d.plant.w[ch];
}
const Eigen::VectorXd& sample_rates(const Model& m, const Data& d, int ch) {
  return m.is_chain ? d.chain_v[ch] : d.plant.v[ch];
}

Channels applied_torque(const Model& m, const Data& d) {
  return m.is_chain ? Channels{d.chain.applied_torque[0], d.chain.applied_torque[1]} : d.plant.tau;
}

namespace internal {

void refresh_chain_samples(const Model& m, Data& d) {
  for (int i = 0; i < m.chain.n_links; ++i) {
    const VertebraSample& v = d.chain.vertebrae[static_cast<std::size_t>(i)];
    d.chain_w[0](i) = v.theta;
    d.chain_v[0](i) = v.theta_dot;
    d.chain_w[1](i) = v.q;
    d.chain_v[1](i) = v.q_dot;
  }
}

void sense(const Model& m, Data& d) {
  const PhaseModel& ph = m.phases[d.phase];
  const int nc = m.plant.n_channels;
  // angle network: y_i = W_i . samples and its rate
  std::size_t k = 0;
  for (int ch = 0; ch < nc; ++ch)
    for (int i = 0; i < m.n_sensors; ++i) d.buffer[k++] = d.exact.y[ch](i) = ph.network_rows[i].dot(sample_angles(m, d, ch));
  for (int ch = 0; ch < nc; ++ch)
    for (int i = 0; i < m.n_sensors; ++i)
      d.buffer[k++] = d.exact.y_rate[ch](i) = ph.network_rows[i].dot(sample_rates(m, d, ch));
  if (m.n_sensors > 0) {
    d.network_bank.update(d.step, d.buffer.data(), d.rng);
    const auto& held = d.network_bank.held();
    k = 0;
    for (int ch = 0; ch < nc; ++ch)
      for (int i = 0; i < m.n_sensors; ++i) d.readings.y[ch](i) = held[k++];
    for (int ch = 0; ch < nc; ++ch)
      for (int i = 0; i < m.n_sensors; ++i) d.readings.y_rate[ch](i) = held[k++];
  }
  // tip curvature sensor
  if (m.has_tip) {
    for (int ch = 0; ch < nc; ++ch) {
      d.buffer[ch] = d.exact.kappa_m[ch] = m.tip_row.dot(sample_angles(m, d, ch));
      d.buffer[nc + ch] = d.exact.kappa_m_rate[ch] = m.tip_row.dot(sample_rates(m, d, ch));
    }
    d.tip_bank.update(d.step, d.buffer.data(), d.rng);
    const auto& held = d.tip_bank.held();
    for (int ch = 0; ch < nc; ++ch) {
      d.readings.kappa_m[ch] = held[ch];
      d.readings.kappa_m_rate[ch] = held[nc + ch];
    }
  }
  // thick-film sensors: the calibrated ADC reading; the rate is a filtered difference of delivered readings
  if (m.n_films > 0) {
    for (int f = 0; f < m.n_films; ++f) {
      d.buffer[f] = d.chain.films[static_cast<std::size_t>(f)].measured;
      d.exact.film_kappa[f] = d.chain.films[static_cast<std::size_t>(f)].curvature;
    }
    d.film_bank.update(d.step, d.buffer.data(), d.rng);
    const int period = d.film_bank.period_steps();
    if (d.step % period == 0 && d.step != d.film_last_step) {  // a new sample: the rate estimate (public, for rigs)
      d.film_rate.update(m.n_films, d.film_bank.held().data(), d.readings.film_kappa.data(),
                         d.readings.film_kappa_rate.data());
      d.film_last_step = d.step;
    }
  }
  d.exact.t = d.readings.t = d.t;
}

}  // namespace internal
}  // namespace tentacle
