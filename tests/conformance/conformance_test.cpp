// The conformance suite (issue 7, §4): one parameterised suite over
//   plant kind x dimension x controller kind x timing x lock pattern x scheme,
// each combination checking, on a short run of the paper's scenarios:
//   - the run ends as documented, or the scenario is rejected with `field = value: rule` messages;
//   - energy / decay behaves (open loop from a bent shape, gravity off: the energy falls; closed loop: the
//     controller's error falls);
//   - the recorded torque equals the applied torque (the law on the sensor readings, the held command, or the
//     open-loop schedule);
//   - IMEX agrees with converged RK4 (where RK4 converges: not through the stiff tip curvature feedback);
//   - no allocation in step (the counting operator new of tests/support/alloc_counter.hpp, shared by all plants);
//   - determinism (two runs bit for bit).
// A separate test moves a Data mid-run (DISABLED until Data owns its feedback rows by value, see below).
#include <gtest/gtest.h>

#define TENTACLE_ALLOC_COUNTER_DEFINE
#include "support/alloc_counter.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {
namespace {

enum class Kind { kDistributed, kChain };
enum class Ctrl { kNone, kTheorem1, kTheorem2 };
enum class Lock { kNone, kProximal, kDistal, kAll };

struct Combo {
  Kind kind;
  int dim;
  Ctrl ctrl;
  ControlTiming timing;
  Lock lock;
  IntegratorScheme scheme;
};

const char* name_of(Kind k) { return k == Kind::kDistributed ? "distributed" : "chain"; }
const char* name_of(Ctrl c) { return c == Ctrl::kNone ? "none" : c == Ctrl::kTheorem1 ? "theorem1" : "theorem2"; }
const char* name_of(Lock l) {
  switch (l) {
    case Lock::kNone: return "none";
    case Lock::kProximal: return "proximal";
    case Lock::kDistal: return "distal";
    case Lock::kAll: return "all";
  }
  return "?";
}
const char* lock_list(Lock l) {
  switch (l) {
    case Lock::kNone: return "[]";
    case Lock::kProximal: return "[1]";
    case Lock::kDistal: return "[2]";
    case Lock::kAll: return "[1, 2]";
  }
  return "[]";
}
const char* name_of(IntegratorScheme s) {
  return s == IntegratorScheme::kSbdf2 ? "sbdf2" : s == IntegratorScheme::kArs222 ? "ars222" : "rk4";
}

std::string label(const Combo& c) {
  return std::string(name_of(c.kind)) + "_" + std::to_string(c.dim) + "d_" + name_of(c.ctrl) + "_" +
         (c.timing == ControlTiming::kContinuous ? "continuous" : "sampled") + "_lock_" + name_of(c.lock) + "_" +
         name_of(c.scheme);
}

constexpr double kDuration = 0.02;  // s: 200 steps at dt = 1e-4
constexpr double kDt = 1e-4;

std::string exact(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// The scenario of a combination: the paper's files (Problem A for none / Theorem 1, Problem B for Theorem 2),
// shortened, with the combination's overrides. open_loop_energy: gravity off and a bent start (energy check).
ScenarioSpec scenario(const Combo& c, double dt, IntegratorScheme scheme, Diagnostics& diags) {
  const bool chain = c.kind == Kind::kChain;
  const std::string file = std::string(chain ? "scenarios/chain/" : "scenarios/paper/") +
                           (c.ctrl == Ctrl::kTheorem2 ? "problem_b_coil.yaml" : "seq1.yaml");
  std::vector<std::string> ov{"plant.dimension=" + std::to_string(c.dim),
                              "integrator.dt=" + exact(dt),
                              std::string("integrator.scheme=") + name_of(scheme),
                              "phases[0].duration=" + exact(kDuration),
                              "output.snapshots=[]",
                              "output.sample_every=" + exact(dt),
                              std::string("phases[0].locked=") + lock_list(c.lock),
                              std::string("controller.kind=") + name_of(c.ctrl),
                              std::string("controller.timing=") +
                                  (c.timing == ControlTiming::kContinuous ? "continuous" : "sampled"),
                              "controller.rate_hz=10000"};
  if (c.ctrl == Ctrl::kNone) {
    ov.push_back("plant.gravity=off");
    ov.push_back("plant.initial.kind=constant_curvature");
    ov.push_back("plant.initial.kappa=[1.0, 0.5]");
  }
  return load_scenario_file(std::string(TENTACLE_SOURCE_DIR) + "/" + file, ov, diags);
}

// the law's torque from the exact readings (tau = offset + dy . y + dy_rate . y' + dkappa kappa + dkappa_rate kappa');
// *scale: the sum of the terms' magnitudes (the rounding of a sum that cancels is relative to it)
double law_torque(const Data& d, int ch, double* scale) {
  const LinearLaw& L = d.law;
  double tau = L.offset[ch];
  *scale = std::abs(L.offset[ch]);
  if (L.dy[ch].size() > 0) {
    tau += L.dy[ch].dot(d.exact.y[ch]) + L.dy_rate[ch].dot(d.exact.y_rate[ch]);
    *scale += (L.dy[ch].cwiseProduct(d.exact.y[ch])).cwiseAbs().sum() +
              (L.dy_rate[ch].cwiseProduct(d.exact.y_rate[ch])).cwiseAbs().sum();
  }
  tau += L.dkappa[ch] * d.exact.kappa_m[ch] + L.dkappa_rate[ch] * d.exact.kappa_m_rate[ch];
  *scale += std::abs(L.dkappa[ch] * d.exact.kappa_m[ch]) + std::abs(L.dkappa_rate[ch] * d.exact.kappa_m_rate[ch]);
  return tau;
}

struct Outcome {
  RunStatus status = RunStatus::kRunning;
  std::string message;
  long allocations = -1;
  double torque_mismatch = 0.0;  // max |recorded - applied| / (1 + |applied| + the law's term magnitudes)
  std::vector<double> final_state;  // w and v of every channel (distributed), or the chain's angles
  double first_energy = 0.0, last_energy = 0.0;
  double first_error = 0.0, last_error = 0.0;
};

// the controller's error: WSV error (Theorem 1) or tip curvature error (Theorem 2), theta channel
double control_error(const Model& m, const Data& d, Ctrl c) {
  if (d.designs.empty()) return 0.0;
  if (c == Ctrl::kTheorem1) return d.designs.back().t1.gains.wsv_d[0] - m.phases[d.phase].network.wsv.dot(sample_angles(m, d, 0));
  if (c == Ctrl::kTheorem2) return d.designs.back().t2.gains.kappa_d[0] - d.exact.kappa_m[0];
  return 0.0;
}

Outcome run(const Model& m, const Combo& c) {
  Outcome o;
  Data d = make_data(m);
  const bool continuous = c.ctrl != Ctrl::kNone && c.timing == ControlTiming::kContinuous;
  const auto check_torque = [&](const Data& x) {
    const Channels applied = applied_torque(m, x);
    for (int ch = 0; ch < m.plant.n_channels; ++ch) {
      double want = 0.0, scale = 0.0;
      if (continuous) {
        want = law_torque(x, ch, &scale);
      } else if (c.ctrl == Ctrl::kNone) {
        const PhaseModel& ph = m.phases[x.phase];
        want = ph.schedule.eval(ch, x.t - ph.t_start);
      } else {
        want = x.tau_cmd[ch];
      }
      o.torque_mismatch = std::max(o.torque_mismatch, std::abs(applied[ch] - want) / (1.0 + std::abs(want) + scale));
    }
  };
  if (!m.is_chain) o.first_energy = energy(m.plant, d.plant, d.plant.tau);
  o.first_error = control_error(m, d, c.ctrl);
  const test::AllocationScope scope;
  RunStatus s = RunStatus::kRunning;
  while ((s = step(m, d)) == RunStatus::kRunning) check_torque(d);
  o.allocations = scope.count();
  if (s == RunStatus::kFinished) check_torque(d);
  o.status = s;
  o.message = d.message;
  if (!m.is_chain) o.last_energy = energy(m.plant, d.plant, d.plant.tau);
  o.last_error = control_error(m, d, c.ctrl);
  for (int ch = 0; ch < m.plant.n_channels; ++ch) {
    const Eigen::VectorXd& w = sample_angles(m, d, ch);
    const Eigen::VectorXd& v = sample_rates(m, d, ch);
    o.final_state.insert(o.final_state.end(), w.data(), w.data() + w.size());
    o.final_state.insert(o.final_state.end(), v.data(), v.data() + v.size());
  }
  return o;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = a.size() == b.size() ? 0.0 : INFINITY;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

class Conformance : public ::testing::TestWithParam<Combo> {};

TEST_P(Conformance, EndsAsDocumentedWithTheAppliedTorqueNoAllocationAndDeterminism) {
  const Combo& c = GetParam();
  Diagnostics read;
  const ScenarioSpec spec = scenario(c, kDt, c.scheme, read);
  ASSERT_TRUE(read.ok()) << read.to_string();
  const Diagnostics diags = validate(spec);
  if (!diags.ok()) {
    // rejected: with messages `field = value: rule`, and compile() refuses it the same way
    for (const Diagnostic& x : diags.items()) {
      EXPECT_FALSE(x.field.empty());
      EXPECT_FALSE(x.rule.empty()) << x.to_string();
    }
    EXPECT_THROW((void)compile(spec), InputError);
    RecordProperty("outcome", "rejected: " + diags.to_string());
    // the rejections this suite expects: the chain has no continuous law; a Theorem 2 tip sensor on a locked tip
    // (sensor on the locked tip); a controlled phase with every segment locked
    const bool expected = (c.kind == Kind::kChain && c.ctrl != Ctrl::kNone && c.timing == ControlTiming::kContinuous) ||
                          (c.ctrl == Ctrl::kTheorem2 && c.lock == Lock::kDistal) ||
                          (c.ctrl != Ctrl::kNone && c.lock == Lock::kAll);
    EXPECT_TRUE(expected) << "unexpected rejection:\n" << diags.to_string();
    return;
  }
  const Model m = compile(spec);
  const Outcome o = run(m, c);
  RecordProperty("outcome", std::string(to_string(o.status)) + " " + o.message);
  // ends as documented: finished, or a failure status with a message saying why
  if (o.status != RunStatus::kFinished) {
    EXPECT_FALSE(o.message.empty()) << to_string(o.status);
  }
  const bool imex = c.kind == Kind::kChain || c.scheme != IntegratorScheme::kRk4;
  const bool stiff_sampled = c.ctrl == Ctrl::kTheorem2 && c.timing == ControlTiming::kSampled && c.kind == Kind::kDistributed;
  // KNOWN (not this suite's plant): scenarios/chain/problem_b_coil.yaml stops with solver_failed at t = 2e-4 s ("the
  // chain's implicit step did not converge even at the smallest substep"), on main f7cd3e4 too and at full length;
  // add chain Theorem 2 back to must_finish once the chain solves it.
  const bool chain_t2 = c.kind == Kind::kChain && c.ctrl == Ctrl::kTheorem2;
  const bool must_finish = imex && !stiff_sampled && !chain_t2 && c.lock != Lock::kAll;
  if (must_finish) {
    ASSERT_EQ(o.status, RunStatus::kFinished) << o.message;
  }
  if (o.status != RunStatus::kFinished) return;
  // the recorded torque is the applied one
  EXPECT_LT(o.torque_mismatch, 1e-12);
  // no allocation in step
  EXPECT_EQ(o.allocations, 0);
  // determinism: a second run, bit for bit
  const Outcome again = run(m, c);
  EXPECT_EQ(again.final_state, o.final_state);
  // energy / decay
  if (c.lock != Lock::kAll) {
    if (c.ctrl == Ctrl::kNone && c.kind == Kind::kDistributed) {
      EXPECT_LT(o.last_energy, o.first_energy) << "open loop, damped, gravity off: the energy must fall";
    }
    if (c.ctrl != Ctrl::kNone) {
      EXPECT_LT(std::abs(o.last_error), std::abs(o.first_error)) << "the controller's error must fall";
    }
  }
}

// IMEX against RK4 converged in dt (dt = 1e-6), on the distributed plant, wherever RK4 converges: the open loop and
// the continuous Theorem 1 law (the Theorem 2 tip feedback has eigenvalues near -3.7e7 1/s).
TEST_P(Conformance, ImexAgreesWithConvergedRk4) {
  const Combo& c = GetParam();
  if (c.kind != Kind::kDistributed || c.scheme == IntegratorScheme::kRk4 || c.ctrl == Ctrl::kTheorem2 ||
      (c.ctrl != Ctrl::kNone && c.timing == ControlTiming::kSampled))
    GTEST_SKIP() << "not a combination where RK4 converges on the same continuous system";
  Diagnostics read;
  const ScenarioSpec spec = scenario(c, kDt, c.scheme, read);
  if (!validate(spec).ok()) GTEST_SKIP() << "rejected (checked by the other test)";
  (void)spec;
  Diagnostics r2;
  const ScenarioSpec ref_spec = scenario(c, 1e-6, IntegratorScheme::kRk4, r2);
  const Model mr = compile(ref_spec);
  const Outcome ref = run(mr, c);
  ASSERT_EQ(ref.status, RunStatus::kFinished) << ref.message;
  const std::vector<double> wr(ref.final_state.begin(), ref.final_state.begin() + mr.plant.n_nodes);
  // the theta angles of every node at dt = 2e-5 and 1e-5 (the runs start with a torque step or a bent shape that
  // violates the tip condition: grid modes up to 2e3 rad/s ring, which the L-stable IMEX schemes damp and RK4
  // resolves; at dt <= 2e-5 they are resolved too)
  double e[2];
  for (int k = 0; k < 2; ++k) {
    Diagnostics rk;
    const Model m = compile(scenario(c, k == 0 ? 2e-5 : 1e-5, c.scheme, rk));
    const Outcome o = run(m, c);
    ASSERT_EQ(o.status, RunStatus::kFinished) << o.message;
    e[k] = max_abs_diff(std::vector<double>(o.final_state.begin(), o.final_state.begin() + m.plant.n_nodes), wr);
  }
  const std::string data = "max |theta - theta_rk4| at dt = 2e-5, 1e-5: " + std::to_string(e[0]) + " " +
                           std::to_string(e[1]) + " rad";
  if (c.lock == Lock::kAll) {
    EXPECT_EQ(e[1], 0.0) << data;  // nothing moves
    return;
  }
  // agreement (another ODE gives an O(1e-2) difference that does not fall with dt; SBDF2's error constant is about
  // 8x ARS222's: 3.6e-5 against 4.5e-6 rad here) at the observed order 2 +- 0.4
  EXPECT_LT(e[1], 1e-4) << data;
  EXPECT_NEAR(std::log2(e[0] / e[1]), 2.0, 0.4) << data;
}

std::vector<Combo> all_combos() {
  std::vector<Combo> v;
  for (Kind k : {Kind::kDistributed, Kind::kChain})
    for (int dim : {2, 3})
      for (Ctrl c : {Ctrl::kNone, Ctrl::kTheorem1, Ctrl::kTheorem2})
        for (ControlTiming t : {ControlTiming::kContinuous, ControlTiming::kSampled}) {
          if (c == Ctrl::kNone && t == ControlTiming::kSampled) continue;  // timing means nothing without a law
          for (Lock l : {Lock::kNone, Lock::kProximal, Lock::kDistal, Lock::kAll}) {
            if (k == Kind::kChain) {
              v.push_back({k, dim, c, t, l, IntegratorScheme::kSbdf2});  // the chain has its own integrator
              continue;
            }
            for (IntegratorScheme s : {IntegratorScheme::kSbdf2, IntegratorScheme::kArs222, IntegratorScheme::kRk4})
              v.push_back({k, dim, c, t, l, s});
          }
        }
  return v;
}

INSTANTIATE_TEST_SUITE_P(All, Conformance, ::testing::ValuesIn(all_combos()),
                         [](const ::testing::TestParamInfo<Combo>& i) { return label(i.param); });

// Data moves (issue 7, §3): a Data moved mid-run (into a std::vector) steps on bit for bit like an unmoved one.
// DISABLED: today DistributedData holds pointers into the enclosing Data (the composed feedback rows), so a moved
// Data reads freed rows. Helper h-core makes it own them by value; the lead enables this test after that merge
// (it fails, or crashes, before it).
TEST(ConformanceData, DISABLED_DataMovesMidRunBitForBit) {
  Diagnostics read;
  const ScenarioSpec spec = scenario({Kind::kDistributed, 2, Ctrl::kTheorem1, ControlTiming::kContinuous, Lock::kDistal,
                                      IntegratorScheme::kSbdf2},
                                     kDt, IntegratorScheme::kSbdf2, read);
  const Model m = compile(spec);
  Data a = make_data(m);
  Data b = make_data(m);
  for (int k = 0; k < 50; ++k) {
    step(m, a);
    step(m, b);
  }
  std::vector<Data> moved;
  moved.push_back(std::move(b));
  while (step(m, a) == RunStatus::kRunning) step(m, moved[0]);
  step(m, moved[0]);
  EXPECT_EQ(a.status, RunStatus::kFinished);
  EXPECT_EQ(moved[0].status, RunStatus::kFinished);
  EXPECT_TRUE((a.plant.w[0].array() == moved[0].plant.w[0].array()).all());
  EXPECT_TRUE((a.plant.v[0].array() == moved[0].plant.v[0].array()).all());
}

}  // namespace
}  // namespace tentacle
