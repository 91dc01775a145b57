#include "tentacle/sim/simulation.hpp"

#include "pipeline.hpp"
#include "tentacle/plant/chain/chain_from_spec.hpp"
#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/plant/loads.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>

#include "tentacle/control/check_gains.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sensing/sensing_domain.hpp"

namespace tentacle {

// The state as the design model's nodes see it: the distributed plant's own angles, or the chain's
// vertebra angles sampled at the nodes (the vertebra holding each node; the proximal one at a joint).
std::array<Eigen::VectorXd, 2> design_state(const Model& m, const std::array<Eigen::VectorXd, 2>& samples) {
  if (!m.is_chain) return samples;
  std::array<Eigen::VectorXd, 2> w = initial_shape(m.plant);  // a planar arm's unused channel: the design model's
  for (int ch = 0; ch < m.plant.n_channels; ++ch)
    for (int i = 0; i < m.plant.n_nodes; ++i) w[ch](i) = point_weights(m.basis, m.plant.s(i)).dot(samples[ch]);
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

bool design_phase(const Model& m, int p, const std::array<Eigen::VectorXd, 2>& samples, PhaseController& pc) {
  const PhaseModel& ph = m.phases[static_cast<std::size_t>(p)];
  const ControllerSpec& c = ph.spec.controller;
  if (c.kind == ControllerKind::kExternal)
    throw std::invalid_argument("design_phase: expected a designed kind (theorem1, theorem2 or none), got external "
                                "for phase " + std::to_string(p) + " ('" + ph.spec.name + "')");
  const double period = ph.control_period_steps * m.spec.integrator.dt;
  if (c.kind == ControllerKind::kNone)  // open loop: nothing to design (and no allocation)
    return pc.design(c, m.plant, ph.layout, ph.design_network, samples, nullptr, period);
  const std::array<Eigen::VectorXd, 2> w_now = design_state(m, samples);
  Eigen::VectorXd reading;
  if (c.kind == ControllerKind::kTheorem2) reading = design_reading(m, c);
  return pc.design(c, m.plant, ph.layout, ph.design_network, w_now,
                   c.kind == ControllerKind::kTheorem2 ? &reading : nullptr, period);
}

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
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kControllerFailed: return "controller_failed";
  }
  return "unknown";
}

