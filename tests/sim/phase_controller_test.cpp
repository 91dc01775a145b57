// The public phase controller: the first command goes through the limits, an external controller runs the
// same path as a designed one, controller and sensors sample at aligned instants, the sampled loop's ZOH
// spectral radius, hold phases, state get/set.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"
#include "tentacle/control/phase_controller.hpp"
#include "tentacle/control/theorem1_controller.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;
using testing::run_all;

const std::vector<std::string> kSampled10k{"integrator.dt=1e-4", "controller.timing=sampled",
                                           "controller.rate_hz=10000", "phases[0].duration=0.3",
                                           "output.snapshots=[]"};

TEST(PhaseController, TheFirstCommandGoesThroughTheTorqueLimit) {
  // the reproduction: Sequence 1 sampled at 10 kHz with torque_limit 0.5 wrote tau = -8.59 in row 0
  std::vector<std::string> o = kSampled10k;
  o.push_back("controller.torque_limit=0.5");
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml", o));
  Data d = make_data(m);
  EXPECT_EQ(d.plant.tau[0], -0.5);  // the law asks for about -8.6 N m at t = 0: saturated
  // and the first step applies that same command (no second evaluation at t = 0)
  ASSERT_EQ(step(m, d), RunStatus::kRunning);
  EXPECT_EQ(d.tau_cmd[0], -0.5);
  EXPECT_EQ(d.cmd_step, 0);
}

TEST(PhaseController, LimitsApplyRateLimitThenSaturation) {
  TorqueLimits l;
  l.torque_limit = 1.0;
  l.torque_rate_limit = 10.0;
  l.period = 0.01;  // at most 0.1 per command
  EXPECT_EQ(l.apply(5.0, 0.0), 0.1);
  EXPECT_EQ(l.apply(-5.0, 0.95), 0.85);
  EXPECT_EQ(l.apply(5.0, 0.95), 1.0);  // rate limit allows 1.05, saturation caps at 1
  EXPECT_EQ(l.apply(0.3, 0.25), 0.3);
}

// Law (4.2) written by a user: a PD on the weighted state from the readings, the Theorem 1 gains of the design
class UserPd final : public Controller {
 public:
  explicit UserPd(Theorem1Gains g) : g_(std::move(g)) {}
  void compute(const Readings& r, Channels& tau) override {
    ++calls;
    double sum = 0.0, sum_rate = 0.0;
    for (std::size_t i = 0; i < g_.used.size(); ++i)
      if (g_.used[i]) {
        sum += r.y[0](static_cast<Eigen::Index>(i));
        sum_rate += r.y_rate[0](static_cast<Eigen::Index>(i));
      }
    const double wsv = sum / g_.chi_bar, wsv_rate = sum_rate / g_.chi_bar;
    tau[0] = g_.tau_d[0] + g_.G * (g_.k1[0] * (g_.wsv_d[0] - wsv) - g_.k2[0] * wsv_rate);
    tau[1] = 0.0;
  }
  bool linear_law(LinearLaw&) const override { return false; }
  [[nodiscard]] std::string_view name() const override { return "user_pd"; }
  int calls = 0;

 private:
  Theorem1Gains g_;
};

TEST(PhaseController, AnExternalPdReproducesTheSampledTheorem1RunBitForBit) {
  std::vector<std::string> o = kSampled10k;
  o.push_back("controller.torque_limit=2");  // the phase's limits apply to the external commands too
  const Model mt = compile(load_repo_scenario("scenarios/paper/seq1.yaml", o));
  Data dt = make_data(mt);
  UserPd pd(dt.designs[0].t1.gains);
  o.push_back("controller.kind=external");
  const Model me = compile(load_repo_scenario("scenarios/paper/seq1.yaml", o));
  Data de = make_data(me, ExternalControllers{&pd});
  EXPECT_EQ(de.control.kind(), ControllerKind::kExternal);
  EXPECT_EQ(de.plant.tau[0], dt.plant.tau[0]);
  EXPECT_EQ(std::abs(de.plant.tau[0]), 2.0);  // the limit acted on the external command at t = 0
  run_all(mt, dt);
  run_all(me, de);
  ASSERT_EQ(de.status, RunStatus::kFinished);
  EXPECT_EQ(pd.calls, 3000);  // one command per control period, 0.3 s at 10 kHz
  for (Eigen::Index i = 0; i < dt.plant.w[0].size(); ++i) ASSERT_EQ(de.plant.w[0](i), dt.plant.w[0](i)) << i;
  EXPECT_TRUE(std::isnan(de.designs[0].zoh_spectral_radius));
}

