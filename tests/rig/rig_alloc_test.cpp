// The rig runtime's loop allocates nothing (rig/control_runtime.hpp): the codec, the readings, the checks and the
// command on their own, and the whole loop of ControlRuntime::run against a link that counts the allocations made
// on the loop's thread between its calls.
#define TENTACLE_ALLOC_COUNTER_IMPLEMENTATION
#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "sim/sim_test_util.hpp"
#include "tentacle/rig/control_runtime.hpp"
#include "tentacle/rig/frame_mapping.hpp"
#include "tentacle/rig/packet.hpp"
#include "tentacle/rig/rig_scenario.hpp"
#include "tentacle/rig/sequence.hpp"

namespace tentacle::rig {
namespace {

struct RigSetup {
  std::shared_ptr<const Model> model;
  int period_steps = 0;
  RigLayout layout;
  SensorFrame frame;
};

RigSetup experiment(const std::vector<std::string>& sets) {
  ScenarioSpec spec = tentacle::testing::load_repo_scenario("scenarios/paper/experiment.yaml", sets);
  Diagnostics d;
  RigSetup s;
  s.period_steps = prepare_rig_scenario(spec, 0.0, d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  s.model = std::make_shared<const Model>(compile(spec));
  s.layout = rig_layout(*s.model);
  const Data data = make_data(*s.model);
  s.frame = make_sensor_frame(s.layout);
  sense_frame(*s.model, data, s.frame);
  return s;
}

// a lockstep rig in the test's thread: constant readings (the arm at rest at t = 0), one frame per instant of the
// schedule, time-stamped with the instant's time; it counts the loop thread's allocations between its calls
class CountingLink final : public RigLink {
 public:
  CountingLink(const RigSetup& s) : s_(s), frame_(s.frame) {
    const Model& m = *s.model;
    for (const PhaseModel& ph : m.phases)
      for (std::int64_t k = ph.first_step; k < ph.first_step + ph.n_steps; ++k)
        if (k % s.period_steps == 0 || k == ph.first_step) stamps_.push_back(std::llround(static_cast<double>(k) * m.spec.integrator.dt * 1e9));
  }
  std::string connect(const LinkInfo& hello, LinkInfo& rig, double) override {
    rig = hello;
    rig.mode = 1;  // lockstep
    return {};
  }
  bool send(const CommandFrame& c) noexcept override {
    ++counters_.sent;
    last_torque_ = c.torque[0];
    answered_ = std::max<std::size_t>(answered_, c.ack_sequence);
    if (window_ && c.ack_sequence == stamps_.size()) {  // the answer to the last frame: the loop's last period
      counted_ = window_->count();
      window_.reset();
    }
    return true;
  }
  bool receive(SensorFrame& f, std::int64_t) noexcept override {
    if (next_ == 3) window_.emplace();       // from the third frame on (the loop runs; the first phase designed)
    // lockstep: the next frame only once the last one was answered (a rig waits for its command)
    if (next_ >= stamps_.size() || answered_ < next_) return false;
    frame_.sequence = static_cast<std::uint32_t>(next_ + 1);
    frame_.timestamp_ns = stamps_[next_++];
    f = frame_;  // same sizes: no allocation
    ++counters_.accepted;
    return true;
  }
  [[nodiscard]] const LinkCounters& counters() const noexcept override { return counters_; }
  long counted_ = -1;
  double last_torque_ = 0.0;
  std::size_t next_ = 0, answered_ = 0;

 private:
  const RigSetup& s_;
  SensorFrame frame_;
  std::vector<std::int64_t> stamps_;
  std::optional<tentacle::testing::AllocWindow> window_;
  LinkCounters counters_;
};

// ControlRuntime needs a link; control_once never uses it
class NullLinkForAlloc final : public RigLink {
 public:
  std::string connect(const LinkInfo&, LinkInfo&, double) override { return "unused"; }
  bool send(const CommandFrame&) noexcept override { return true; }
  bool receive(SensorFrame&, std::int64_t) noexcept override { return false; }
  [[nodiscard]] const LinkCounters& counters() const noexcept override { return c_; }

 private:
  LinkCounters c_;
};

TEST(RigAlloc, TheCodecTheReadingsAndOnePeriodAllocateNothing) {
  const RigSetup s = experiment({});
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  SensorFrame f = make_sensor_frame(s.layout);
  CommandFrame c = make_command_frame(s.layout);
  FrameReader reader(*s.model);
  SequenceTracker tracker;
  NullLinkForAlloc link;
  RuntimeOptions o;
  o.realtime_scheduling = false;
  ControlRuntime rt(s.model, s.period_steps, link, o);
  rt.control_once(s.frame, c);  // designs the first phase: allocates, once
  tentacle::testing::AllocWindow w;
  for (std::int64_t k = 1; k < 50; ++k) {
    const std::size_t n = encode_sensor(s.frame, s.layout, buf);
    ASSERT_EQ(decode_sensor(std::span<const std::uint8_t>(buf.data(), n), s.layout, f), DecodeStatus::kOk);
    reader.read(f, static_cast<double>(k) * 1e-3, k);
    tracker.accept(static_cast<std::uint32_t>(k));
    rt.control_once(f, c);
    const std::size_t m = encode_command(c, s.layout, buf);
    ASSERT_EQ(decode_command(std::span<const std::uint8_t>(buf.data(), m), s.layout, c), DecodeStatus::kOk);
  }
  EXPECT_EQ(w.count(), 0);
  EXPECT_TRUE(std::isfinite(c.torque[0]));
  EXPECT_NE(c.torque[0], 0.0);  // the law ran (Theorem 2 on film 1 towards 1.4 rad/m from a straight arm)
}

TEST(RigAlloc, TheRuntimesLoopAllocatesNothing) {
  // three phases (a law, a held lock, a law): the loop's thread between the link's calls, phase changes included
  // (their designs run on the designer thread)
  const RigSetup s = experiment({"phases[0].duration=0.06", "phases[1].duration=0.02", "phases[2].duration=0.06",
                              "output.snapshots=[0.0]"});
  CountingLink link(s);
  RuntimeOptions o;
  o.realtime_scheduling = false;
  o.connect_timeout = 2.0;
  ControlRuntime rt(s.model, s.period_steps, link, o);
  const RuntimeOutcome out = rt.run({});
  EXPECT_EQ(out.instants, 140);
  EXPECT_EQ(out.status, "ok") << out.message;
  EXPECT_EQ(link.counted_, 0);
  EXPECT_NE(link.last_torque_, 0.0);
}

}  // namespace
}  // namespace tentacle::rig