Model compile(const ScenarioSpec& spec) {
  ValidateOptions vopts;
  vopts.external_controllers = true;  // the C++ caller supplies them to make_data
  if (Diagnostics diags = validate(spec, vopts); !diags.ok()) throw InputError(diags);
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
    m.chain = compile_chain(chain_spec(spec.plant), chain_geometry(spec.plant, spec.loads, &spec.world));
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
    // the free interval [s_a, s_b]: readings, chi and G at s_b where the tip couple acts (sensing_domain.hpp)
    const SensingDomain dom = sensing_domain(spec.plant, p.spec.locked, p.spec.controller.network);
    p.sensing_begin = dom.begin;
    if (m.has_network) {
      p.network = compile_angle_network(spec.sensors.angle_network, m.basis, dom.begin, dom.end);
      if (m.is_chain) {
        BackboneBasis nodes;
        nodes.s = m.plant.s;
        p.design_network = compile_angle_network(spec.sensors.angle_network, nodes, dom.begin, dom.end);
      } else {
        p.design_network = p.network;
      }
      for (const auto& W : p.network.W) p.network_rows.push_back(make_sparse_row(W));
    }
    p.schedule = TorqueSchedule(p.spec.torque);
    if (m.is_chain) p.pressures = phase_pressures(spec.plant, p.spec);
    if (p.spec.controller.kind != ControllerKind::kNone &&
        (p.spec.controller.timing == ControlTiming::kSampled || p.spec.controller.kind == ControllerKind::kExternal))
      p.control_period_steps = std::max(1, static_cast<int>(std::lround(1.0 / (p.spec.controller.rate_hz * dt))));
    first += p.n_steps;
    t = p.t_end;
    m.phases.push_back(std::move(p));
  }
  m.total_steps = first;
  m.t_end = t;
  // the Lyapunov alpha of each phase and channel, from the gain certificates; each distinct certificate input
  // is scanned once (phases and channels often share one: the scan dominates compile's cost)
  struct CachedAlpha {
    ControllerKind kind;
    CertificateChannel in;
    double alpha;
  };
  std::vector<CachedAlpha> cache;
  const auto same = [](const CertificateChannel& a, const CertificateChannel& b) {
    return a.I_rho == b.I_rho && a.EI == b.EI && a.b == b.b && a.c == b.c && a.sigma_c == b.sigma_c &&
           a.Lambda == b.Lambda && a.l == b.l && a.k1 == b.k1 && a.k2 == b.k2 && a.M == b.M;
  };
  for (const CertificateTarget& tgt : certificate_targets(spec)) {
    const auto hit = std::find_if(cache.begin(), cache.end(), [&](const CachedAlpha& e) {
      return e.kind == tgt.controller && same(e.in, tgt.inputs);
    });
    if (hit != cache.end()) {
      if (tgt.phase_index < m.phases.size()) m.phases[tgt.phase_index].lyapunov_alpha[tgt.channel] = hit->alpha;
      continue;
    }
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
    cache.push_back({tgt.controller, tgt.inputs, alpha});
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

// max |eigenvalue| of J. First an Arnoldi factorisation (m = 64 steps, reorthogonalised, fixed start vector):
// O(n^2 m). If its outermost Ritz value lies outside the unit circle and has converged (residual below 1e-9 of
// it), it is returned: an unstable loop's isolated eigenvalue converges at once. Otherwise (a stable loop: many
// eigenvalues cluster just inside |z| = 1 and Ritz values there do not settle in 64 steps) the full real Schur
// form decides, O(10 n^3).
double outer_eigenvalue_modulus(const Eigen::MatrixXd& J) {
  const auto n = J.rows();
  const auto full = [&J] {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(J, false);
    return es.info() == Eigen::Success ? es.eigenvalues().cwiseAbs().maxCoeff()
                                       : std::numeric_limits<double>::quiet_NaN();
  };
  const Eigen::Index m = 64;
  if (n <= 2 * m) return full();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, m + 1), H = Eigen::MatrixXd::Zero(m + 1, m);
  for (Eigen::Index i = 0; i < n; ++i) Q(i, 0) = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i));
  Q.col(0).normalize();
  Eigen::VectorXd w(n);
  for (Eigen::Index j = 0; j < m; ++j) {
    w.noalias() = J * Q.col(j);
    for (int pass = 0; pass < 2; ++pass) {  // Gram-Schmidt twice
      const Eigen::VectorXd hcol = Q.leftCols(j + 1).transpose() * w;
      w.noalias() -= Q.leftCols(j + 1) * hcol;
      H.col(j).head(j + 1) += hcol;
    }
    H(j + 1, j) = w.norm();
    if (!(H(j + 1, j) > 0.0)) return full();
    Q.col(j + 1) = w / H(j + 1, j);
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(m, m), true);
  if (es.info() != Eigen::Success) return full();
  Eigen::Index best = 0;
  es.eigenvalues().cwiseAbs().maxCoeff(&best);
  const double theta = std::abs(es.eigenvalues()(best));
  const Eigen::VectorXcd y = es.eigenvectors().col(best);
  const double residual = H(m, m - 1) * std::abs(y(m - 1)) / y.norm();  // ||J x - theta x|| for the Ritz vector
  if (theta > 1.0 && residual < 1e-9 * theta) return theta;
  return full();
}

