#pragma once
// The conformance suite's cases and helpers (issue 7 §4, in the style of Crocoddyl's unit tests: one
// parameterised suite that runs every documented combination through the same checks).
//
// A case is plant kind x dimension x controller kind x timing x lock pattern x scheme. Its scenario is built from
// scenarios/paper/*.yaml through the library's own reader (tentacle::io), with fields overridden in the
// ScenarioSpec struct, then compile / make_data / step (sim/simulation.hpp):
//   distributed, open loop    seq1.yaml, controller none, a torque ramp, initial mode-1 shape
//   distributed, theorem1     seq1.yaml (the angle network, law (4.2))
//   distributed, theorem2     problem_b_coil.yaml (the tip curvature sensor, law (4.5))
//   chain (open loop, theorem2 on film 1 or 2, theorem1 on the angle network)   experiment.yaml
// Every case is small (N = 24, one phase of 0.1-0.2 s) so that the whole suite stays within seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {
/// gtest prints a status by its name ("ok", "diverged", ...)
inline void PrintTo(RunStatus s, std::ostream* os) { *os << to_string(s); }
}  // namespace tentacle

namespace tentacle::conformance {

enum class Lock { kNone, kProximal, kDistal, kMiddle };

struct Case {
  PlantKind plant = PlantKind::kDistributed;
  int dim = 2;
  ControllerKind controller = ControllerKind::kNone;
  ControlTiming timing = ControlTiming::kSampled;  ///< ignored for controller none
  Lock lock = Lock::kNone;
  IntegratorScheme scheme = IntegratorScheme::kSbdf2;  ///< distributed plant only

