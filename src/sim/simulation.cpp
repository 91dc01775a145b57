#include "tentacle/sim/simulation.hpp"

#include "pipeline.hpp"
#include "tentacle/plant/chain/chain_from_spec.hpp"
#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/plant/loads.hpp"

#include <cmath>
#include <set>

#include "tentacle/control/check_gains.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {

SparseRow make_sparse_row(const Eigen::VectorXd& dense) {
  SparseRow r;
  int lo = -1, hi = -1;
  for (int i = 0; i < dense.size(); ++i)
    if (dense(i) != 0.0) {
      if (lo < 0) lo = i;
      hi = i;
    }
  if (lo < 0) return r;
  r.begin = lo;
  r.values = dense.segment(lo, hi - lo + 1);
  return r;
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kRunning: return "running";
    case RunStatus::kFinished: return "ok";
    case RunStatus::kNonFinite: return "non_finite";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kDesignFailed: return "design_failed";
    case RunStatus::kSolverFailed: return "solver_failed";
  }
  return "unknown";
}

Model compile(const ScenarioSpec& spec) {
  if (Diagnostics diags = validate(spec); !diags.ok()) throw InputError(diags);
  Model m;
  m.spec = spec;
  // one plant layout per distinct lock pattern
  std::vector<std::vector<int>> patterns;
  std::vector<int> layout_of;
  for (const auto& ph : spec.phases) {
    std::vector<int> locked = ph.locked;
    std::sort(locked.begin(), locked.end());
    auto it = std::find(patterns.begin(), patterns.end(), locked);
    if (it == patterns.end()) {
      patterns.push_back(locked);
      layout_of.push_back(static_cast<int>(patterns.size()) - 1);
    } else {
      layout_of.push_back(static_cast<int>(it - patterns.begin()));
    }
  }
  m.plant = compile_distributed(spec.plant, spec.integrator, patterns);
  m.is_chain = spec.plant.kind == PlantKind::kChain;
  if (!m.is_chain) set_distributed_loads(m.plant, resolve_loads(spec.loads, spec.plant.length));  // loads, base pose
  if (m.is_chain) {
    m.chain = compile_chain(chain_spec(spec.plant), chain_geometry(spec.plant, spec.loads));
    m.n_films = m.chain.n_segments;
    m.basis.kind = BackboneBasis::Kind::kSpans;
    m.basis.start = Eigen::Map<const Eigen::VectorXd>(m.chain.s_start.data(), m.chain.n_links);
    m.basis.end = Eigen::Map<const Eigen::VectorXd>(m.chain.s_end.data(), m.chain.n_links);
  } else {
    m.basis.kind = BackboneBasis::Kind::kNodes;
    m.basis.s = m.plant.s;
  }
  const double l = spec.plant.length, dt = spec.integrator.dt;
  m.has_network = spec.sensors.angle_network.enabled;
  m.has_tip = spec.sensors.tip_curvature.enabled;
  m.n_sensors = m.has_network ? static_cast<int>(spec.sensors.angle_network.positions.size()) : 0;
  if (m.has_tip) {
    const double Ls = spec.sensors.tip_curvature.length > 0 ? spec.sensors.tip_curvature.length
                                                            : l / spec.plant.vertebrae;  // one vertebra
    m.tip = compile_tip_curvature(Ls, m.basis, l);
    m.tip_row = make_sparse_row(m.tip.P);
  }
  // phases: step ranges, sensing domains, schedules
  std::int64_t first = 0;
  double t = 0.0;
  for (std::size_t k = 0; k < spec.phases.size(); ++k) {
    PhaseModel p;
    p.spec = spec.phases[k];
    p.layout = layout_of[k];
    p.first_step = first;
    p.n_steps = std::llround(p.spec.duration / dt);
    p.t_start = t;
    p.t_end = t + static_cast<double>(p.n_steps) * dt;
    const PlantLayout& lay = m.plant.layouts[p.layout];
    const double s_active = lay.all_locked ? l : (lay.neumann_left ? 0.0 : m.plant.s(lay.first_free - 1));
    p.sensing_begin = p.spec.controller.network == NetworkDomain::kWhole ? 0.0 : s_active;
    if (m.has_network) {
      p.network = compile_angle_network(spec.sensors.angle_network, m.basis, p.sensing_begin, l);
      if (m.is_chain) {
        BackboneBasis nodes;
        nodes.s = m.plant.s;
        p.design_network = compile_angle_network(spec.sensors.angle_network, nodes, p.sensing_begin, l);
      } else {
        p.design_network = p.network;
      }
      for (const auto& W : p.network.W) p.network_rows.push_back(make_sparse_row(W));
    }
    p.schedule = TorqueSchedule(p.spec.torque);
    if (p.spec.controller.kind != ControllerKind::kNone && p.spec.controller.timing == ControlTiming::kSampled)
      p.control_period_steps = std::max(1, static_cast<int>(std::lround(1.0 / (p.spec.controller.rate_hz * dt))));
    first += p.n_steps;
    t = p.t_end;
    m.phases.push_back(std::move(p));
  }
  m.total_steps = first;
  m.t_end = t;
  // the Lyapunov alpha of each phase and channel, from the gain certificates
  for (const CertificateTarget& tgt : certificate_targets(spec)) {
    const CertificateVariant corr = tgt.controller == ControllerKind::kTheorem1 ? CertificateVariant::kTheorem1Corrected
                                                                                : CertificateVariant::kTheorem2Corrected;
    const CertificateVariant prin = tgt.controller == ControllerKind::kTheorem1 ? CertificateVariant::kTheorem1Printed
                                                                                : CertificateVariant::kTheorem2Printed;
    const CertificateReport rc = certify(corr, tgt.inputs);
    double alpha = rc.holds() ? rc.scan.at.alpha : 0.0;
    if (!rc.holds() && tgt.controller == ControllerKind::kTheorem1) {
      const CertificateReport rp = certify(prin, tgt.inputs);
      if (rp.holds()) alpha = rp.scan.at.alpha;
    }
    if (tgt.phase_index < m.phases.size()) m.phases[tgt.phase_index].lyapunov_alpha[tgt.channel] = alpha;
  }
  return m;
}