// The sampled loop's ZOH map on the design model (PhaseDesign::zoh_spectral_radius): forward differences of one
// control period of the real plant step (a copy of the design plant's data), the law reading the design model's
// sensors exactly at the period's start.
double zoh_spectral_radius(const Model& m, const PhaseModel& ph, Controller& law, const std::array<Eigen::VectorXd, 2>& w0,
                           const std::array<Eigen::VectorXd, 2>& v0, const Eigen::VectorXd* reading) {
  const PlantLayout& lay = m.plant.layouts[ph.layout];
  if (lay.all_locked) return std::numeric_limits<double>::quiet_NaN();
  const int nc = m.plant.n_channels, nf = lay.n_free(), f = lay.first_free;
  const int n = 2 * nc * nf;
  const ControllerSpec& c = ph.spec.controller;
  DistributedData pd = make_distributed_data(m.plant);
  set_layout(m.plant, pd, ph.layout);
  Readings r;
  const int ns = m.n_sensors;
  for (int ch = 0; ch < 2; ++ch) {
    r.y[ch] = Eigen::VectorXd::Zero(ns);
    r.y_rate[ch] = Eigen::VectorXd::Zero(ns);
  }
  r.film_kappa.assign(static_cast<std::size_t>(m.n_films), 0.0);
  r.film_kappa_rate.assign(static_cast<std::size_t>(m.n_films), 0.0);
  const auto pack = [&](Eigen::Ref<Eigen::VectorXd> x) {
    for (int ch = 0; ch < nc; ++ch) {
      x.segment(2 * ch * nf, nf) = pd.w[ch].segment(f, nf);
      x.segment((2 * ch + 1) * nf, nf) = pd.v[ch].segment(f, nf);
    }
  };
  // x -> x after one period: sense exactly on the design model, command, hold, step
  const auto map = [&](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> out) {
    for (int ch = 0; ch < 2; ++ch) {
      pd.w[ch] = w0[ch];
      pd.v[ch] = v0[ch];
      pd.lock_ref[ch] = w0[ch];
    }
    for (int ch = 0; ch < nc; ++ch) {
      pd.w[ch].segment(f, nf) = x.segment(2 * ch * nf, nf);
      pd.v[ch].segment(f, nf) = x.segment((2 * ch + 1) * nf, nf);
      if (lay.last_free + 1 < m.plant.n_nodes)  // a rigid locked suffix follows the last free node
        for (int i = lay.last_free + 1; i < m.plant.n_nodes; ++i) {
          pd.w[ch](i) = pd.w[ch](lay.last_free) + w0[ch](i) - w0[ch](lay.last_free);
          pd.v[ch](i) = pd.v[ch](lay.last_free);
        }
      for (int i = 0; i < ns; ++i) {
        r.y[ch](i) = ph.design_network.W[i].dot(pd.w[ch]);
        r.y_rate[ch](i) = ph.design_network.W[i].dot(pd.v[ch]);
      }
      if (reading != nullptr) {
        r.kappa_m[ch] = reading->dot(pd.w[ch]);
        r.kappa_m_rate[ch] = reading->dot(pd.v[ch]);
      }
    }
    if (reading != nullptr && c.film_segment > 0) {
      const auto k = static_cast<std::size_t>(c.film_segment - 1);
      r.film_kappa[k] = r.kappa_m[0];
      r.film_kappa_rate[k] = r.kappa_m_rate[0];
    }
    BoundaryTorque u;
    law.compute(r, u.offset);
    restart_history(pd);
    for (int k = 0; k < ph.control_period_steps; ++k) step_distributed(m.plant, pd, u);
    pack(out);
  };
  Eigen::VectorXd x0(n), f0(n), xp(n), fp(n);
  for (int ch = 0; ch < 2; ++ch) {
    pd.w[ch] = w0[ch];
    pd.v[ch] = v0[ch];
  }
  pack(x0);
  map(x0, f0);
  Eigen::MatrixXd J(n, n);
  const double h = 1e-7;
  for (int j = 0; j < n; ++j) {
    xp = x0;
    xp(j) += h;
    map(xp, fp);
    J.col(j) = (fp - f0) / h;
  }
  if (!J.allFinite()) return std::numeric_limits<double>::infinity();
  const double sc = ph.control_period_steps * m.spec.integrator.dt;  // rates in rad per period: a better-scaled J
  for (int ch = 0; ch < nc; ++ch) {  // similarity D J D^-1, D = diag(1 on w, sc on v): the same eigenvalues
    J.middleRows((2 * ch + 1) * nf, nf) *= sc;
    J.middleCols((2 * ch + 1) * nf, nf) /= sc;
  }
  return outer_eigenvalue_modulus(J);
}