TEST(PhaseController, ExternalWithoutAControllerIsRejected) {
  ScenarioSpec s = load_repo_scenario("scenarios/paper/seq1.yaml", {"controller.kind=external", "controller.timing=sampled"});
  // the command line: validate says the law must come from the C++ caller
  const Diagnostics v = validate(s);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.to_string().find("controller.kind = external: needs a Controller supplied by the caller of the C++ API"),
            std::string::npos)
      << v.to_string();
  // the library: compiles, but make_data needs the controller
  const Model m = compile(s);
  try {
    (void)make_data(m);
    FAIL() << "make_data accepted a phase of kind external without a controller";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phases[0].controller.kind = external"), std::string::npos) << e.what();
  }
  try {
    (void)make_data(m, ExternalControllers{nullptr});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a Controller, got none"), std::string::npos) << e.what();
  }
  // continuous timing is not for external laws
  ScenarioSpec c = s;
  c.controller.timing = ControlTiming::kContinuous;
  for (auto& ph : c.phases) ph.controller.timing = ControlTiming::kContinuous;
  ValidateOptions api;
  api.external_controllers = true;
  EXPECT_NE(validate(c, api).to_string().find("an external controller runs sampled"), std::string::npos);
}

// counts its commands and remembers the sensor instants it saw (readings' time, the last sample instant)
class Recorder final : public Controller {
 public:
  void compute(const Readings& r, Channels& tau) override {
    if (n < static_cast<int>(t.size())) t[static_cast<std::size_t>(n)] = r.t;
    ++n;
    tau = {0.0, 0.0};
  }
  bool linear_law(LinearLaw&) const override { return false; }
  [[nodiscard]] std::string_view name() const override { return "recorder"; }
  std::array<double, 64> t{};
  int n = 0;
};

TEST(PhaseController, ControllerAndSensorsSampleAtAlignedInstantsAfterAPhaseChange) {
  // phase 0 lasts 0.0105 s: not a multiple of the 2 ms period. Sensors sample at t = 0, 2, 4, ... ms (global);
  // the controller commands at the same global instants (plus the phase's first step, 10.5 ms), so every
  // command after the phase change reads a fresh sample: its readings equal the exact ones of that instant.
  const Model m = tentacle::testing::two_phase_off_grid_model();
  Recorder a, b;
  Data d = make_data(m, ExternalControllers{&a, &b});
  run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kFinished);
  // phase a: 0, 2, ..., 10 ms (6 commands); phase b: 10.5 ms (its first step), then 12, 14, 16, 18 ms
  ASSERT_EQ(a.n, 6);
  ASSERT_EQ(b.n, 5);
  for (int k = 1; k < b.n; ++k) {
    const double t = b.t[static_cast<std::size_t>(k)];
    const double instants = t / 2e-3;
    EXPECT_NEAR(instants, std::round(instants), 1e-9) << "command " << k << " of phase b at t = " << t;
  }
}

TEST(PhaseController, RateHzDoesNotLimitAPhaseWithoutASampledController) {
  ScenarioSpec s = load_repo_scenario("scenarios/paper/seq1.yaml");
  for (auto& ph : s.phases) ph.controller.kind = ControllerKind::kNone;
  s.controller.kind = ControllerKind::kNone;
  s.controller.rate_hz = 3000.0;  // 1/3000 s is not a multiple of dt = 1 ms: irrelevant without a controller
  for (auto& ph : s.phases) ph.controller.rate_hz = 3000.0;
  EXPECT_TRUE(validate(s).ok()) << validate(s).to_string();
  for (auto& ph : s.phases) {
    ph.controller.kind = ControllerKind::kTheorem1;
    ph.controller.timing = ControlTiming::kSampled;
  }
  EXPECT_NE(validate(s).to_string().find("rate_hz = 3000: the control period"), std::string::npos)
      << validate(s).to_string();
}