namespace {

// the continuous law tau = offset + sum dy_i y_i + ... composed with the sensor functionals: a . w + b . v
void compose_feedback(const Model& m, Data& d, const PhaseModel& ph) {
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    d.fb_a[ch].setZero();
    d.fb_b[ch].setZero();
    for (int i = 0; i < m.n_sensors && d.law.dy[ch].size() > 0; ++i) {
      d.fb_a[ch] += d.law.dy[ch](i) * ph.network.W[i];
      d.fb_b[ch] += d.law.dy_rate[ch](i) * ph.network.W[i];
    }
    if (m.has_tip) {
      d.fb_a[ch] += d.law.dkappa[ch] * m.tip.P;
      d.fb_b[ch] += d.law.dkappa_rate[ch] * m.tip.P;
    }
  }
  std::array<const Eigen::VectorXd*, 2> a{&d.fb_a[0], m.plant.n_channels > 1 ? &d.fb_a[1] : nullptr};
  std::array<const Eigen::VectorXd*, 2> b{&d.fb_b[0], m.plant.n_channels > 1 ? &d.fb_b[1] : nullptr};
  set_feedback(m.plant, d.plant, a, b);
}

RunStatus fail(Data& d, RunStatus s, std::string msg) {
  d.status = s;
  d.message = std::move(msg);
  d.t_fail = d.t;
  return s;
}

std::string diverged_message(const Model& m, double t) {
  return "an angle exceeded integrator.max_angle = " + format_number(m.plant.max_angle) + " rad at t = " +
         format_number(t) + " s";
}

// The state as the design model's nodes see it: the distributed plant's own angles, or the chain's
// vertebra angles sampled at the nodes (the vertebra holding each node; the proximal one at a joint).
std::array<Eigen::VectorXd, 2> design_state(const Model& m, const Data& d) {
  if (!m.is_chain) return d.plant.w;
  std::array<Eigen::VectorXd, 2> w = d.plant.w;
  for (int ch = 0; ch < m.plant.n_channels; ++ch)
    for (int i = 0; i < m.plant.n_nodes; ++i) w[ch](i) = point_weights(m.basis, m.plant.s(i)).dot(d.chain_w[ch]);
  return w;
}

// The Theorem 2 sensor as a functional of the design model's nodes: the tip sensor (L_s chord at the tip), or the
// thick film of segment k, (theta(upper vertebra) - theta(lower vertebra)) / L_s with the vertebra angles read at
// their centres.
Eigen::VectorXd design_reading(const Model& m, const ControllerSpec& c) {
  BackboneBasis nodes;
  nodes.s = m.plant.s;
  const double l = m.spec.plant.length;
  if (c.film_segment == 0 || !m.is_chain) {
    const double Ls = m.spec.sensors.tip_curvature.length > 0 ? m.spec.sensors.tip_curvature.length
                                                              : l / m.spec.plant.vertebrae;
    return compile_tip_curvature(Ls, nodes, l).P;
  }
  const int k = c.film_segment - 1;
  const auto centre = [&](int i) { return 0.5 * (m.chain.s_start[i] + m.chain.s_end[i]); };
  return (point_weights(nodes, centre(m.chain.film_upper[k])) - point_weights(nodes, centre(m.chain.film_lower[k]))) /
         m.chain.film_length;
}

