// The conformance suite (issue 7 §4): every case of conformance_harness.hpp through the same checks.
//
//   EndsAsDocumented          the run finishes, or validation rejects the case with the documented message
//   EnergyOrDecay             open loop: discrete energy conserved to the scheme's order (b = 0, h off, tau = 0),
//                             non-increasing with damping; closed loop: the controlled error decays
//   RecordedTorqueIsApplied   data.plant.tau == applied_torque == the law on the exact readings (or the held
//                             command); SBDF2: re-stepping under the recorded torque reproduces the step
//   ImexMatchesConvergedRk4   the case's scheme converges at its order to a converged RK4 run at a fixed time
//   DataMoves                 a Data moved mid-run into a std::vector steps bit for bit like an unmoved twin
//   NoAllocationInStep        zero operator new calls in step() after make_data (the first phase begun)
//   PhaseBoundaryAllocations  the same across a phase change (simulation.hpp does not document an exception)
//   Deterministic             two runs give bit-identical state, torque and readings
//   SensorsReadTheFreeInterval  the law's sensor functionals put no weight inside a locked segment
//
// Each check is instantiated over the cases it applies to, so none skips: EndsAsDocumented over every case
// (Conformance), the checks of a run over the cases validation accepts (RunnableConformance),
// ImexMatchesConvergedRk4 over the distributed ones among them (the chain has one integrator, its implicit
// midpoint: no RK4 to compare with), SensorsReadTheFreeInterval over the distributed closed-loop cases with a
// locked segment (the chain's locks are friction brakes whose vertebrae still move and are read).
#include <gtest/gtest.h>

#include <type_traits>
#include <vector>

#include "conformance/conformance_harness.hpp"
#include "support/alloc_counter.hpp"

