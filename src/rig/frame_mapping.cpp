#include "tentacle/rig/frame_mapping.hpp"

#include <cmath>
#include <numbers>

#include "tentacle/plant/chain/thick_film.hpp"

namespace tentacle::rig {

RigLayout rig_layout(const Model& m) {
  RigLayout l;
  l.n_channels = m.plant.n_channels;
  l.n_sensors = m.n_sensors;
  l.n_films = m.n_films;
  l.n_segments = m.is_chain ? m.chain.n_segments : 0;
  l.n_links = m.is_chain ? m.chain.n_links : m.plant.n_nodes;
  l.has_tip = m.has_tip;
  return l;
}

std::int32_t film_counts_of(const ChainThickFilmSpec& film, double kappa) noexcept {
  return static_cast<std::int32_t>(film_adc_counts(film, film_bridge_voltage(film, film_resistance(film, kappa))));
}

void sense_frame(const Model& m, const Data& d, SensorFrame& f) noexcept {
  const int nc = m.plant.n_channels, ns = m.n_sensors;
  for (int ch = 0; ch < nc; ++ch) {
    const Eigen::VectorXd& a = sample_angles(m, d, ch);
    for (Eigen::Index i = 0; i < a.size(); ++i) f.angles[static_cast<std::size_t>(ch * a.size() + i)] = a(i);
    for (int i = 0; i < ns; ++i) {
      f.y[static_cast<std::size_t>(ch * ns + i)] = d.readings.y[ch](i);
      f.y_rate[static_cast<std::size_t>(ch * ns + i)] = d.readings.y_rate[ch](i);
    }
    f.kappa_m[ch] = m.has_tip ? d.readings.kappa_m[ch] : 0.0;
    f.kappa_m_rate[ch] = m.has_tip ? d.readings.kappa_m_rate[ch] : 0.0;
  }
  for (int ch = nc; ch < 2; ++ch) f.kappa_m[ch] = f.kappa_m_rate[ch] = 0.0;
  f.motor_position = {0.0, 0.0};
  f.motor_current = {0.0, 0.0};
  if (m.is_chain) {
    const ChainSpec& cs = m.chain.spec;
    for (int k = 0; k < m.n_films; ++k)
      f.film_counts[static_cast<std::size_t>(k)] = film_counts_of(cs.film, d.readings.film_kappa[static_cast<std::size_t>(k)]);
    for (std::size_t k = 0; k < f.pressure.size(); ++k) f.pressure[k] = d.chain.pressure[k];
    if (cs.actuator != ChainActuator::kTipCouple) {
      const auto last = static_cast<Eigen::Index>(m.chain.n_links - 1);
      for (int ch = 0; ch < nc; ++ch)
        f.motor_position[ch] =
            cs.tendon.cable_radius * (d.chain_w[ch](last) - std::numbers::pi / 2) / cs.motor.pulley_radius;
    }
    if (cs.actuator == ChainActuator::kTendonMotor) f.motor_current = d.chain.current;
  }
}

FrameReader::FrameReader(const Model& m) : m_(&m), layout_(rig_layout(m)) {
  for (int ch = 0; ch < 2; ++ch) {
    r_.y[ch] = Eigen::VectorXd::Zero(m.n_sensors);
    r_.y_rate[ch] = Eigen::VectorXd::Zero(m.n_sensors);
    angles_[ch] = Eigen::VectorXd::Zero(layout_.n_links);
  }
  r_.film_kappa.assign(static_cast<std::size_t>(m.n_films), 0.0);
  r_.film_kappa_rate.assign(static_cast<std::size_t>(m.n_films), 0.0);
  film_now_.assign(static_cast<std::size_t>(m.n_films), 0.0);
  // the film's sample period and rate filter, as the simulation configures them (sim/simulation.cpp make_data)
  const double dt = m.spec.integrator.dt;
  const SamplingSpec& fs = m.spec.sensors.film.sampling;
  film_period_steps_ = fs.rate_hz > 0 ? std::max(1, static_cast<int>(std::lround(1.0 / (fs.rate_hz * dt)))) : 1;
  rate_.configure(film_period_steps_ * dt, m.spec.sensors.film.rate_filter);
}

const Readings& FrameReader::read(const SensorFrame& f, double t, std::int64_t step) noexcept {
  const Model& m = *m_;
  const int nc = layout_.n_channels, ns = layout_.n_sensors, nl = layout_.n_links;
  for (int ch = 0; ch < nc; ++ch) {
    for (int i = 0; i < nl; ++i) angles_[ch](i) = f.angles[static_cast<std::size_t>(ch * nl + i)];
    for (int i = 0; i < ns; ++i) {
      r_.y[ch](i) = f.y[static_cast<std::size_t>(ch * ns + i)];
      r_.y_rate[ch](i) = f.y_rate[static_cast<std::size_t>(ch * ns + i)];
    }
    r_.kappa_m[ch] = f.kappa_m[ch];
    r_.kappa_m_rate[ch] = f.kappa_m_rate[ch];
  }
  if (layout_.n_films > 0) {
    const ChainThickFilmSpec& film = m.chain.spec.film;
    for (std::size_t k = 0; k < film_now_.size(); ++k) film_now_[k] = film_curvature_from_counts(film, f.film_counts[k]);
    if (step % film_period_steps_ == 0 && step != film_last_step_) {
      // one film period since the last sample (the simulation's update, bit for bit), or a gap: frames were lost
      const std::int64_t gap = film_last_step_ < 0 ? film_period_steps_ : step - film_last_step_;
      if (gap == film_period_steps_)
        rate_.update(layout_.n_films, film_now_.data(), r_.film_kappa.data(), r_.film_kappa_rate.data());
      else
        rate_.update(layout_.n_films, film_now_.data(), r_.film_kappa.data(), r_.film_kappa_rate.data(),
                     static_cast<double>(gap) * m.spec.integrator.dt);
      film_last_step_ = step;
    }
  }
  r_.t = t;
  return r_;
}

}  // namespace tentacle::rig