  [[nodiscard]] bool chain() const { return plant == PlantKind::kChain; }
  [[nodiscard]] bool open_loop() const { return controller == ControllerKind::kNone; }
  [[nodiscard]] bool continuous() const { return !open_loop() && timing == ControlTiming::kContinuous; }
  [[nodiscard]] bool rk4() const { return !chain() && scheme == IntegratorScheme::kRk4; }
  [[nodiscard]] bool imex() const { return !chain() && !rk4(); }
  /// Problem B's law through the one-vertebra tip difference, continuous: eigenvalues near -1e7 1/s at N = 24
  /// (docs/numerics.md), so an explicit scheme needs dt ~ 1e-7 s.
  [[nodiscard]] bool stiff() const { return !chain() && controller == ControllerKind::kTheorem2 && continuous(); }
};

inline const char* name_of(Lock l) {
  switch (l) {
    case Lock::kNone: return "free";
    case Lock::kProximal: return "proximal";
    case Lock::kDistal: return "distal";
    case Lock::kMiddle: return "middle";
  }
  return "?";
}

inline std::string case_name(const Case& c);
/// gtest prints a case by its name
inline void PrintTo(const Case& c, std::ostream* os);

inline std::string case_name(const Case& c) {
  std::string n = c.chain() ? "chain" : "distributed";
  n += c.dim == 3 ? "_3d_" : "_2d_";
  if (c.open_loop()) {
    n += "openloop";
  } else {
    n += c.controller == ControllerKind::kTheorem1 ? "theorem1_" : "theorem2_";
    n += c.timing == ControlTiming::kContinuous ? "continuous" : "sampled";
  }
  n += std::string("_") + name_of(c.lock);
  if (!c.chain())
    n += c.scheme == IntegratorScheme::kSbdf2 ? "_sbdf2" : (c.scheme == IntegratorScheme::kArs222 ? "_ars222" : "_rk4");
  return n;
}

inline void PrintTo(const Case& c, std::ostream* os) { *os << case_name(c); }

/// Every case of the suite. The chain runs sampled only; its continuous cases are kept, to assert their rejection.
inline std::vector<Case> all_cases() {
  std::vector<Case> out;
  struct Ctl {
    ControllerKind k;
    ControlTiming t;
  };
  const Ctl ctls[] = {{ControllerKind::kNone, ControlTiming::kSampled},
                      {ControllerKind::kTheorem1, ControlTiming::kSampled},
                      {ControllerKind::kTheorem1, ControlTiming::kContinuous},
                      {ControllerKind::kTheorem2, ControlTiming::kSampled},
                      {ControllerKind::kTheorem2, ControlTiming::kContinuous}};
  for (PlantKind p : {PlantKind::kDistributed, PlantKind::kChain})
    for (int dim : {2, 3})
      for (const Ctl& k : ctls)
        for (Lock l : {Lock::kNone, Lock::kProximal, Lock::kDistal, Lock::kMiddle}) {
          if (p == PlantKind::kChain) {
            out.push_back({p, dim, k.k, k.t, l, IntegratorScheme::kSbdf2});
            continue;
          }
          for (IntegratorScheme s : {IntegratorScheme::kSbdf2, IntegratorScheme::kArs222, IntegratorScheme::kRk4})
            out.push_back({p, dim, k.k, k.t, l, s});
        }
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// Documented outcome of a case

/// What the documentation says about a case: it runs to the end, or validation rejects it with a message
/// that contains every one of `message_parts`.
struct Expectation {
  bool rejected = false;
  std::vector<std::string> message_parts;
  std::string why;
};

inline Expectation expectation(const Case& c) {
  Expectation e;
  if (c.lock == Lock::kMiddle) {  // validate.cpp check_locked, spec §3.3: one free interval
    e.rejected = true;
    e.message_parts = {"phases[0].locked", "the locked segments must be the first ones"};
    e.why = "a middle-only lock leaves two free intervals; the plant solves one (spec §3.3)";
  } else if (c.chain() && c.continuous()) {  // validate.cpp check_controller; docs/scenario_schema.md
    e.rejected = true;
    e.message_parts = {"timing", "the vertebra chain runs its controller sampled"};
    e.why = "the chain runs sampled controllers only (sim/simulation.hpp)";
  } else if (!c.chain() && c.controller == ControllerKind::kTheorem2 && c.lock == Lock::kDistal) {
    // issue 7 §1: "a controlled phase whose sensors all lie on locked segments is an input error naming them";
    // the tip curvature sensor sits on the locked distal segment. Today this validates (known bug).
    e.rejected = true;
    e.message_parts = {"phases[0]", "the tip curvature sensor", "lies on locked segment"};
    e.why = "the only sensor of the law (the tip curvature sensor) lies on the locked distal segment (issue 7 §1)";
  }
  return e;
}

// ---------------------------------------------------------------------------------------------------------------
// Scenario of a case

/// Per-case numerics: the step, the phase duration. `dt_scale` divides the step (convergence checks).
struct Numerics {
  double dt = 5e-4;
  double duration = 0.1;
};

inline Numerics numerics(const Case& c) {
  Numerics n;
  if (c.chain()) {
    n.dt = 1e-3;  // the rig's step (experiment.yaml), control at 1 kHz
    n.duration = 0.2;
  } else if (c.rk4()) {
    // explicit RK4: stability limit 2.8 / |lambda_max|; the grid's fastest mode at N = 24 is ~480 rad/s
    n.dt = c.stiff() ? 1e-7 : 2e-5;
    n.duration = c.stiff() ? 0.004 : 0.1;
  } else if (!c.open_loop() && c.timing == ControlTiming::kSampled) {
    n.dt = 1e-4;  // the law at 10 kHz (Theorem 1 with k2 = 8 needs > 4 kHz, docs/numerics.md)
    n.duration = 0.1;
  }
  return n;
}

inline std::string repo_path(const std::string& rel) { return std::string(TENTACLE_SOURCE_DIR) + "/" + rel; }

inline ScenarioSpec load_paper(const std::string& file) {
  Diagnostics diags;
  ScenarioSpec s = load_scenario_file(repo_path("scenarios/paper/" + file), {}, diags);
  EXPECT_TRUE(diags.ok()) << diags.to_string();
  return s;
}

/// Sets a controller field on the scenario level and in every phase (phases carry the merged controller).
template <class F>
void set_controller(ScenarioSpec& s, F&& f) {
  f(s.controller);
  for (PhaseSpec& ph : s.phases) f(ph.controller);
}

/// The case's scenario, before validation. `dt` > 0 overrides the case's step (convergence checks).
inline ScenarioSpec case_spec(const Case& c, double dt = 0.0) {
  const Numerics num = numerics(c);
  ScenarioSpec s;
  if (c.chain()) {
    s = load_paper("experiment.yaml");
    s.phases.resize(1);  // Step 1 only, with the case's lock pattern
    s.plant.nodes = 24;  // the design model's grid
  } else if (c.controller == ControllerKind::kTheorem2) {
    s = load_paper("problem_b_coil.yaml");
  } else {
    s = load_paper("seq1.yaml");
  }
  s.plant.dimension = c.dim;
  if (c.dim == 3) s.plant.q = s.plant.theta;  // spec §8: the q channel's coefficients equal theta's
  if (!c.chain()) {
    s.plant.nodes = 24;  // the one-vertebra tip sensor spans one grid interval
    s.integrator.scheme = c.scheme;
  }
  s.integrator.dt = dt > 0 ? dt : num.dt;
  s.output.snapshots.clear();
  s.output.sample_every = 0.0;
  PhaseSpec& ph = s.phases[0];
  ph.name = "conformance";
  ph.duration = num.duration;
  ph.pressure.clear();
  switch (c.lock) {
    case Lock::kNone: ph.locked = {}; break;
    case Lock::kProximal: ph.locked = {1}; break;
    case Lock::kDistal: ph.locked = {2}; break;
    case Lock::kMiddle:
      s.plant.segments = {0.25, 0.5, 1.0};  // three segments, the middle one locked
      ph.locked = {2};
      break;
  }
  set_controller(s, [&](ControllerSpec& k) { k.kind = c.controller; });
  if (c.open_loop()) {
    // a smooth torque ramp (no jump: SBDF2 keeps its history), from a bent initial shape
    ph.torque = TorqueScheduleSpec{};
    ph.torque.kind = TorqueScheduleSpec::Kind::kRamp;
    ph.torque.start = 0.0;
    ph.torque.end = num.duration;
    ph.torque.from = {0.0, 0.0};
    ph.torque.to = {0.05, c.dim == 3 ? 0.03 : 0.0};
    if (!c.chain()) {
      s.plant.initial = InitialShapeSpec{};
      s.plant.initial.kind = InitialShapeSpec::Kind::kMode;
      s.plant.initial.mode = 1;
      s.plant.initial.amplitude = {0.2, c.dim == 3 ? 0.1 : 0.0};
    }
    return s;
  }
  set_controller(s, [&](ControllerSpec& k) {
    k.timing = c.timing;
    if (c.timing == ControlTiming::kSampled && !c.chain()) k.rate_hz = 1.0e4;
  });
  if (c.chain()) {
    if (c.controller == ControllerKind::kTheorem1) {
      // the angle network of Sequence 1 on the rig. The paper gives no rig gains for law (4.2): k1 = 20 (Sequence
      // 1's) and k2 = 0.3 (experiment.yaml's K2: the rig's motor saturates with k2 = 8), kappa_d = -1 rad/m (and
      // 0.2 on q), a target the 0.2 s run approaches (measured; with 0.5 rad/m on q the 3-D chain's implicit
      // step stops converging at 0.16 s under the proximal lock, a solver_failed run)
      const ScenarioSpec seq1 = load_paper("seq1.yaml");
      s.sensors.angle_network = seq1.sensors.angle_network;
      set_controller(s, [&](ControllerSpec& k) {
        k.target = seq1.controller.target;
        k.target.kappa = {-1.0, c.dim == 3 ? 0.2 : 0.0};
        k.desired = DesiredMode::kWsvEquilibrium;
        k.k1 = {20.0, 20.0};
        k.k2 = {0.3, 0.3};
        k.film_segment = 0;
      });
    } else {
      // film 1, or film 2 when segment 1 is locked (Step 2 of the experiment)
      set_controller(s, [&](ControllerSpec& k) {
        k.film_segment = c.lock == Lock::kProximal ? 2 : 1;
        k.kappa_tip = {c.lock == Lock::kProximal ? -2.25 : 1.4, 0.0};  // a film law drives theta only
      });
    }
    return s;
  }
  if (c.controller == ControllerKind::kTheorem1 && c.dim == 3)
    set_controller(s, [&](ControllerSpec& k) { k.target.kappa[1] = 2.0; });  // make the q channel work too
  if (c.controller == ControllerKind::kTheorem2 && c.timing == ControlTiming::kSampled) {
    // Problem B's K2 = 8 on the one-interval tip difference acts on the tip node's inertia with a rate
    // 2 K2 / (I_rho ds L_s) ~ 9e6 1/s at N = 24: no sampled loop can hold it (docs/paper_notes.md on the chain).
    // The zero-order-hold bound 2 K2 dt_c / (I_rho ds L_s) < 2 at 10 kHz needs K2 < I_rho ds L_s / dt_c = 0.017:
    // K2 = (0.01, 0.005) N m^2 s with Problem B's K1.
    set_controller(s, [&](ControllerSpec& k) { k.k2 = {0.01, 0.005}; });
  }
  return s;
}

// ---------------------------------------------------------------------------------------------------------------
// Runs

/// A compiled case: the model and its data. Compile throws InputError when validation rejects the case.
struct CaseRun {
  Model model;
  Data data;
  explicit CaseRun(const ScenarioSpec& s) : model(compile(s)), data(make_data(model)) {}
};

/// Steps to the end (or until the status leaves kRunning); `each` is called after every step.
template <class F>
RunStatus run_to_end(const Model& m, Data& d, F&& each) {
  while (step(m, d) == RunStatus::kRunning) each(d);
  return d.status;
}
inline RunStatus run_to_end(const Model& m, Data& d) {
  return run_to_end(m, d, [](const Data&) {});
}

/// Steps until time t (a multiple of dt) or a failure.
inline RunStatus run_until(const Model& m, Data& d, double t) {
  const auto n = static_cast<std::int64_t>(std::llround(t / m.spec.integrator.dt));
  while (d.step < n && step(m, d) == RunStatus::kRunning) {
  }
  return d.status;
}

/// All angle samples the sensors see, channels concatenated (distributed: nodes; chain: vertebrae).
inline Eigen::VectorXd angles(const Model& m, const Data& d) {
  const int nc = m.plant.n_channels;
  const Eigen::VectorXd& w0 = sample_angles(m, d, 0);
  Eigen::VectorXd out(w0.size() * nc);
  for (int ch = 0; ch < nc; ++ch) out.segment(ch * w0.size(), w0.size()) = sample_angles(m, d, ch);
  return out;
}

/// The controlled error of the current phase, per channel (theorem1: omega~^d - omega~ of the true state;
/// theorem2: kappa_d - the exact reading of the sensor the law reads).
inline Channels controlled_error(const Model& m, const Data& d) {
  Channels e{0.0, 0.0};
  const PhaseModel& ph = m.phases[d.phase];
  const PhaseDesign& des = d.designs.back();
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    if (des.kind == ControllerKind::kTheorem1) {
      e[ch] = des.t1.gains.wsv_d[ch] - ph.network.wsv.dot(sample_angles(m, d, ch));
    } else if (des.kind == ControllerKind::kTheorem2) {
      const int film = ph.spec.controller.film_segment;
      if (film > 0 && ch > 0) continue;  // a film law drives the theta channel only
      e[ch] = des.t2.gains.kappa_d[ch] - (film > 0 ? d.exact.film_kappa[film - 1] : d.exact.kappa_m[ch]);
    }
  }
  return e;
}

/// max |a - b|, infinity on a size mismatch.
inline double max_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return INFINITY;
  return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}

