// The live stream's on_step allocates nothing: pacing, commands (speed, step n, resume from another thread), the
// command log and a frame published at every step, on a real model and data.
#define TENTACLE_ALLOC_COUNTER_IMPLEMENTATION
#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/view/live_stream.hpp"

namespace tentacle::test {
namespace {

TEST(LiveStreamAlloc, OnStepAllocatesNothing) {
  Diagnostics diags;
  const ScenarioSpec spec = parse_scenario(default_scenario_yaml(), {"phases[0].duration=0.1", "output.snapshots=[0.0]"}, diags);
  ASSERT_TRUE(diags.ok()) << diags.to_string();
  const Model model = compile(spec);
  Data data = make_data(model);
  view::LiveOptions lo;
  lo.as_fast = true;
  lo.display_hz = 1.0e9;  // a frame at every step
  view::LiveStream live(spec, model, lo);
  live.on_start(model, data);
  view::LiveFrame frame;
  ASSERT_TRUE(live.latest_frame(frame));
  long allocations = 0;
  std::thread resumer;
  for (int k = 0; k < 60 && data.status == RunStatus::kRunning; ++k) {
    // a command submitted before step k+1 takes effect in that step's on_step
    if (k == 10) ASSERT_TRUE(live.submit({view::CommandKind::kSpeed, 3.0}));
    if (k == 20) ASSERT_TRUE(live.submit({view::CommandKind::kStep, 2.0}));  // two steps, then paused
    if (k == 21)  // released from another thread while on_step waits paused
      resumer = std::thread([&live] {
        view::LiveFrame f;  // waits for the pause after the two steps (step 23), then resumes
        while (!(live.latest_frame(f) && f.paused && f.step == 23))
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        live.submit({view::CommandKind::kResume, 0.0});
      });
    step(model, data);
    testing::AllocWindow w;
    live.on_step(model, data);
    allocations += w.count();
  }
  resumer.join();
  EXPECT_EQ(allocations, 0);
  ASSERT_TRUE(live.latest_frame(frame));
  EXPECT_EQ(frame.step, 60);
  view::LiveEvent e;
  int acks = 0;
  while (live.pop_event(e)) acks += e.kind == view::LiveEvent::Kind::kAck;
  EXPECT_EQ(acks, 3);
  EXPECT_EQ(live.commands_csv(), "step,t,command,value\n11,0.011,speed,3\n21,0.021,step,2\n23,0.023,resume,\n");
}

TEST(LiveStreamAlloc, PushAndLockApplyWithoutAllocating) {
  // a chain run (locks apply there): on_step, apply() with push, lock and unlock, and the steps under them
  Diagnostics diags;
  const ScenarioSpec spec = load_scenario_file(std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/experiment.yaml",
                                               {"phases[0].duration=0.06", "phases[1].duration=0.01",
                                                "phases[2].duration=0.01", "output.snapshots=[0.0]"},
                                               diags);
  ASSERT_TRUE(diags.ok()) << diags.to_string();
  const Model model = compile(spec);
  Data data = make_data(model);
  view::LiveOptions lo;
  lo.as_fast = true;
  lo.physics = true;
  lo.display_hz = 1.0e9;
  view::LiveStream live(spec, model, lo);
  live.on_start(model, data);
  live.apply(model, data);
  long allocations = 0;
  for (int k = 0; k < 50 && data.status == RunStatus::kRunning; ++k) {
    view::Command c;
    if (k % 10 == 1) c = {view::CommandKind::kPush, 0.0, {0.0, 0.0, -0.01 * k}};
    if (k % 10 == 4) c = {view::CommandKind::kUnlock, 2.0};
    if (k % 10 == 7) c = {view::CommandKind::kLock, 2.0};
    if (k % 10 == 1 || k % 10 == 4 || k % 10 == 7) ASSERT_TRUE(live.submit(c));
    testing::AllocWindow w;
    step(model, data);
    live.on_step(model, data);
    live.apply(model, data);
    allocations += w.count();
  }
  EXPECT_EQ(data.status, RunStatus::kRunning) << data.message;
  EXPECT_EQ(allocations, 0);
  view::LiveEvent e;
  int acks = 0;
  while (live.pop_event(e)) acks += e.kind == view::LiveEvent::Kind::kAck;
  EXPECT_EQ(acks, 15);
}

}  // namespace
}  // namespace tentacle::test
