#pragma once
/// \file live_stream.hpp
/// The live side of the viewer: an observer of the run loop (sim/observer.hpp) that paces the run to the wall
/// clock, takes the page's commands and hands frames to the server's thread (view/view_server.hpp).
///
/// Pacing: the run goes at `speed` times real time (sleeping in on_step until the wall clock catches up with
/// t / speed, counted from the last start, resume or speed change), or as fast as it goes (`as_fast`). Pacing
/// changes only when steps happen, never the physics: the run directory equals `tentacle run`'s.
///
/// Commands (page -> server thread -> the run): pause, resume, step n (run n steps, then pause again), speed x
/// (0.01..100). submit() is called by the server's threads (a mutex among them); the run pops them without a lock
/// (a single-consumer ring) at every step. Every applied command is logged with the step index and time it took
/// effect at (commands_csv(): step,t,command,value; at most `max_commands`, the rest counted in dropped_commands())
/// and acknowledged through events().
///
/// Frames: at most `display_hz` times per second of wall time (and at the start, on every pause, each single step
/// and at the end) on_step evaluates the Monitor row and the shape and writes them into one of two preallocated
/// slots guarded by sequence counters (a seqlock over a double buffer); latest_frame() copies the newest complete
/// one on the server's thread. on_step allocates nothing, does no I/O and takes no lock besides the pacing sleep.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tentacle/rig/spsc_ring.hpp"
#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/observer.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::view {

struct LiveOptions {
  double speed = 1.0;        ///< wall pacing: speed x real time, 0.01..100
  bool as_fast = false;      ///< no pacing
  bool start_paused = false; ///< wait (paused at t = 0) for a resume or step from the page
  double display_hz = 30.0;  ///< frames handed to the server per second of wall time, > 0
  const std::atomic<bool>* stop = nullptr;  ///< true ends a pause (the run loop then stops the run)
  std::size_t max_commands = 65536;         ///< commands.csv rows kept (preallocated)
};

enum class CommandKind : std::uint8_t { kPause, kResume, kStep, kSpeed };
/// "pause", "resume", "step", "speed".
const char* command_name(CommandKind k);

struct Command {
  CommandKind kind = CommandKind::kPause;
  double value = 0.0;  ///< step: n (>= 1); speed: x; else 0
};

/// What the run tells the page besides frames.
struct LiveEvent {
  enum class Kind : std::uint8_t { kAck, kEnd } kind = Kind::kAck;
  CommandKind command = CommandKind::kPause;
  double value = 0.0;
  long long step = 0;
  double t = 0.0;
  RunStatus status = RunStatus::kRunning;  ///< kEnd: the run's status
};

/// A frame as copied out for the server (owns its arrays; reuse one to avoid allocating per copy).
struct LiveFrame {
  std::uint64_t number = 0;  ///< 1, 2, ... in the order published
  double t = 0.0;
  long long step = 0;
  int phase = 0;
  RunStatus status = RunStatus::kRunning;
  bool paused = false;
  double rtf = 0.0;           ///< simulated seconds per wall second since the run started
  std::vector<float> positions;  ///< P x 3
  std::vector<float> angles;     ///< P x 2
  std::vector<float> row;        ///< C (NaN: a column absent in this phase)
};

class LiveStream final : public RunObserver {
 public:
  /// `model` = compile(spec) (the model the run uses). Allocates everything here.
  LiveStream(const ScenarioSpec& spec, const Model& model, LiveOptions opts);
  ~LiveStream() override;
  LiveStream(const LiveStream&) = delete;
  LiveStream& operator=(const LiveStream&) = delete;

  /// The run's meta JSON (view/run_meta.hpp; status "running", frames.count 0).
  [[nodiscard]] const std::string& meta_json() const { return meta_; }
  [[nodiscard]] int points() const { return points_; }
  [[nodiscard]] int columns() const { return columns_; }

  // ---- the server's side (any thread) ----
  /// Queues a command for the run; false when the queue is full or the run has ended.
  bool submit(const Command& c);
  /// Copies the newest frame into `out` when its number is > `out.number`; false otherwise.
  bool latest_frame(LiveFrame& out) const;
  /// Pops the next event (single consumer: the server's broadcaster thread).
  bool pop_event(LiveEvent& out);
  [[nodiscard]] bool finished() const { return finished_.load(std::memory_order_acquire); }

  // ---- after the run ----
  /// "step,t,command,value\n" and a row per applied command.
  [[nodiscard]] std::string commands_csv() const;
  [[nodiscard]] std::uint64_t dropped_commands() const { return dropped_log_; }

  // ---- the run loop's side ----
  void on_start(const Model& m, const Data& d) override;
  void on_step(const Model& m, const Data& d) override;
  void on_finish(const Model& m, const Data& d, const RunSummary& summary) override;

 private:
  struct Slot;
  struct Logged {
    long long step;
    double t;
    CommandKind kind;
    double value;
  };
  void drain(const Data& d);
  void publish(const Model& m, const Data& d, RunStatus status);
  void wait_while_paused(const Model& m, const Data& d);
  void rebase(const Data& d);

  LiveOptions opts_;
  std::string meta_;
  int points_ = 0, columns_ = 0, phase_col_ = -1;
  Monitor monitor_;
  std::vector<double> row_;
  std::vector<char> present_;
  Eigen::Matrix<double, Eigen::Dynamic, 8> shape_;

  std::mutex submit_mutex_;  // among the server's producer threads only
  rig::SpscRing<Command> commands_;
  rig::SpscRing<LiveEvent> events_;
  std::vector<Logged> log_;  // reserved max_commands
  std::uint64_t dropped_log_ = 0;

  std::unique_ptr<Slot[]> slots_;
  std::atomic<std::uint64_t> published_{0};  // frame number of the newest complete slot (slot = number & 1)
  std::atomic<bool> finished_{false};

  bool paused_ = false;
  long long step_budget_ = 0;
  double speed_ = 1.0;
  double t_base_ = 0.0;
  std::chrono::steady_clock::time_point wall_base_, wall_start_, next_frame_;
};

}  // namespace tentacle::view