/// Bit-for-bit equality of two vectors (NaN-safe: compares the representations through ==, NaN != NaN).
inline bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) { return a == b; }

/// The whole evolving state and readings of a run, for bit-for-bit comparisons; empty string when equal.
inline std::string compare_bits(const Model& m, const Data& a, const Data& b) {
  std::string diff;
  auto check = [&](bool ok, const char* what) {
    if (!ok) diff += std::string(diff.empty() ? "" : ", ") + what;
  };
  check(a.step == b.step && a.t == b.t && a.status == b.status, "step/t/status");
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    if (m.is_chain) {
      check(same_bits(a.chain.q, b.chain.q) && same_bits(a.chain.v, b.chain.v), "chain q/v");
      check(a.chain.current == b.chain.current, "motor current");
    } else {
      check(same_bits(a.plant.w[ch], b.plant.w[ch]) && same_bits(a.plant.v[ch], b.plant.v[ch]), "plant w/v");
    }
    check(a.plant.tau[ch] == b.plant.tau[ch], "recorded torque");
    check(same_bits(a.readings.y[ch], b.readings.y[ch]) && same_bits(a.readings.y_rate[ch], b.readings.y_rate[ch]),
          "network readings");
    check(a.readings.kappa_m[ch] == b.readings.kappa_m[ch] && a.readings.kappa_m_rate[ch] == b.readings.kappa_m_rate[ch],
          "tip readings");
  }
  check(same_bits(a.readings.film_kappa, b.readings.film_kappa) &&
            same_bits(a.readings.film_kappa_rate, b.readings.film_kappa_rate),
        "film readings");
  return diff;
}

}  // namespace tentacle::conformance
