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
/// (0.01..100) pace the run; target (kappa_theta, kappa_q), push (fx, fy, fz), lock k, unlock k change its physics
/// (sim/perturbation.hpp: set_target, set_tip_force, set_segment_lock). submit() is called by the server's threads
/// (a mutex among them); the run pops them without a lock (a single-consumer ring) at every step. Physics commands
/// need LiveOptions::physics and the stream passed as the run's PerturbationSource (RunOptions::perturbation): the
/// stream queues them in on_step (it sees const Data) and applies them in apply(), which the run loop calls right
/// after the observers, so a command popped at step k changes the state after step k and takes effect in step
/// k + 1; while paused, a physics command ends on_step's wait, apply() applies it and waits on (the page sees the
/// new frame). Every applied command is logged with the step index and time it took effect at (commands_csv():
/// step,t,command,value; at most `max_commands`, the rest counted in dropped_commands()) and acknowledged through
/// events(); a physics command that cannot apply (perturbation's PerturbResult) is an error event with its message,
/// not logged. Replaying the physics rows at their steps (view/command_log.hpp) reproduces the run exactly.
///
/// Frames: at most `display_hz` times per second of wall time (and at the start, on every pause, each single step
/// and at the end) on_step evaluates the Monitor row and the shape and writes them into one of two preallocated
/// slots guarded by sequence counters (a seqlock over a double buffer); latest_frame() copies the newest complete
/// one on the server's thread. on_step allocates nothing (but the message of a command it refuses), does no I/O and
/// takes no lock besides the pacing sleep; apply() allocates only for a target (the redesign) or a refusal.

#include <array>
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
#include "tentacle/sim/perturbation.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::view {

struct LiveOptions {
  double speed = 1.0;        ///< wall pacing: speed x real time, 0.01..100
  bool as_fast = false;      ///< no pacing
  bool start_paused = false; ///< wait (paused at t = 0) for a resume or step from the page
  double display_hz = 30.0;  ///< frames handed to the server per second of wall time, > 0
  const std::atomic<bool>* stop = nullptr;  ///< true ends a pause (the run loop then stops the run)
  std::size_t max_commands = 65536;         ///< commands.csv rows kept (preallocated)
  /// Send the page "end" from on_finish (true), or only when announce_end() is called (false: the CLI calls it
  /// once the run directory is published and commands.csv written, so a page that reads them on "end" finds them).
  bool end_on_finish = true;
  /// Accept the physics commands (target, push, lock, unlock): the caller passes this stream as the run's
  /// PerturbationSource (RunOptions::perturbation). false: they get an error back.
  bool physics = false;
};

enum class CommandKind : std::uint8_t { kPause, kResume, kStep, kSpeed, kTarget, kPush, kLock, kUnlock };
/// "pause", "resume", "step", "speed", "target", "push", "lock", "unlock".
const char* command_name(CommandKind k);
/// target, push, lock, unlock: the commands that change the physics (and are replayed).
inline bool is_physics(CommandKind k) { return k >= CommandKind::kTarget; }

struct Command {
  CommandKind kind = CommandKind::kPause;
  double value = 0.0;  ///< step: n (>= 1); speed: x; lock, unlock: the 1-based segment; else 0
  std::array<double, 3> vec{0.0, 0.0, 0.0};  ///< target: (kappa_theta, kappa_q, 0) rad/m; push: force, world, N
};

/// Applies a physics command to the run (sim/perturbation.hpp); pacing commands are no-ops (ok). No allocation
/// for push, lock and unlock when they apply; target redesigns (allocates).
PerturbResult apply_physics(const Model& m, Data& d, const Command& c);

/// What the run tells the page besides frames.
struct LiveEvent {
  enum class Kind : std::uint8_t { kAck, kEnd, kRefused } kind = Kind::kAck;
  CommandKind command = CommandKind::kPause;
  double value = 0.0;
  std::array<double, 3> vec{0.0, 0.0, 0.0};
  long long step = 0;
  double t = 0.0;
  RunStatus status = RunStatus::kRunning;  ///< kEnd: the run's status
  std::array<char, 240> message{};        ///< kRefused: why (NUL-terminated, truncated)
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

class LiveStream final : public RunObserver, public PerturbationSource {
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
  /// Sends "end" (once; after on_finish, from the thread that ran the run). Done by on_finish itself unless
  /// LiveOptions::end_on_finish is false.
  void announce_end();

  // ---- after the run ----
  /// "step,t,command,value\n" and a row per applied command; value: step n, speed x, lock/unlock the segment,
  /// target "kappa_theta kappa_q", push "fx fy fz" (space-separated, shortest round-trip numbers), else empty.
  [[nodiscard]] std::string commands_csv() const;
  [[nodiscard]] std::uint64_t dropped_commands() const { return dropped_log_; }

  // ---- the run loop's side ----
  void on_start(const Model& m, const Data& d) override;
  void on_step(const Model& m, const Data& d) override;
  void on_finish(const Model& m, const Data& d, const RunSummary& summary) override;
  /// Applies the physics commands queued since the last call (logged, acknowledged or refused), then, while paused,
  /// waits on as on_step does. No allocation for push, lock and unlock.
  void apply(const Model& m, Data& d) override;

 private:
  struct Slot;
  struct Logged {
    long long step;
    double t;
    CommandKind kind;
    double value;
    std::array<double, 3> vec;
  };
  void drain(const Data& d);
  void log_and_ack(const Data& d, const Command& c);
  void refuse(const Data& d, const Command& c, const std::string& why);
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
  std::vector<Command> pending_;  // physics commands popped, not yet applied (reserved)
  std::uint64_t dropped_log_ = 0;

  std::unique_ptr<Slot[]> slots_;
  std::atomic<std::uint64_t> published_{0};  // frame number of the newest complete slot (slot = number & 1)
  std::atomic<bool> finished_{false};
  LiveEvent end_{};
  bool end_sent_ = false;

  bool paused_ = false;
  long long step_budget_ = 0;
  double speed_ = 1.0;
  double t_base_ = 0.0;
  std::chrono::steady_clock::time_point wall_base_, wall_start_, next_frame_;
};

}  // namespace tentacle::view
