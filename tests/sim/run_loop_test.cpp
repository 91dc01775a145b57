// The public run loop (sim/run.hpp): the same states as stepping by hand, observers called in order,
// a stop request honoured at a step boundary, per-phase metrics at step resolution.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "sim/sim_test_util.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;

// Sequence 1, shortened
ScenarioSpec seq1(double duration = 0.5, std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"phases[0].duration=" + std::to_string(duration), "output.snapshots=[]"};
  o.insert(o.end(), extra.begin(), extra.end());
  return load_repo_scenario("scenarios/paper/seq1.yaml", o);
}

struct Recorder : RunObserver {
  int starts = 0, steps = 0, finishes = 0;
  std::vector<long long> step_index;
  RunStatus finish_status = RunStatus::kRunning;
  long long finish_steps = -1;
  void on_start(const Model&, const Data& d) override {
    ++starts;
    EXPECT_EQ(d.step, 0);
    EXPECT_EQ(steps, 0);
  }
  void on_step(const Model&, const Data& d) override {
    ++steps;
    step_index.push_back(d.step);
    EXPECT_EQ(finishes, 0);
  }
  void on_finish(const Model&, const Data& d, const RunSummary& s) override {
    ++finishes;
    finish_status = s.status;
    finish_steps = s.steps;
    EXPECT_EQ(d.step, s.steps);
  }
};

TEST(RunLoop, SameStatesAsSteppingByHand) {
  const Model m = compile(seq1());
  Data by_hand = make_data(m);
  testing::run_all(m, by_hand);
  Data looped = make_data(m);
  const RunSummary s = run(m, looped, {});
  ASSERT_EQ(s.status, RunStatus::kFinished);
  EXPECT_EQ(s.message, "ran to the end");
  EXPECT_EQ(s.steps, by_hand.step);
  EXPECT_EQ(s.steps, m.total_steps);
  EXPECT_EQ(s.t_end, by_hand.t);
  for (int ch = 0; ch < 2; ++ch) {
    EXPECT_TRUE(looped.plant.w[ch] == by_hand.plant.w[ch]) << "channel " << ch;  // bit for bit
    EXPECT_TRUE(looped.plant.v[ch] == by_hand.plant.v[ch]) << "channel " << ch;
  }
}

TEST(RunLoop, ObserversAreCalledInOrderOncePerStep) {
  const Model m = compile(seq1(0.1));
  Data d = make_data(m);
  Recorder a, b;
  RunObserver* obs[] = {&a, &b};
  const RunSummary s = run(m, d, obs);
  for (const Recorder* r : {&a, &b}) {
    EXPECT_EQ(r->starts, 1);
    EXPECT_EQ(r->finishes, 1);
    EXPECT_EQ(r->steps, m.total_steps);
    ASSERT_EQ(r->step_index.size(), static_cast<std::size_t>(m.total_steps));
    for (std::size_t i = 0; i < r->step_index.size(); ++i) EXPECT_EQ(r->step_index[i], static_cast<long long>(i) + 1);
    EXPECT_EQ(r->finish_status, RunStatus::kFinished);
    EXPECT_EQ(r->finish_steps, s.steps);
  }
}

// an observer that raises the stop flag after a given step, as a signal handler would
struct StopAt : RunObserver {
  std::atomic<bool>& flag;
  long long at;
  StopAt(std::atomic<bool>& f, long long k) : flag(f), at(k) {}
  void on_step(const Model&, const Data& d) override {
    if (d.step == at) flag.store(true);
  }
};