namespace tentacle::conformance {
namespace {

class Conformance : public ::testing::TestWithParam<Case> {};
class RunnableConformance : public Conformance {};
class DistributedConformance : public Conformance {};
class LockedSensingConformance : public Conformance {};

// the cases validation accepts (the others' documented outcome is the rejection EndsAsDocumented checks)
bool runnable(const Case& c) { return !expectation(c).rejected; }

template <class Keep>
std::vector<Case> cases_where(Keep keep) {
  std::vector<Case> out;
  for (const Case& c : all_cases())
    if (keep(c)) out.push_back(c);
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
TEST_P(Conformance, EndsAsDocumented) {
  const Case c = GetParam();
  const Expectation e = expectation(c);
  const ScenarioSpec s = case_spec(c);
  const Diagnostics diags = validate(s);
  if (e.rejected) {
    ASSERT_FALSE(diags.ok()) << "expected a rejection (" << e.why << "), but the case validates";
    const std::string text = diags.to_string();
    for (const std::string& part : e.message_parts) EXPECT_NE(text.find(part), std::string::npos) << text;
    // compile() validates again and throws the same list
    try {
      (void)compile(s);
      ADD_FAILURE() << "compile accepted a spec that validate rejects";
    } catch (const InputError& err) {
      EXPECT_EQ(err.diagnostics().to_string(), text);
    }
    return;
  }
  ASSERT_TRUE(diags.ok()) << diags.to_string();
  CaseRun r(s);
  ASSERT_EQ(r.data.status, RunStatus::kRunning) << r.data.message;
  EXPECT_EQ(run_to_end(r.model, r.data), RunStatus::kFinished) << r.data.message;
  EXPECT_EQ(r.data.step, r.model.total_steps);
  EXPECT_DOUBLE_EQ(r.data.t, r.model.t_end);
  EXPECT_TRUE(r.data.message.empty()) << r.data.message;
  // a second step after the end keeps the status
  EXPECT_EQ(step(r.model, r.data), RunStatus::kFinished);
}

// ---------------------------------------------------------------------------------------------------------------
// The sensing domain of a phase is its free interval [s_a, s_b] (spec §3.3, §4.1; issue 7 §1): a sensor functional
// the law reads puts no weight on a node strictly inside a locked segment (those of a proximal prefix do not move;
// those of a distal suffix move rigidly with s_b, and a weight there feeds the suffix back through the tip).
// Distributed plant (the chain's locks are friction brakes: its locked vertebrae still move and are read).
TEST_P(LockedSensingConformance, SensorsReadTheFreeInterval) {
  const Case c = GetParam();
  const Model m = compile(case_spec(c));
  const PhaseModel& ph = m.phases[0];
  const PlantLayout& lay = m.plant.layouts[ph.layout];
  auto check = [&](const Eigen::VectorXd& row, const std::string& what) {
    for (int i = 0; i < row.size(); ++i) {
      const bool locked = (!lay.neumann_left && i < lay.first_free - 1) || i > lay.last_free;
      if (locked && row(i) != 0.0)
        ADD_FAILURE() << what << " has weight " << row(i) << " at node " << i << " (s = " << m.plant.s(i)
                      << " m), inside a locked segment (free nodes " << lay.first_free << ".." << lay.last_free << ")";
    }
  };
  if (c.controller == ControllerKind::kTheorem1)
    for (std::size_t i = 0; i < ph.network.W.size(); ++i)
      check(ph.network.W[i], "angle sensor " + std::to_string(i) + " (xi = " +
                                 std::to_string(m.spec.sensors.angle_network.positions[i]) + " m)");
  else
    check(m.tip.P, "the tip curvature sensor");
}

// ---------------------------------------------------------------------------------------------------------------
// Open loop: the discrete energy of distributed_plant.hpp (exact Euler-Lagrange system of the semi-discrete
// model when b = 0, h = 0, tau = 0) is conserved by the exact flow; the schemes' numerical dissipation makes
// its drift over a fixed time fall as dt^3 for both IMEX schemes (L-stable, second order: dissipation
// O(dt^3) per unit time on the resolved modes) and as dt^5 for RK4 (tests/plant/energy_test.cpp). The chain's
// implicit midpoint conserves its energy up to the O(h^2) error of the nonlinear inertia. With damping
// (b, joint damping) the energy may only fall.
double energy_now(const Model& m, Data& d) {
  return m.is_chain ? chain_energy(m.chain, d.chain).total() : energy(m.plant, d.plant, d.plant.tau);
}

// a bent chain at rest (the chain always starts straight): constant curvature 1 rad/m (theta), 0.5 rad/m (q)
void bend_chain(const Model& m, Data& d) {
  std::vector<double> th(m.chain.n_links), q(m.chain.n_links);
  for (int i = 0; i < m.chain.n_links; ++i) {
    const double sc = 0.5 * (m.chain.s_start[i] + m.chain.s_end[i]);
    th[i] = M_PI / 2 + 1.0 * sc;
    q[i] = M_PI / 2 + (m.plant.n_channels > 1 ? 0.5 * sc : 0.0);
  }
  const Eigen::VectorXd qj = chain_configuration_from_angles(m.chain, th, m.plant.n_channels > 1 ? q : std::vector<double>{});
  chain_set_state(m.chain, d.chain, qj, Eigen::VectorXd::Zero(qj.size()));
}

ScenarioSpec conservative_spec(const Case& c, double dt, bool damped) {
  ScenarioSpec s = case_spec(c, dt);
  s.plant.gravity = GravityModel::kOff;
  s.phases[0].torque = TorqueScheduleSpec{};  // constant 0
  s.phases[0].duration = 0.05;
  if (c.chain()) {
    s.plant.chain.actuator = ChainActuator::kTipCouple;  // no motor (its rotor energy is not the chain's)
    if (!damped) {
      s.plant.chain.joint_damping = 0.0;
      s.plant.chain.drag = 0.0;
    }
  } else if (!damped) {
    s.plant.theta.b = s.plant.q.b = 0.0;
  }
  return s;
}

// |E(T) - E(0)| and whether E never rose by more than roundoff along the way
struct EnergyRun {
  double drift = 0.0, e0 = 0.0, max_rise = 0.0;
  RunStatus status = RunStatus::kRunning;
};
EnergyRun energy_run(const Case& c, double dt, bool damped) {
  CaseRun r(conservative_spec(c, dt, damped));
  if (r.model.is_chain) bend_chain(r.model, r.data);
  EnergyRun out;
  out.e0 = energy_now(r.model, r.data);
  double prev = out.e0;
  out.status = run_to_end(r.model, r.data, [&](Data& d) {
    const double e = energy_now(r.model, d);
    out.max_rise = std::max(out.max_rise, e - prev);
    prev = e;
  });
  out.drift = std::abs(prev - out.e0);
  return out;
}

TEST_P(RunnableConformance, EnergyOrDecay) {
  const Case c = GetParam();
  if (c.open_loop()) {
    // step sizes in the asymptotic range of each scheme and above RK4's roundoff floor (its drift is ~1e-13 J at
    // dt = 2.5e-3 s on the free arm); the distal layout starts from a shape whose slope at the free end s_k is not
    // zero, which excites the short arm's high modes: half the step
    const double dt = c.chain() ? 1e-3 : (c.rk4() ? (c.lock == Lock::kDistal ? 1.25e-3 : 2.5e-3) : 5e-4);
    // damped (b = 0.06, the chain's joint damping and, when locked, its friction brakes): never increases
    // (roundoff: 1e-12 of |E0| per step; E can be negative: the C term is a negative stiffness, sigma_C = +1)
    const EnergyRun damped = energy_run(c, dt, true);
    ASSERT_EQ(damped.status, RunStatus::kFinished);
    ASSERT_NE(damped.e0, 0.0);
    EXPECT_LE(damped.max_rise, 1e-12 * std::abs(damped.e0)) << "the energy rose in a step with damping on";
    if (c.chain()) {
      // The chain's implicit midpoint has no numerical dissipation, but its fixed-point solve stops at a
      // tolerance, so the drift is not in an asymptotic regime (measured: 4.5e-5, 4.4e-6, 5.0e-6, 1.5e-6 J at
      // dt = 1, 0.5, 0.25, 0.125 ms, E0 = 0.73 J): asserted conserved within 0.1 % of E0 when no brake is on.
      // With a locked segment the brakes' stiction dissipates the release of the bent state (about 18 %).
      if (c.lock != Lock::kNone) return;
      const EnergyRun a = energy_run(c, dt, false);
      ASSERT_EQ(a.status, RunStatus::kFinished);
      EXPECT_LT(a.drift, 1e-3 * std::abs(a.e0)) << "energy drift " << a.drift << " J (E0 = " << a.e0 << " J)";
      return;
    }
    // undamped: the drift falls at the scheme's order; asserted as the observed order from dt and dt / 2
    const EnergyRun a = energy_run(c, dt, false), b = energy_run(c, dt / 2, false);
    ASSERT_EQ(a.status, RunStatus::kFinished);
    ASSERT_EQ(b.status, RunStatus::kFinished);
    const double expected = c.rk4() ? 5.0 : 3.0;
    const double order = std::log2(a.drift / b.drift);
    EXPECT_NEAR(order, expected, 0.3) << "energy drift " << a.drift << " J at dt = " << dt << ", " << b.drift
                                      << " J at dt / 2 (E0 = " << a.e0 << " J)";
    EXPECT_LT(a.drift, 1e-2 * std::abs(a.e0)) << "not conserved: relative drift " << a.drift / a.e0;
    return;
  }
  // closed loop: the controlled error decays between the phase start and its end (both certified laws
  // converge exponentially; the sampled Theorem 1 at 10 kHz converges like the continuous one, numerics.md)
  CaseRun r(case_spec(c));
  ASSERT_EQ(r.data.status, RunStatus::kRunning) << r.data.message;
  const Channels e0 = controlled_error(r.model, r.data);
  ASSERT_EQ(run_to_end(r.model, r.data), RunStatus::kFinished) << r.data.message;
  const Channels e1 = controlled_error(r.model, r.data);
  for (int ch = 0; ch < r.model.plant.n_channels; ++ch) {
    if (e0[ch] == 0.0) continue;  // nothing to control on this channel (e.g. the film law's q channel)
    EXPECT_LT(std::abs(e1[ch]), std::abs(e0[ch])) << "channel " << ch << ": error " << e0[ch] << " at the start, "
                                                  << e1[ch] << " at the end (" << r.model.t_end << " s)";
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The torque that is recorded (data.plant.tau, what the writers put in the timeseries) is the torque the plant
// applied and the law's value on the same state. Tolerance: roundoff of the law's sums, 1e-12 (1 + |tau|).
struct TorqueCheck {
  int steps = 0;
  double worst_law = 0.0;    // |recorded - law(exact readings)| or |recorded - held command|
  double worst_rows = 0.0;   // |recorded - (offset + a . w + b . v)| over the full state (continuous)
  double worst_apply = 0.0;  // |applied_torque - recorded| (distributed)
  double worst_restep = 0.0; // SBDF2: max |state - state re-stepped under the recorded torque|
  double at_law = 0.0, at_restep = 0.0;
};

// The law's torque on readings r, recomputed from the phase's design gains and the laws as the headers state them
// (not through the Controller object): Theorem 1, (4.2) as in theorem1_controller.hpp,
//   tau = tau_d + G (k1 (omega~^d - omega~) - k2 omega~_t),  omega~ = sum_i y_i / chi_bar over the sensors in use;
// Theorem 2, (4.5) as in theorem2_controller.hpp, tau = tau_d + K1 (kappa_d - kappa_m) - K2 kappa_m_t, on the tip
// sensor or (theta only) on the film of segment `source`.
double law_on(const Model& m, const Data& d, const Readings& r, int ch) {
  const PhaseDesign& des = d.designs.back();
  if (ch >= m.plant.n_channels) return 0.0;
  if (des.kind == ControllerKind::kTheorem1) {
    const Theorem1Gains& g = des.t1.gains;
    double sum = 0.0, sum_rate = 0.0;
    for (std::size_t i = 0; i < g.used.size(); ++i)
      if (g.used[i]) {
        sum += r.y[ch](static_cast<Eigen::Index>(i));
        sum_rate += r.y_rate[ch](static_cast<Eigen::Index>(i));
      }
    return g.tau_d[ch] + g.G * (g.k1[ch] * (g.wsv_d[ch] - sum / g.chi_bar) - g.k2[ch] * sum_rate / g.chi_bar);
  }
  const Theorem2Gains& g = des.t2.gains;
  if (g.source > 0) {
    if (ch > 0) return 0.0;
    const auto k = static_cast<std::size_t>(g.source - 1);
    return g.tau_d[0] + g.K1[0] * (g.kappa_d[0] - r.film_kappa[k]) - g.K2[0] * r.film_kappa_rate[k];
  }
  return g.tau_d[ch] + g.K1[ch] * (g.kappa_d[ch] - r.kappa_m[ch]) - g.K2[ch] * r.kappa_m_rate[ch];
}

TEST_P(RunnableConformance, RecordedTorqueIsApplied) {
  const Case c = GetParam();
  CaseRun r(case_spec(c));
  const Model& m = r.model;
  Data& d = r.data;
  ASSERT_EQ(d.status, RunStatus::kRunning) << d.message;
  const int nc = m.plant.n_channels;
  const PhaseModel& ph = m.phases[0];
  TorqueCheck tc;
  auto note = [](double& worst, double err, double& at, double t) {
    if (err > worst) {
      worst = err;
      at = t;
    }
  };
  Channels expected_cmd{0.0, 0.0};
  bool have_cmd = false;
  // the t = 0 record: make_data's torque is the first step's
  auto check_state = [&](bool after_step) {
    for (int ch = 0; ch < nc; ++ch) {
      const double rec = d.plant.tau[ch];
      // roundoff of the law's sum: 1e-12 of the sum of the magnitudes of its terms (the tip difference of
      // Problem B multiplies angles of ~10 rad by K1 / L_s = 600 N m/rad for a torque of ~1 N m)
      double terms = std::abs(rec);
      if (c.continuous())
        terms += std::abs(d.law.offset[ch]) + d.fb_a[ch].cwiseAbs().dot(d.plant.w[ch].cwiseAbs()) +
                 d.fb_b[ch].cwiseAbs().dot(d.plant.v[ch].cwiseAbs());
      const double scale = 1e-12 * (1.0 + terms);
      if (!m.is_chain) note(tc.worst_apply, std::abs(applied_torque(m, d)[ch] - rec) / scale, tc.at_law, d.t);
      if (c.open_loop()) {
        // distributed: the torque at the end of the step; chain: the schedule's value at the step's start,
        // held over the step (simulation.cpp), i.e. at t - dt after a step
        const double t_cmd = m.is_chain && after_step ? d.t - m.spec.integrator.dt : d.t;
        note(tc.worst_law, std::abs(rec - ph.schedule.eval(ch, t_cmd - ph.t_start)) / scale, tc.at_law, d.t);
      } else if (c.continuous()) {
        note(tc.worst_law, std::abs(rec - law_on(m, d, d.exact, ch)) / scale, tc.at_law, d.t);
        const double rows = d.law.offset[ch] + d.fb_a[ch].dot(d.plant.w[ch]) + d.fb_b[ch].dot(d.plant.v[ch]);
        note(tc.worst_rows, std::abs(rec - rows) / scale, tc.at_law, d.t);
      } else if (have_cmd) {
        note(tc.worst_law, std::abs(rec - expected_cmd[ch]) / scale, tc.at_law, d.t);
        if (after_step) note(tc.worst_law, std::abs(d.tau_cmd[ch] - expected_cmd[ch]) / scale, tc.at_law, d.t);
      }
    }
  };
  if (c.open_loop() || c.continuous()) check_state(false);
  if (!c.open_loop() && !c.continuous()) {  // the t = 0 record of a sampled law: its first command
    for (int ch = 0; ch < nc; ++ch) expected_cmd[ch] = law_on(m, d, d.readings, ch);
    have_cmd = true;
    check_state(false);
  }
  while (d.status == RunStatus::kRunning && d.step < m.total_steps) {
    // a sampled law issues a command at each control instant from the delivered readings, held in between
    if (!c.open_loop() && !c.continuous() && (d.step - ph.first_step) % ph.control_period_steps == 0)
      for (int ch = 0; ch < nc; ++ch) expected_cmd[ch] = law_on(m, d, d.readings, ch);
    // SBDF2 with its history: ONE implicit stage at the end state, so the torque it applied is the torque of
    // the end state; re-stepping a copy under that torque held constant must give the same state
    const bool probe = !m.is_chain && c.scheme == IntegratorScheme::kSbdf2 && c.continuous() && d.plant.history;
    DistributedData before;
    if (probe) before = d.plant;
    if (step(m, d) != RunStatus::kRunning && d.status != RunStatus::kFinished) break;
    ++tc.steps;
    check_state(true);
    if (probe) {
      BoundaryTorque u;
      u.offset = d.plant.tau;
      before.offset_prev = u.offset;  // a held offset equal to the last one: no SBDF2 restart
      ASSERT_EQ(step_distributed(m.plant, before, u), PlantStatus::kOk);
      double err = 0.0, scale = 1.0;
      for (int ch = 0; ch < nc; ++ch) {
        err = std::max({err, max_diff(before.w[ch], d.plant.w[ch]), max_diff(before.v[ch], d.plant.v[ch])});
        scale = std::max(scale, d.plant.v[ch].cwiseAbs().maxCoeff());
      }
      note(tc.worst_restep, err / (1e-9 * scale), tc.at_restep, d.t);
    }
  }
  ASSERT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_LE(tc.worst_law, 1.0) << "recorded torque != the law on the exact readings / the held command: worst "
                               << tc.worst_law << " x the roundoff bound, at t = " << tc.at_law;
  EXPECT_LE(tc.worst_rows, 1.0) << "recorded torque != offset + a.w + b.v over the full state: worst "
                                << tc.worst_rows << " x the roundoff bound";
  EXPECT_LE(tc.worst_apply, 1.0) << "applied_torque != data.plant.tau";
  // tolerance 1e-9 max(1, |v|): the stage solve's roundoff (an O(1e-16) torque difference through the stage)
  EXPECT_LE(tc.worst_restep, 1.0) << "the SBDF2 step did not apply the recorded torque: re-stepping under it "
                                     "differs by "
                                  << tc.worst_restep * 1e-9 << " max(1, |v|) at t = " << tc.at_restep;
}

// ---------------------------------------------------------------------------------------------------------------
// The case's scheme against a converged RK4 run at a fixed time T: the error e(dt) = max |w(T) - w_ref(T)| over
// every sample must fall at the scheme's order p (2 for SBDF2 and ARS222, 4 for RK4): the observed order
// log2(e(dt) / e(dt/2)) is asserted within [p - 0.3, p + 0.6], and e(dt / 2) must be well above the reference's
// own error (RK4 at dt_ref: (dt_ref / dt)^4 smaller) for that to mean anything; exceptions in convergence_setup. A scheme that integrates another
// ODE (a dropped feedback term) stops converging: its error plateaus and the observed order falls to ~0.
struct ConvergenceSetup {
  double T = 0.02, dt = 0.0, dt_ref = 0.0;
  double min_order = 0.0, max_order = 0.0;
  bool at_roundoff = false;  // RK4 at a stability-limited step: already converged, compared at roundoff
};
ConvergenceSetup convergence_setup(const Case& c) {
  ConvergenceSetup cs;
  const double p = c.rk4() ? 4.0 : 2.0;
  cs.min_order = p - 0.3;
  cs.max_order = p + 0.6;
  const bool sampled = !c.open_loop() && c.timing == ControlTiming::kSampled;
  if (c.stiff()) {  // RK4 needs dt < 3e-7 here (eigenvalues near -1e7 1/s)
    cs.T = c.rk4() ? 0.001 : 0.01;
    cs.dt = c.rk4() ? 2e-7 : 5e-4;
    cs.dt_ref = c.rk4() ? 2.5e-8 : 1e-7;
    // RK4's error at its stability-limited step, (lambda dt)^4 on the resolved modes, is below roundoff:
    // measured 1.7e-13 rad against dt / 8 (the accumulated roundoff of 5000 steps of angles ~ 1 rad)
    cs.at_roundoff = c.rk4();
  } else if (sampled) {
    // the control period is 1e-4 s, dt divides it. SBDF2 restarts with an ARS222 step at every new command
    // (distributed_plant.hpp), so at a fixed control rate the share of BDF2 steps grows as dt falls and its
    // error constant (about 8x ARS222's) takes over: measured errors 9.4e-6, 8.0e-6, 3.3e-6, 1.0e-6 rad at dt =
    // 1e-4 ... 1.25e-5 s, observed orders 0.2, 1.3, 1.7 -> 2. Compared from dt = 5e-5 with a lower bound of 1
    // (a dropped feedback term plateaus: order ~0); ARS222 is second order throughout (9.4e-6, 2.4e-6, ...).
    const bool sbdf2 = c.scheme == IntegratorScheme::kSbdf2;
    cs.dt = sbdf2 ? 5e-5 : 1e-4;
    if (sbdf2) cs.min_order = 1.0;
    cs.dt_ref = c.rk4() ? 1.25e-5 : 1e-5;
  } else if (c.rk4()) {
    // RK4's stability limit with the continuous Theorem 1 law is ~2e-4 s (docs/numerics.md); open loop 5.8e-3
    cs.dt = c.controller == ControllerKind::kTheorem1 ? 2e-4 : 1e-3;
    cs.dt_ref = cs.dt / 8;
  } else {
    cs.dt = 5e-4;
    cs.dt_ref = 1e-5;
  }
  return cs;
}

Eigen::VectorXd state_at(const Case& c, IntegratorScheme scheme, double dt, double T, RunStatus* st) {
  ScenarioSpec s = case_spec(c, dt);
  s.integrator.scheme = scheme;
  s.phases[0].duration = T;
  if (c.open_loop()) s.phases[0].torque.end = T;  // the same ramp rate for every step size
  CaseRun r(s);
  *st = run_to_end(r.model, r.data);
  return angles(r.model, r.data);
}

TEST_P(DistributedConformance, ImexMatchesConvergedRk4) {
  const Case c = GetParam();
  const ConvergenceSetup cs = convergence_setup(c);
  RunStatus s1, s2, sr;
  const Eigen::VectorXd ref = state_at(c, IntegratorScheme::kRk4, cs.dt_ref, cs.T, &sr);
  const Eigen::VectorXd a = state_at(c, c.scheme, cs.dt, cs.T, &s1);
  const Eigen::VectorXd b = state_at(c, c.scheme, cs.dt / 2, cs.T, &s2);
  ASSERT_EQ(sr, RunStatus::kFinished);
  ASSERT_EQ(s1, RunStatus::kFinished);
  ASSERT_EQ(s2, RunStatus::kFinished);
  const double e1 = max_diff(a, ref), e2 = max_diff(b, ref);
  if (cs.at_roundoff) {
    EXPECT_LE(e1, 1e-10) << "RK4 at dt = " << cs.dt << " differs from RK4 at dt = " << cs.dt_ref << " by " << e1 << " rad";
    return;
  }
  const double order = std::log2(e1 / e2);
  EXPECT_GE(order, cs.min_order) << "error " << e1 << " rad at dt = " << cs.dt << ", " << e2 << " rad at dt / 2 (T = "
                                 << cs.T << " s, reference RK4 dt = " << cs.dt_ref << ")";
  EXPECT_LE(order, cs.max_order) << "error " << e1 << " rad at dt = " << cs.dt << ", " << e2 << " rad at dt / 2";
}

// ---------------------------------------------------------------------------------------------------------------
// Whether the feedback rows a DistributedData refers to lie inside `owner` (they are pointers on this base; a Data
// that owns them by value has nothing to check).
template <class Rows>
bool points_into(const Rows& rows, const Data& owner) {
  if constexpr (std::is_pointer_v<typename Rows::value_type>) {
    const char* lo = reinterpret_cast<const char*>(&owner);
    const char* hi = lo + sizeof(Data);
    for (const auto* p : rows) {
      const char* q = reinterpret_cast<const char*>(p);
      if (p != nullptr && q >= lo && q < hi) return true;
    }
  }
  return false;
}

// A Data moved mid-run (into a std::vector) keeps stepping exactly like an unmoved twin.
TEST_P(RunnableConformance, DataMoves) {
  EXPECT_TRUE(std::is_nothrow_move_constructible_v<Data>);
  EXPECT_TRUE(std::is_nothrow_move_assignable_v<Data>);
  const Case c = GetParam();
  const ScenarioSpec s = case_spec(c);
  const Model m = compile(s);
  Data twin = make_data(m);
  Data moving = make_data(m);
  const std::int64_t half = m.total_steps / 2;
  while (twin.step < half && step(m, twin) == RunStatus::kRunning) {
  }
  while (moving.step < half && step(m, moving) == RunStatus::kRunning) {
  }
  ASSERT_EQ(compare_bits(m, twin, moving), "");
  // A Data that points into itself cannot be moved: the copy would keep pointing at the moved-from object.
  // Until Data owns its composed feedback rows (issue 7 §3), stepping the moved Data reads the moved-from
  // vectors (a crash on the distributed plant with a continuous law), so the comparison is not run then.
  if (points_into(moving.plant.fb_a, moving) || points_into(moving.plant.fb_b, moving))
    FAIL() << "Data holds a pointer into itself (DistributedData::fb_a/fb_b -> Data::fb_a/fb_b): a moved Data "
              "would step on the moved-from rows (segfault); the stepping comparison is skipped";
  std::vector<Data> store;
  store.push_back(std::move(moving));
  store.reserve(4);  // and once more: a reallocation moves it again
  Data& moved = store.front();
  const RunStatus a = run_to_end(m, twin), b = run_to_end(m, moved);
  EXPECT_EQ(a, RunStatus::kFinished);
  EXPECT_EQ(a, b);
  EXPECT_EQ(compare_bits(m, twin, moved), "");
}

// ---------------------------------------------------------------------------------------------------------------
// No heap allocation in step() once make_data has begun the first phase (simulation.hpp: "make_data allocates
// everything once"; the project's rule: no allocation in the step loop). The counter counts only inside step().
TEST(ConformanceHarness, AllocCounterCounts) {  // the zero below can fail: the window does see an allocation
  testing::AllocWindow w;
  auto* p = new std::vector<double>(10);
  const long n = w.count();
  w.pause();
  delete p;
  EXPECT_EQ(n, 2);  // the vector object and its buffer
}

TEST_P(RunnableConformance, NoAllocationInStep) {
  const Case c = GetParam();
  const Model m = compile(case_spec(c));
  Data d = make_data(m);
  long worst = 0;
  std::int64_t at = -1;
  while (d.status == RunStatus::kRunning) {
    testing::AllocWindow w;
    step(m, d);
    w.pause();
    // the step that fails builds its message once (the run then stops): not a step-loop allocation
    const bool failed = d.status != RunStatus::kRunning && d.status != RunStatus::kFinished;
    if (!failed && w.count() > worst) {
      worst = w.count();
      at = d.step;
    }
  }
  EXPECT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_EQ(worst, 0) << worst << " allocations in step " << at;
}

// Across a phase change (the same phase twice; the boundary switches layout, designs the controller and
// declares its law). simulation.hpp documents that only the design of a theorem1/theorem2 phase allocates:
// every other step, and the boundary of an open-loop phase, must allocate nothing.
TEST_P(RunnableConformance, PhaseBoundaryAllocations) {
  const Case c = GetParam();
  ScenarioSpec s = case_spec(c);
  s.phases[0].duration = 10 * s.integrator.dt;
  s.phases.push_back(s.phases[0]);
  s.phases[1].name = "again";
  const Model m = compile(s);
  Data d = make_data(m);
  long at_boundary = 0, elsewhere = 0;
  while (d.status == RunStatus::kRunning) {
    const bool boundary = d.step == m.phases[1].first_step;
    testing::AllocWindow w;
    step(m, d);
    (boundary ? at_boundary : elsewhere) += w.count();
  }
  EXPECT_EQ(d.status, RunStatus::kFinished) << d.message;
  EXPECT_EQ(elsewhere, 0);
  if (s.phases[1].controller.kind == ControllerKind::kNone)
    EXPECT_EQ(at_boundary, 0) << "the open-loop phase change allocated " << at_boundary << " times";
}

// ---------------------------------------------------------------------------------------------------------------
TEST_P(RunnableConformance, Deterministic) {
  const Case c = GetParam();
  ScenarioSpec s = case_spec(c);
  if (!c.continuous()) {
    // seeded sensor noise at the control rate (a continuous law needs ideal sensors): the noise source is part
    // of what must repeat; the standard deviations are small against the readings (a 1e-4 rad m network
    // reading noise, 1e-3 rad/m on the curvature sensors)
    const double rate = 1.0 / (c.chain() ? 1e-3 : std::max(1e-4, s.integrator.dt));
    for (SamplingSpec* sp : {&s.sensors.angle_network.sampling, &s.sensors.tip_curvature.sampling, &s.sensors.film.sampling}) {
      sp->rate_hz = rate;
      sp->noise_std = sp == &s.sensors.angle_network.sampling ? 1e-4 : 1e-3;
    }
  }
  CaseRun a(s), b(s);
  run_to_end(a.model, a.data);
  run_to_end(b.model, b.data);
  EXPECT_EQ(a.data.status, RunStatus::kFinished) << a.data.message;
  EXPECT_EQ(compare_bits(a.model, a.data, b.data), "");
  if (!c.continuous()) {  // and the noise is in play: another seed gives other readings
    s.seed += 1;
    CaseRun other(s);
    run_to_end(other.model, other.data);
    EXPECT_NE(compare_bits(a.model, a.data, other.data), "") << "the seed changed nothing";
  }
}

const auto name_of = [](const ::testing::TestParamInfo<Case>& info) { return case_name(info.param); };
INSTANTIATE_TEST_SUITE_P(Paper, Conformance, ::testing::ValuesIn(all_cases()), name_of);
INSTANTIATE_TEST_SUITE_P(Paper, RunnableConformance, ::testing::ValuesIn(cases_where(runnable)), name_of);
INSTANTIATE_TEST_SUITE_P(Paper, DistributedConformance,
                         ::testing::ValuesIn(cases_where([](const Case& c) { return runnable(c) && !c.chain(); })),
                         name_of);
INSTANTIATE_TEST_SUITE_P(Paper, LockedSensingConformance, ::testing::ValuesIn(cases_where([](const Case& c) {
                           return runnable(c) && !c.chain() && !c.open_loop() && c.lock != Lock::kNone;
                         })),
                         name_of);

}  // namespace
}  // namespace tentacle::conformance