TEST(PhaseController, ZohSpectralRadiusSeparatesTheDivergingDefaultsFromA10kHzLoop) {
  // the CLI defaults with theorem1: sampled 1 kHz, k2 = 8, diverges at 0.024 s
  Diagnostics diags;
  const ScenarioSpec bad = parse_scenario("name: minimal\n", {"controller.kind=theorem1"}, diags);
  ASSERT_TRUE(diags.ok()) << diags.to_string();
  const Model mb = compile(bad);
  Data db = make_data(mb);
  const double rho_bad = db.designs[0].zoh_spectral_radius;
  run_all(mb, db);
  EXPECT_EQ(db.status, RunStatus::kDiverged);
  EXPECT_GT(rho_bad, 1.0);
  // the same at 10 kHz (dt 1e-4) runs to the end
  const ScenarioSpec good =
      parse_scenario("name: minimal\n", {"controller.kind=theorem1", "controller.rate_hz=10000", "integrator.dt=1e-4"},
                     diags);
  ASSERT_TRUE(diags.ok()) << diags.to_string();
  const Model mg = compile(good);
  Data dg = make_data(mg);
  const double rho_good = dg.designs[0].zoh_spectral_radius;
  EXPECT_LT(rho_good, 1.0);
  EXPECT_GT(rho_good, 0.9);  // lightly damped slow modes over one 0.1 ms period
  // continuous timing: not computed
  const Model mc = compile(load_repo_scenario("scenarios/paper/seq1.yaml"));
  EXPECT_TRUE(std::isnan(make_data(mc).designs[0].zoh_spectral_radius));
}

TEST(PhaseController, HoldKeepsTheLastCommandOfThePreviousPhase) {
  ScenarioSpec s = load_repo_scenario("scenarios/paper/seq1.yaml", kSampled10k);
  PhaseSpec held = s.phases[0];
  held.name = "held";
  held.duration = 0.05;
  held.controller.kind = ControllerKind::kNone;
  held.torque.kind = TorqueScheduleSpec::Kind::kHold;
  s.phases.push_back(held);
  const Model m = compile(s);
  ASSERT_EQ(m.phases.size(), 2u);
  Data d = make_data(m);
  double last_commanded = 0.0;
  run_all(m, d, [&](const Data& x) {
    if (x.phase == 0) last_commanded = x.tau_cmd[0];
    if (x.phase == 1) ASSERT_EQ(x.plant.tau[0], last_commanded) << "t = " << x.t;
  });
  ASSERT_EQ(d.status, RunStatus::kFinished);
  EXPECT_NE(last_commanded, 0.0);
}

TEST(StateGetSet, RoundTripAndRestartEqualAFreshRunFromThatState) {
  const Model m = compile(load_repo_scenario("scenarios/paper/seq1.yaml"));
  Data a = make_data(m);
  for (int k = 0; k < 120; ++k) step(m, a);
  const std::vector<double> x = get_state(m, a);
  ASSERT_EQ(x.size(), state_size(m));
  ASSERT_EQ(x.size(), 2u * static_cast<std::size_t>(m.plant.n_nodes));
  EXPECT_EQ(x[5], a.plant.w[0](5));
  EXPECT_EQ(x[static_cast<std::size_t>(m.plant.n_nodes) + 7], a.plant.v[0](7));
  // round trip
  set_state(m, a, x);
  EXPECT_EQ(get_state(m, a), x);
  // a fresh run set to that state at t = 0, and the original (restarted by set_state), step identically: the
  // continuous law is time-invariant within the phase and both restart SBDF2 from the same state
  Data b = make_data(m);
  set_state(m, b, x);
  EXPECT_EQ(b.plant.tau[0], a.plant.tau[0]);
  for (int k = 0; k < 200; ++k) {
    step(m, a);
    step(m, b);
  }
  EXPECT_EQ(get_state(m, a), get_state(m, b));
  // misuse: wrong size
  EXPECT_THROW(set_state(m, a, std::vector<double>(3, 0.0)), std::invalid_argument);
}

TEST(StateGetSet, ChainRoundTrip) {
  const Model m = compile(load_repo_scenario("scenarios/paper/experiment.yaml"));
  Data d = make_data(m);
  for (int k = 0; k < 50; ++k) step(m, d);
  const std::vector<double> x = get_state(m, d);
  ASSERT_EQ(x.size(), state_size(m));
  Data e = make_data(m);
  set_state(m, e, x);
  EXPECT_EQ(get_state(m, e), x);
  for (int i = 0; i < m.chain.n_links; ++i) EXPECT_DOUBLE_EQ(e.chain_w[0](i), d.chain_w[0](i));
}

}  // namespace
}  // namespace tentacle
