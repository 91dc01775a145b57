// A controller that fails is a run status (sim/simulation.hpp, RunStatus::kControllerFailed): a NaN command or a
// non-empty Controller::failure() stops the run at the command's time, nothing of it applied, the data holding
// the last valid state; on the distributed plant and on the chain, in step(), at a phase start and in make_data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/sim_test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A fixed command (0.1, 0) N m; at call `bad_call` (1-based) it returns NaN in channel `bad_channel` and/or
// reports `why` through failure(). Remembers the readings' time of every call.
class Failing final : public Controller {
 public:
  Failing(int bad_call, std::string why = {}, bool nan = true, int bad_channel = 0)
      : bad_call_(bad_call), why_(std::move(why)), nan_(nan), channel_(bad_channel) {}
  void compute(const Readings& r, Channels& tau) override {
    ++calls;
    if (calls <= static_cast<int>(t.size())) t[static_cast<std::size_t>(calls - 1)] = r.t;
    tau = {0.1, 0.0};
    failed_ = calls == bad_call_;
    if (failed_ && nan_) tau[channel_] = kNaN;
  }
  bool linear_law(LinearLaw&) const override { return false; }
  [[nodiscard]] std::string_view name() const override { return "failing"; }
  [[nodiscard]] std::string_view failure() const override { return failed_ ? std::string_view(why_) : std::string_view(); }
  int calls = 0;
  std::array<double, 8> t{};

 private:
  int bad_call_;
  std::string why_;
  bool nan_;
  int channel_;
  bool failed_ = false;
};

// Sequence 1 with an external controller at 1 kHz on dt = 1e-4: a command every 10 steps
ScenarioSpec seq1_external(const char* file = "scenarios/paper/seq1.yaml") {
  return load_repo_scenario(file, {"integrator.dt=1e-4", "controller.kind=external", "controller.timing=sampled",
                                   "controller.rate_hz=1000", "phases[0].duration=0.05", "output.snapshots=[]"});
}

struct Counter : RunObserver {
  int starts = 0, steps = 0, finishes = 0;
  RunStatus status = RunStatus::kRunning;
  void on_start(const Model&, const Data&) override { ++starts; }
  void on_step(const Model&, const Data&) override { ++steps; }
  void on_finish(const Model&, const Data&, const RunSummary& s) override {
    ++finishes;
    status = s.status;
  }
};

TEST(ControllerFailure, ANaNCommandStopsTheRunAtItsTimeWithTheLastValidState) {
  const Model m = compile(seq1_external());
  Failing law(3);  // commands at steps 0, 10, 20: the third, at t = 20 dt = 0.002 s, is NaN
  Data d = make_data(m, ExternalControllers{&law});
  ASSERT_EQ(d.status, RunStatus::kRunning);
  testing::run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kControllerFailed);
  EXPECT_STREQ(to_string(d.status), "controller_failed");
  EXPECT_EQ(law.calls, 3);
  EXPECT_EQ(law.t[2], 0.002);
  EXPECT_EQ(d.step, 20);  // no step with the NaN torque
  EXPECT_EQ(d.t, 0.002);
  EXPECT_EQ(d.t_fail, 0.002);
  EXPECT_EQ(d.message, "controller 'failing' failed at t = 0.002 s: returned a non-finite torque (nan, 0)");
  EXPECT_EQ(d.plant.tau[0], 0.1);  // the last command applied, not the NaN
  EXPECT_EQ(d.tau_cmd[0], 0.1);
  EXPECT_TRUE(d.plant.w[0].allFinite());
  // the state is the one a controller that never fails reaches after 20 steps, bit for bit
  Failing never(0);
  Data ref = make_data(m, ExternalControllers{&never});
  for (int k = 0; k < 20; ++k) ASSERT_EQ(step(m, ref), RunStatus::kRunning);
  EXPECT_TRUE(d.plant.w[0] == ref.plant.w[0]);
  EXPECT_TRUE(d.plant.v[0] == ref.plant.v[0]);
  // the status stays: another step changes nothing and calls no controller
  EXPECT_EQ(step(m, d), RunStatus::kControllerFailed);
  EXPECT_EQ(d.step, 20);
  EXPECT_EQ(law.calls, 3);
}

TEST(ControllerFailure, TheRunLoopEndsAsForAFailureAndReportsTheMessage) {
  const Model m = compile(seq1_external());
  Failing law(3);
  Data d = make_data(m, ExternalControllers{&law});
  Counter c;
  RunObserver* obs[] = {&c};
  const RunSummary s = run(m, d, obs);
  EXPECT_EQ(s.status, RunStatus::kControllerFailed);
  EXPECT_EQ(s.message, "controller 'failing' failed at t = 0.002 s: returned a non-finite torque (nan, 0)");
  EXPECT_EQ(s.t_end, 0.002);
  EXPECT_EQ(s.t_fail, 0.002);
  EXPECT_EQ(s.steps, 20);
  EXPECT_EQ(c.starts, 1);
  EXPECT_EQ(c.steps, 20);  // every valid state, none after the failure
  EXPECT_EQ(c.finishes, 1);
  EXPECT_EQ(c.status, RunStatus::kControllerFailed);
}