// switches layout and pressures, designs the controller, declares a continuous law, issues the first command
void begin_phase(const Model& m, Data& d, int p) {
  const Channels last_applied = d.plant.tau;  // the command applied before this phase (chain: the command)
  d.phase = p;
  const PhaseModel& ph = m.phases[p];
  set_layout(m.plant, d.plant, ph.layout);
  if (m.is_chain) d.chain_input.pressure.assign(ph.pressures.begin(), ph.pressures.end());  // same size: no allocation
  d.continuous = false;
  d.hold = false;
  PhaseDesign design;
  const ControllerSpec& c = ph.spec.controller;
  design.kind = c.kind;
  const double period = ph.control_period_steps * m.spec.integrator.dt;
  const std::array<Eigen::VectorXd, 2> samples{sample_angles(m, d, 0), sample_angles(m, d, 1)};
  if (c.kind == ControllerKind::kNone) {  // open loop: nothing to design
    design_phase(m, p, samples, d.control);
    d.designs.push_back(design);
    if (ph.spec.torque.kind == TorqueScheduleSpec::Kind::kHold) {
      d.hold = true;
      d.tau_cmd = last_applied;
    }
    return;
  }
  const std::array<Eigen::VectorXd, 2> w_now = design_state(m, samples);
  Eigen::VectorXd reading;
  if (c.kind == ControllerKind::kTheorem2) reading = design_reading(m, c);
  if (c.kind == ControllerKind::kExternal) {
    d.control.attach(d.external[static_cast<std::size_t>(p)], c, period);
  } else if (!design_phase(m, p, samples, d.control)) {
    design.t1 = d.control.theorem1();
    design.t2 = d.control.theorem2();
    d.designs.push_back(design);
    fail(d, RunStatus::kDesignFailed, "phase '" + ph.spec.name + "': " + d.control.message());
    return;
  }
  if (c.kind == ControllerKind::kTheorem1) design.t1 = d.control.theorem1();
  if (c.kind == ControllerKind::kTheorem2) design.t2 = d.control.theorem2();
  design.alpha = ph.lyapunov_alpha;
  Controller* law = d.control.law();
  if (law != nullptr && c.timing == ControlTiming::kContinuous && c.kind != ControllerKind::kExternal) {
    law->linear_law(d.law);
    d.continuous = true;
    compose_feedback(m, d, ph);
  }
  // the distributed plant only: on a chain run the design model is not the plant simulated, and its number does not
  // predict the chain's loop (the experiment's Theorem 2 film loop: 146 on the design model, stable on the chain)
  if (law != nullptr && !d.continuous && c.kind != ControllerKind::kExternal && !m.is_chain) {
    design.zoh_spectral_radius =
        zoh_spectral_radius(m, ph, *law, w_now, d.plant.v, c.kind == ControllerKind::kTheorem2 ? &reading : nullptr);
  }
  d.designs.push_back(std::move(design));
  if (law == nullptr && ph.spec.torque.kind == TorqueScheduleSpec::Kind::kHold) {
    d.hold = true;
    d.tau_cmd = last_applied;
  }
}

}  // namespace

bool internal::redesign_phase(const Model& m, Data& d, const ControllerSpec& c, std::string& why) {
  const PhaseModel& ph = m.phases[static_cast<std::size_t>(d.phase)];
  const std::array<Eigen::VectorXd, 2> samples{sample_angles(m, d, 0), sample_angles(m, d, 1)};
  const std::array<Eigen::VectorXd, 2> w_now = design_state(m, samples);
  Eigen::VectorXd reading;
  if (c.kind == ControllerKind::kTheorem2) reading = design_reading(m, c);
  PhaseController pc = d.control;  // limits and last command kept
  if (!pc.design(c, m.plant, ph.layout, ph.design_network, w_now,
                 c.kind == ControllerKind::kTheorem2 ? &reading : nullptr,
                 ph.control_period_steps * m.spec.integrator.dt)) {
    why = pc.message();
    return false;
  }
  d.control = std::move(pc);
  PhaseDesign& design = d.designs.back();
  if (c.kind == ControllerKind::kTheorem1) design.t1 = d.control.theorem1();
  if (c.kind == ControllerKind::kTheorem2) design.t2 = d.control.theorem2();
  if (d.continuous) {
    d.control.law()->linear_law(d.law);
    compose_feedback(m, d, ph);
  }
  return true;
}