// switches layout and pressures, designs the controller, declares a continuous law
void begin_phase(const Model& m, Data& d, int p) {
  d.phase = p;
  const PhaseModel& ph = m.phases[p];
  set_layout(m.plant, d.plant, ph.layout);
  if (m.is_chain) d.chain_input.pressure = phase_pressures(m.spec.plant, ph.spec);
  d.controller.reset();
  d.continuous = false;
  PhaseDesign design;
  const ControllerSpec& c = ph.spec.controller;
  design.kind = c.kind;
  const std::array<Eigen::VectorXd, 2> w_now = design_state(m, d);
  if (c.kind == ControllerKind::kTheorem1) {
    design.t1 = design_theorem1(m.plant, ph.layout, ph.design_network, c, w_now);
    if (!design.t1.ok) {
      d.designs.push_back(design);
      fail(d, RunStatus::kDesignFailed, "phase '" + ph.spec.name + "': " + design.t1.message);
      return;
    }
    d.controller = std::make_unique<Theorem1Controller>(design.t1.gains);
  } else if (c.kind == ControllerKind::kTheorem2) {
    const Eigen::VectorXd reading = design_reading(m, c);
    design.t2 = design_theorem2(m.plant, ph.layout, c, w_now, &reading);
    if (!design.t2.ok) {
      d.designs.push_back(design);
      fail(d, RunStatus::kDesignFailed, "phase '" + ph.spec.name + "': " + design.t2.message);
      return;
    }
    d.controller = std::make_unique<Theorem2Controller>(design.t2.gains);
  }
  design.alpha = ph.lyapunov_alpha;
  d.designs.push_back(std::move(design));
  if (d.controller && c.timing == ControlTiming::kContinuous) {
    d.controller->linear_law(d.law);
    d.continuous = true;
    compose_feedback(m, d, ph);
  }
}

void apply_limits(const ControllerSpec& c, double period, Data& d) {
  for (int ch = 0; ch < 2; ++ch) {
    double tau = d.tau_cmd[ch];
    if (c.torque_rate_limit > 0) {
      const double dmax = c.torque_rate_limit * period;
      tau = std::clamp(tau, d.tau_prev[ch] - dmax, d.tau_prev[ch] + dmax);
    }
    if (c.torque_limit > 0) tau = std::clamp(tau, -c.torque_limit, c.torque_limit);
    d.tau_cmd[ch] = tau;
    d.tau_prev[ch] = tau;
  }
}

// the torque that the first step applies, for the t = 0 record
Channels initial_torque(const Model& m, Data& d) {
  Channels tau{0.0, 0.0};
  const PhaseModel& ph = m.phases[d.phase];
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    if (!d.controller) {
      tau[ch] = ph.schedule.eval(ch, 0.0);
    } else if (d.continuous) {
      tau[ch] = d.law.offset[ch] + d.fb_a[ch].dot(d.plant.w[ch]) + d.fb_b[ch].dot(d.plant.v[ch]);
    }
  }
  if (d.controller && !d.continuous) {
    Channels cmd{0.0, 0.0};
    d.controller->compute(d.readings, cmd);
    tau = cmd;
  }
  return tau;
}

// one chain step under the held command; the chain's own status mapped to the run's
RunStatus step_chain(const Model& m, Data& d, const Channels& tau) {
  d.chain_input.torque = {tau[0], tau[1]};
  const ChainStatus cs = chain_step(m.chain, d.chain, m.spec.integrator.dt, d.chain_input);
  internal::refresh_chain_samples(m, d);
  const double t = static_cast<double>(d.step + 1) * m.spec.integrator.dt;
  d.t = t;  // a failure is reported at the end of the step that failed, as on the distributed plant
  if (cs == ChainStatus::kNotConverged)
    return fail(d, RunStatus::kSolverFailed,
                "the chain's implicit step did not converge even at the smallest substep at t = " + format_number(t) + " s");
  if (cs == ChainStatus::kNonFinite)
    return fail(d, RunStatus::kNonFinite, "non-finite chain state or input at t = " + format_number(t) + " s");
  const double wmax = std::max(d.chain_w[0].cwiseAbs().maxCoeff(), d.chain_w[1].cwiseAbs().maxCoeff());
  if (!std::isfinite(wmax)) return fail(d, RunStatus::kNonFinite, "non-finite vertebra angle at t = " + format_number(t) + " s");
  if (wmax > m.plant.max_angle)
    return fail(d, RunStatus::kDiverged, diverged_message(m, t));
  return RunStatus::kRunning;
}

}  // namespace