TEST(RunLoop, StopRequestEndsAtAStepBoundary) {
  const Model m = compile(seq1(0.5));
  std::atomic<bool> stop{false};
  StopAt stopper(stop, 123);
  Recorder rec;
  RunObserver* obs[] = {&stopper, &rec};
  Data d = make_data(m);
  RunControl ctl;
  ctl.stop = &stop;
  const RunSummary s = run(m, d, obs, ctl);
  EXPECT_EQ(s.status, RunStatus::kInterrupted);
  EXPECT_EQ(d.status, RunStatus::kInterrupted);
  EXPECT_EQ(s.steps, 123);
  EXPECT_DOUBLE_EQ(s.t_end, 123 * m.spec.integrator.dt);
  EXPECT_EQ(s.message, "interrupted at t = 0.123 s");
  EXPECT_EQ(rec.finishes, 1);
  EXPECT_EQ(rec.finish_status, RunStatus::kInterrupted);
  // the state is the one reached by 123 steps by hand
  Data ref = make_data(m);
  for (int k = 0; k < 123; ++k) step(m, ref);
  EXPECT_TRUE(d.plant.w[0] == ref.plant.w[0]);
  // a flag already set before the first step: no step at all
  Data d0 = make_data(m);
  const RunSummary s0 = run(m, d0, {}, ctl);
  EXPECT_EQ(s0.status, RunStatus::kInterrupted);
  EXPECT_EQ(s0.steps, 0);
}

TEST(RunLoop, ProgressCallbackIsCalledEvery1024Steps) {
  const Model m = compile(seq1(4.5, {"integrator.dt=1e-3"}));
  Data d = make_data(m);
  RunControl ctl;
  ctl.progress_after_seconds = 0.0;
  ctl.progress_every_seconds = 0.0;
  std::vector<double> times;
  ctl.progress = [&](double t, double t_end) {
    times.push_back(t);
    EXPECT_EQ(t_end, m.t_end);
  };
  run(m, d, {}, ctl);
  // checked at steps 1024, 2048, 3072, 4096 (4500 steps)
  ASSERT_EQ(times.size(), 4u);
  EXPECT_DOUBLE_EQ(times[0], 1.024);
  EXPECT_DOUBLE_EQ(times[3], 4.096);
}

// The metrics at step resolution, against the error and torque recorded by hand after every step
// (testing::wsv_error computes omega~^d - omega~ from the state directly).
TEST(RunLoop, PhaseMetricsAtStepResolution) {
  const Model m = compile(seq1(2.0, {"output.sample_every=0.05"}));
  Data d = make_data(m);
  std::vector<std::pair<double, double>> e{{0.0, testing::wsv_error(m, d)}};
  double peak = std::abs(applied_torque(m, d)[0]);
  testing::run_all(m, d, [&](const Data& x) {
    e.emplace_back(x.t, testing::wsv_error(m, x));
    peak = std::max(peak, std::abs(applied_torque(m, x)[0]));
  });
  Data d2 = make_data(m);
  const RunSummary s = run(m, d2, {});
  ASSERT_EQ(s.phases.size(), 1u);
  const PhaseMetrics& p = s.phases[0];
  ASSERT_TRUE(p.has_error);
  EXPECT_EQ(p.phase, m.phases[0].spec.name);
  EXPECT_EQ(p.error, "wsv_err_theta");
  EXPECT_EQ(p.initial_error, e.front().second);
  EXPECT_EQ(p.final_error, e.back().second);
  EXPECT_EQ(p.peak_abs_tau_theta, peak);
  const double e0 = e.front().second, ef = e.back().second;
  double last = 0.0;
  for (const auto& [t, v] : e)
    if (std::abs(v - ef) > 0.02 * std::abs(e0 - ef)) last = t;
  EXPECT_EQ(p.settling_time_2pct, last);
  // at step resolution the settling time is not a multiple of output.sample_every (0.05 s), and it agrees
  // with the exponential decay e0 exp(-2.51 t) of Sequence 1 (spec §8) to within a few steps
  EXPECT_NE(std::fmod(last, 0.05), 0.0);
  EXPECT_NEAR(last, -std::log(0.02 + 0.98 * ef / e0) / 2.51, 0.02);
}

}  // namespace
}  // namespace tentacle