namespace {

// a sampled command failed (sim/simulation.hpp): the run stops at the command's time, nothing applied
[[gnu::cold]] void controller_failed(Data& d, const Channels& tau, std::string_view why) {
  std::string msg = "controller '" + std::string(d.control.law()->name()) + "' failed at t = " + format_number(d.t) +
                    " s: ";
  if (!why.empty())
    msg += why;
  else
    msg += "returned a non-finite torque (" + format_number(tau[0]) + ", " + format_number(tau[1]) + ")";
  fail(d, RunStatus::kControllerFailed, std::move(msg));
}

// the sampled command of the current step, if one is due: the phase's first step and the global instants
// k % period == 0 (aligned with the sensors' instants); every command goes through the limits
void issue_command(const Model& m, Data& d) {
  const PhaseModel& ph = m.phases[d.phase];
  if (d.continuous || d.control.law() == nullptr || d.cmd_step == d.step) return;
  if (d.step % ph.control_period_steps != 0 && d.step != ph.first_step) return;
  const Channels tau = d.control.command(d.readings, d.t);
  const std::string_view why = d.control.law()->failure();
  bool finite = true;
  for (int ch = 0; ch < m.plant.n_channels; ++ch) finite = finite && std::isfinite(tau[ch]);
  if (!why.empty() || !finite) [[unlikely]] {
    controller_failed(d, tau, why);
    return;
  }
  d.tau_cmd = tau;
  d.cmd_step = d.step;
}

// a command source's command (sim/command_source.hpp), at its instants: no limits, pressures included
void source_command(const Model& m, Data& d) {
  const PhaseModel& ph = m.phases[d.phase];
  if (d.cmd_step == d.step) return;
  if (d.step % d.source_period_steps != 0 && d.step != ph.first_step) return;
  Channels tau = d.tau_cmd;
  const std::span<double> pressure(d.chain_input.pressure.data(), m.is_chain ? d.chain_input.pressure.size() : 0);
  if (!d.command_source->command(m, d, tau, pressure)) [[unlikely]] {
    fail(d, RunStatus::kInterrupted, "the command source stopped at t = " + format_number(d.t) + " s: " +
                                         std::string(d.command_source->stop_reason()));
    return;
  }
  d.tau_cmd = tau;
  d.cmd_step = d.step;
}

// the torque that the first step applies, for the t = 0 record
Channels initial_torque(const Model& m, Data& d) {
  Channels tau{0.0, 0.0};
  const PhaseModel& ph = m.phases[d.phase];
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    if (d.hold) {
      tau[ch] = d.tau_cmd[ch];
    } else if (d.control.law() == nullptr) {
      tau[ch] = ph.schedule.eval(ch, 0.0);
    } else if (d.continuous) {
      tau[ch] = d.law.offset[ch] + d.fb_a[ch].dot(d.plant.w[ch]) + d.fb_b[ch].dot(d.plant.v[ch]);
    }
  }
  if (d.control.law() != nullptr && !d.continuous) {
    issue_command(m, d);  // the first step's command, through the limits
    if (d.status != RunStatus::kRunning) return d.plant.tau;  // the controller failed: nothing applied
    tau = d.tau_cmd;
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
  for (std::size_t p = 0; p < m.phases.size(); ++p)
    if (m.phases[p].spec.controller.kind == ControllerKind::kExternal) {
      Diagnostics diags;
      diags.add("phases[" + std::to_string(p) + "].controller.kind", "external",
                "needs a Controller supplied by the caller of the C++ API (make_data(model, ExternalControllers)), "
                "got none; the command line cannot supply one");
      throw InputError(diags);
    }
  return make_data(m, ExternalControllers{});
}

namespace {
// make_data's and rebind_external's rule on the caller's controllers (expected vs got)
void check_external(const Model& m, const ExternalControllers& external, const char* who) {
  if (!external.empty() && external.size() != m.phases.size())
    throw std::invalid_argument(std::string(who) + ": expected 0 or " + std::to_string(m.phases.size()) +
                                " external controllers (one per phase), got " + std::to_string(external.size()));
  for (std::size_t p = 0; p < m.phases.size(); ++p) {
    const bool ext = m.phases[p].spec.controller.kind == ControllerKind::kExternal;
    const bool given = p < external.size() && external[p] != nullptr;
    if (ext != given)
      throw std::invalid_argument(std::string(who) + ": phase " + std::to_string(p) + " ('" + m.phases[p].spec.name +
                                  "') has controller.kind = " + (ext ? "external" : "not external") +
                                  ": expected " + (ext ? "a Controller" : "a null entry") + ", got " +
                                  (given ? "a Controller" : "none"));
  }
}
}  // namespace

void rebind_external(const Model& m, Data& d, const ExternalControllers& external) {
  check_external(m, external, "rebind_external");
  d.external.assign(m.phases.size(), nullptr);
  for (std::size_t p = 0; p < external.size(); ++p) d.external[p] = external[p];
  if (d.phase >= 0 && static_cast<std::size_t>(d.phase) < external.size() && external[static_cast<std::size_t>(d.phase)])
    d.control.rebind(external[static_cast<std::size_t>(d.phase)]);
}

Data make_data(const Model& m, const ExternalControllers& external) {
  check_external(m, external, "make_data");
  Data d;
  d.external.assign(m.phases.size(), nullptr);
  d.designs.reserve(m.phases.size());  // an open-loop phase change allocates nothing
  for (std::size_t p = 0; p < external.size(); ++p) d.external[p] = external[p];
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
  d.film_rate.configure(d.film_bank.period_steps() * dt, m.spec.sensors.film.rate_filter);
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
  if (d.command_source != nullptr) {
    source_command(m, d);
    if (d.status != RunStatus::kRunning) return d.status;  // the source stopped: no step with its command
    u.offset = d.tau_cmd;
  } else if (d.hold) {
    u.offset = d.tau_cmd;
  } else if (d.control.law() == nullptr) {
    u.schedule = &ph.schedule;
    u.schedule_t0 = ph.t_start;
  } else if (d.continuous) {
    u.offset = d.law.offset;
    u.a = feedback_a(d.plant);  // pointers into d, built per step (d may have moved)
    u.b = feedback_b(d.plant);
  } else {
    issue_command(m, d);
    if (d.status != RunStatus::kRunning) return d.status;  // the controller failed: no step with its torque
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
    if (ps == PlantStatus::kSingularFeedback) {
      return fail(d, RunStatus::kSolverFailed,
                  "the continuous law makes the implicit stage singular (Sherman-Morrison 1 - c.u ~ 0) at t = " +
                      format_number(d.t) + " s: reduce the gains or integrator.dt");
    }
    internal::sense(m, d);
  }
  if (d.step >= m.total_steps) d.status = RunStatus::kFinished;
  return d.status;
}

void attach_command_source(Data& d, CommandSource* source, int period_steps) {
  if (period_steps < 1)
    throw std::invalid_argument("attach_command_source: expected period_steps >= 1, got " + std::to_string(period_steps));
  d.command_source = source;
  d.source_period_steps = period_steps;
  d.cmd_step = -1;
}

std::size_t state_size(const Model& m) {
  if (m.is_chain) return static_cast<std::size_t>(2 * m.chain.n_dof + m.chain.n_segments + 2);
  return static_cast<std::size_t>(2 * m.plant.n_channels * m.plant.n_nodes);
}

std::vector<double> get_state(const Model& m, const Data& d) {
  std::vector<double> x;
  x.reserve(state_size(m));
  const auto put = [&x](const Eigen::VectorXd& v) { x.insert(x.end(), v.data(), v.data() + v.size()); };
  if (m.is_chain) {
    put(d.chain.q);
    put(d.chain.v);
    x.insert(x.end(), d.chain.pressure.begin(), d.chain.pressure.end());
    x.push_back(d.chain.current[0]);
    x.push_back(d.chain.current[1]);
  } else {
    for (int ch = 0; ch < m.plant.n_channels; ++ch) {
      put(d.plant.w[ch]);
      put(d.plant.v[ch]);
    }
  }
  return x;
}

void set_state(const Model& m, Data& d, std::span<const double> x) {
  if (x.size() != state_size(m))
    throw std::invalid_argument("set_state: expected a state of size " + std::to_string(state_size(m)) + ", got " +
                                std::to_string(x.size()));
  if (d.status != RunStatus::kRunning)
    throw std::invalid_argument(std::string("set_state: expected a running Data, got status ") + to_string(d.status));
  const double* p = x.data();
  if (m.is_chain) {
    const auto n = static_cast<Eigen::Index>(m.chain.n_dof);
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(p, n), v = Eigen::Map<const Eigen::VectorXd>(p + n, n);
    p += 2 * n;
    chain_set_state(m.chain, d.chain, q, v);
    for (double& pr : d.chain.pressure) pr = *p++;
    d.chain.current = {p[0], p[1]};
    internal::refresh_chain_samples(m, d);
  } else {
    const auto n = static_cast<Eigen::Index>(m.plant.n_nodes);
    const PlantLayout& lay = m.plant.layouts[d.plant.layout];
    for (int ch = 0; ch < m.plant.n_channels; ++ch) {
      d.plant.w[ch] = Eigen::Map<const Eigen::VectorXd>(p, n);
      d.plant.v[ch] = Eigen::Map<const Eigen::VectorXd>(p + n, n);
      p += 2 * n;
      for (Eigen::Index i = 0; i < n; ++i)
        if (lay.all_locked || i < lay.first_free || i > lay.last_free) d.plant.v[ch](i) = 0.0;
      d.plant.lock_ref[ch] = d.plant.w[ch];
    }
    restart_history(d.plant);
  }
  internal::sense(m, d);
  if (d.continuous)
    for (int ch = 0; ch < m.plant.n_channels; ++ch)
      d.plant.tau[ch] = d.law.offset[ch] + d.fb_a[ch].dot(d.plant.w[ch]) + d.fb_b[ch].dot(d.plant.v[ch]);
}

}  // namespace tentacle