Data make_data(const Model& m) {
  Data d;
  d.plant = make_distributed_data(m.plant);
  d.rng = Rng(m.spec.seed);
  const int nc = m.plant.n_channels;
  for (int ch = 0; ch < 2; ++ch) {
    for (auto* r : {&d.exact, &d.readings}) {
      r->y[ch] = Eigen::VectorXd::Zero(m.n_sensors);
      r->y_rate[ch] = Eigen::VectorXd::Zero(m.n_sensors);
    }
    d.fb_a[ch] = Eigen::VectorXd::Zero(m.plant.n_nodes);
    d.fb_b[ch] = Eigen::VectorXd::Zero(m.plant.n_nodes);
  }
  if (m.is_chain) {
    d.chain = make_chain_data(m.chain);
    d.chain_input = make_chain_input(m.chain);
    for (int ch = 0; ch < 2; ++ch) {
      d.chain_w[ch] = Eigen::VectorXd::Zero(m.chain.n_links);
      d.chain_v[ch] = Eigen::VectorXd::Zero(m.chain.n_links);
    }
    internal::refresh_chain_samples(m, d);
    for (auto* r : {&d.exact, &d.readings}) {
      r->film_kappa.assign(m.n_films, 0.0);
      r->film_kappa_rate.assign(m.n_films, 0.0);
    }
  }
  const double dt = m.spec.integrator.dt;
  d.network_bank.configure(m.spec.sensors.angle_network.sampling, nc * m.n_sensors, nc * m.n_sensors, dt);
  d.tip_bank.configure(m.spec.sensors.tip_curvature.sampling, nc, nc, dt);
  d.film_bank.configure(m.spec.sensors.film.sampling, m.n_films, 0, dt);
  d.buffer.assign(std::max({2 * nc * m.n_sensors, 2 * nc, m.n_films}), 0.0);
  begin_phase(m, d, 0);
  if (m.is_chain) {  // the rig starts with the first phase's pressures established (a segment locked at rest)
    d.chain.pressure = d.chain_input.pressure;
    for (double& p : d.chain.pressure) p = std::clamp(p, 0.0, m.spec.plant.chain.pneumatic.max_pressure);
  }
  if (d.status == RunStatus::kRunning) {
    internal::sense(m, d);
    d.plant.tau = initial_torque(m, d);
  }
  return d;
}

RunStatus step(const Model& m, Data& d) {
  if (d.status != RunStatus::kRunning) return d.status;
  // 1. phase bookkeeping
  while (d.step >= m.phases[d.phase].first_step + m.phases[d.phase].n_steps) {
    if (d.phase + 1 >= static_cast<int>(m.phases.size())) {
      d.status = RunStatus::kFinished;
      return d.status;
    }
    begin_phase(m, d, d.phase + 1);
    if (d.status != RunStatus::kRunning) return d.status;
    internal::sense(m, d);  // the new phase's sensing domain
  }
  const PhaseModel& ph = m.phases[d.phase];
  const double dt = m.spec.integrator.dt;
  // 2. control, on the readings of the current state (taken at the end of the previous step)
  BoundaryTorque u;
  if (!d.controller) {
    u.schedule = &ph.schedule;
    u.schedule_t0 = ph.t_start;
  } else if (d.continuous) {
    u.offset = d.law.offset;
    u.a = d.plant.fb_a;
    u.b = d.plant.fb_b;
  } else {
    if ((d.step - ph.first_step) % ph.control_period_steps == 0) {
      d.controller->compute(d.readings, d.tau_cmd);
      apply_limits(ph.spec.controller, ph.control_period_steps * dt, d);
    }
    u.offset = d.tau_cmd;
  }
  // 3. integrate the plant, 4. sense the new state
  if (m.is_chain) {
    Channels tau = u.offset;
    if (u.schedule != nullptr)
      for (int ch = 0; ch < 2; ++ch) tau[ch] = ph.schedule.eval(ch, d.t - ph.t_start);  // held over the step
    d.plant.tau = tau;  // the command
    const RunStatus rs = step_chain(m, d, tau);
    ++d.step;
    d.t = static_cast<double>(d.step) * dt;
    if (rs != RunStatus::kRunning) return d.status;
    internal::sense(m, d);
  } else {
    const PlantStatus ps = step_distributed(m.plant, d.plant, u);
    ++d.step;
    d.t = d.plant.t = static_cast<double>(d.step) * dt;  // no drift from repeated additions
    if (ps == PlantStatus::kNonFinite) {
      return fail(d, RunStatus::kNonFinite, "non-finite state or torque at t = " + format_number(d.t) + " s");
    }
    if (ps == PlantStatus::kDiverged) {
      return fail(d, RunStatus::kDiverged, diverged_message(m, d.t));
    }
    internal::sense(m, d);
  }
  if (d.step >= m.total_steps) d.status = RunStatus::kFinished;
  return d.status;
}

}  // namespace tentacle