TEST(ControllerFailure, TheFailureTextIsTheMessageEvenWithAFiniteTorque) {
  const Model m = compile(seq1_external());
  Failing law(2, "ValueError: the solver did not converge", /*nan=*/false);
  Data d = make_data(m, ExternalControllers{&law});
  testing::run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kControllerFailed);
  EXPECT_EQ(d.step, 10);
  EXPECT_EQ(d.message, "controller 'failing' failed at t = 0.001 s: ValueError: the solver did not converge");
  EXPECT_EQ(d.plant.tau[0], 0.1);
}

TEST(ControllerFailure, OnlyThePlantsChannelsAreChecked) {
  // a 2-D plant has one channel: a NaN in the q component of the command is not applied anywhere
  const Model m = compile(seq1_external());
  ASSERT_EQ(m.plant.n_channels, 1);
  Failing law(3, {}, true, /*bad_channel=*/1);
  Data d = make_data(m, ExternalControllers{&law});
  EXPECT_EQ(testing::run_all(m, d), RunStatus::kFinished);
}

TEST(ControllerFailure, AFailingFirstCommandIsMakeDatasStatusAndRunOnlyStartsAndFinishes) {
  const Model m = compile(seq1_external());
  Failing law(1, "RuntimeError: boom");
  Data d = make_data(m, ExternalControllers{&law});  // no throw
  ASSERT_EQ(d.status, RunStatus::kControllerFailed);
  EXPECT_EQ(d.message, "controller 'failing' failed at t = 0 s: RuntimeError: boom");
  EXPECT_EQ(d.t_fail, 0.0);
  EXPECT_EQ(d.step, 0);
  EXPECT_EQ(d.plant.tau[0], 0.0);  // nothing applied
  Counter c;
  RunObserver* obs[] = {&c};
  const RunSummary s = run(m, d, obs);
  EXPECT_EQ(s.status, RunStatus::kControllerFailed);
  EXPECT_EQ(s.message, d.message);
  EXPECT_EQ(s.steps, 0);
  EXPECT_EQ(c.starts, 1);
  EXPECT_EQ(c.steps, 0);
  EXPECT_EQ(c.finishes, 1);
  EXPECT_EQ(law.calls, 1);
}

TEST(ControllerFailure, AFailingFirstCommandOfALaterPhaseStopsAtThePhaseStart) {
  // phase b begins at step 21 (t = 10.5 ms), between the 2 ms instants: its first command fails there
  const Model m = testing::two_phase_off_grid_model();
  Failing a(0), b(1);
  Data d = make_data(m, ExternalControllers{&a, &b});
  testing::run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kControllerFailed);
  EXPECT_EQ(d.phase, 1);
  EXPECT_EQ(d.step, 21);
  EXPECT_EQ(d.t, 0.0105);
  EXPECT_EQ(d.message, "controller 'failing' failed at t = 0.0105 s: returned a non-finite torque (nan, 0)");
  EXPECT_EQ(d.plant.tau[0], 0.1);  // phase a's last command stays applied
}

TEST(ControllerFailure, OnTheChainPlant) {
  // the chain at 10 kHz on dt = 1e-4: a command every step; the third, at step 2 (t = 2e-4 s), is NaN (the
  // messages write times in std::to_chars' shortest form: "2e-04")
  const Model m = compile(load_repo_scenario(
      "scenarios/chain/seq1.yaml", {"controller.kind=external", "phases[0].duration=0.01", "output.snapshots=[]"}));
  ASSERT_TRUE(m.is_chain);
  Failing law(3);
  Data d = make_data(m, ExternalControllers{&law});
  testing::run_all(m, d);
  ASSERT_EQ(d.status, RunStatus::kControllerFailed);
  EXPECT_EQ(d.step, 2);
  EXPECT_EQ(d.t, 0.0002);
  EXPECT_EQ(law.t[2], 0.0002);
  EXPECT_EQ(d.message, "controller 'failing' failed at t = 2e-04 s: returned a non-finite torque (nan, 0)");
  EXPECT_EQ(d.chain_input.torque[0], 0.1);  // the last command, not the NaN
  EXPECT_TRUE(d.chain.q.allFinite());
  // the chain's state is that of a run whose controller never fails, after 2 steps
  Failing never(0);
  Data ref = make_data(m, ExternalControllers{&never});
  for (int k = 0; k < 2; ++k) ASSERT_EQ(step(m, ref), RunStatus::kRunning);
  EXPECT_TRUE(d.chain.q == ref.chain.q);
  EXPECT_TRUE(d.chain.v == ref.chain.v);
}

}  // namespace
}  // namespace tentacle
