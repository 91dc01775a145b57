#include "tentacle/view/live_stream.hpp"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>
#include <thread>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/sim/run.hpp"
#include "tentacle/view/run_meta.hpp"

namespace tentacle::view {

using Clock = std::chrono::steady_clock;

const char* command_name(CommandKind k) {
  switch (k) {
    case CommandKind::kPause: return "pause";
    case CommandKind::kResume: return "resume";
    case CommandKind::kStep: return "step";
    case CommandKind::kSpeed: return "speed";
    case CommandKind::kTarget: return "target";
    case CommandKind::kPush: return "push";
    case CommandKind::kLock: return "lock";
    case CommandKind::kUnlock: return "unlock";
  }
  return "pause";
}

PerturbResult apply_physics(const Model& m, Data& d, const Command& c) {
  switch (c.kind) {
    case CommandKind::kTarget: return set_target(m, d, Channels{c.vec[0], c.vec[1]});
    case CommandKind::kPush: return set_tip_force(m, d, Eigen::Vector3d(c.vec[0], c.vec[1], c.vec[2]));
    case CommandKind::kLock:
    case CommandKind::kUnlock: {
      const double k = c.value;
      if (!(k >= 1.0 && k <= 1e6) || k != std::floor(k))
        return {false, std::string(command_name(c.kind)) + ": segment must be an integer >= 1, got " + format_number(k)};
      return set_segment_lock(m, d, static_cast<int>(k), c.kind == CommandKind::kLock);
    }
    default: return {};
  }
}

/// One frame slot of the seqlock: `seq` odd while the run writes it.
struct LiveStream::Slot {
  std::atomic<std::uint64_t> seq{0};
  std::uint64_t number = 0;
  double t = 0.0;
  long long step = 0;
  int phase = 0;
  RunStatus status = RunStatus::kRunning;
  bool paused = false;
  double rtf = 0.0;
  std::unique_ptr<float[]> data;  // positions (3P), angles (2P), row (C)
};

LiveStream::LiveStream(const ScenarioSpec& spec, const Model& model, LiveOptions opts)
    : opts_(opts), monitor_(model), commands_(256), events_(1024), slots_(std::make_unique<Slot[]>(2)) {
  columns_ = static_cast<int>(monitor_.names().size());
  for (int i = 0; i < columns_; ++i)
    if (monitor_.names()[static_cast<std::size_t>(i)] == "phase") phase_col_ = i;
  row_.assign(static_cast<std::size_t>(columns_), 0.0);
  present_.assign(static_cast<std::size_t>(columns_), 0);
  // the shape's size: one evaluation on fresh data
  {
    Data d = make_data(model);
    monitor_.shape(model, d, shape_);
    points_ = static_cast<int>(shape_.rows());
  }
  const std::size_t n = static_cast<std::size_t>(5 * points_ + columns_);
  for (int i = 0; i < 2; ++i) slots_[i].data = std::make_unique<float[]>(n);
  log_.reserve(opts_.max_commands);
  pending_.reserve(256);
  speed_ = opts_.speed;
  paused_ = opts_.start_paused;
  RunFacts facts;
  facts.series = monitor_.names();
  facts.points = points_;
  double total = 0.0;
  for (const PhaseSpec& p : spec.phases) total += p.duration;
  facts.t_end = total;
  meta_ = run_meta_json(spec, facts);
}

LiveStream::~LiveStream() = default;

bool LiveStream::submit(const Command& c) {
  if (finished()) return false;
  std::lock_guard<std::mutex> lock(submit_mutex_);
  return commands_.push(c);
}

bool LiveStream::pop_event(LiveEvent& out) { return events_.pop(out); }

bool LiveStream::latest_frame(LiveFrame& out) const {
  for (int attempt = 0; attempt < 64; ++attempt) {
    const std::uint64_t number = published_.load(std::memory_order_acquire);
    if (number == 0 || number <= out.number) return false;
    const Slot& s = slots_[number & 1];
    const std::uint64_t s1 = s.seq.load(std::memory_order_acquire);
    if (s1 & 1) continue;
    out.t = s.t;
    out.step = s.step;
    out.phase = s.phase;
    out.status = s.status;
    out.paused = s.paused;
    out.rtf = s.rtf;
    const std::size_t P = static_cast<std::size_t>(points_), C = static_cast<std::size_t>(columns_);
    out.positions.resize(3 * P);
    out.angles.resize(2 * P);
    out.row.resize(C);
    std::memcpy(out.positions.data(), s.data.get(), 3 * P * sizeof(float));
    std::memcpy(out.angles.data(), s.data.get() + 3 * P, 2 * P * sizeof(float));
    std::memcpy(out.row.data(), s.data.get() + 5 * P, C * sizeof(float));
    const std::uint64_t slot_number = s.number;
    std::atomic_thread_fence(std::memory_order_acquire);
    if (s.seq.load(std::memory_order_relaxed) != s1 || slot_number != number) continue;
    out.number = number;
    return true;
  }
  return false;
}

void LiveStream::publish(const Model& m, const Data& d, RunStatus status) {
  const std::uint64_t number = published_.load(std::memory_order_relaxed) + 1;
  Slot& s = slots_[number & 1];
  monitor_.evaluate(m, d, row_, present_);
  monitor_.shape(m, d, shape_);
  const std::uint64_t seq = s.seq.load(std::memory_order_relaxed);
  s.seq.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  s.number = number;
  s.t = d.t;
  s.step = static_cast<long long>(d.step);
  s.phase = d.phase < 0 ? 0 : d.phase;
  s.status = status;
  s.paused = paused_;
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  s.rtf = wall > 0.0 ? d.t / wall : 0.0;
  float* p = s.data.get();
  const Eigen::Index P = shape_.rows();
  for (Eigen::Index i = 0; i < P; ++i) {
    // shape columns: s, theta, q, x, y, z, kappa_theta, kappa_q
    p[3 * i] = static_cast<float>(shape_(i, 3));
    p[3 * i + 1] = static_cast<float>(shape_(i, 4));
    p[3 * i + 2] = static_cast<float>(shape_(i, 5));
    p[3 * P + 2 * i] = static_cast<float>(shape_(i, 1));
    p[3 * P + 2 * i + 1] = static_cast<float>(shape_(i, 2));
  }
  for (int c = 0; c < columns_; ++c)
    p[5 * P + c] = present_[static_cast<std::size_t>(c)] ? static_cast<float>(row_[static_cast<std::size_t>(c)])
                                                         : std::numeric_limits<float>::quiet_NaN();
  s.seq.store(seq + 2, std::memory_order_release);
  published_.store(number, std::memory_order_release);
  next_frame_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / opts_.display_hz));
}

void LiveStream::rebase(const Data& d) {
  t_base_ = d.t;
  wall_base_ = Clock::now();
}

void LiveStream::drain(const Data& d) {
  Command c;
  while (commands_.pop(c)) {
    if (is_physics(c.kind)) {
      if (!opts_.physics) refuse(d, c, std::string(command_name(c.kind)) + ": this run takes no physics commands");
      else if (pending_.size() < pending_.capacity()) pending_.push_back(c);
      else refuse(d, c, "the command queue is full: try again");
      continue;
    }
    switch (c.kind) {
      case CommandKind::kPause: paused_ = true; step_budget_ = 0; break;
      case CommandKind::kResume:
        paused_ = false;
        step_budget_ = 0;
        rebase(d);
        break;
      case CommandKind::kStep:
        paused_ = true;
        step_budget_ += static_cast<long long>(c.value);
        break;
      case CommandKind::kSpeed:
        speed_ = c.value;
        rebase(d);
        break;
      default: break;
    }
    log_and_ack(d, c);
  }
}

namespace {
// the event telling the page what became of command c at the data's step
LiveEvent command_event(LiveEvent::Kind kind, const Data& d, const Command& c) {
  LiveEvent e;
  e.kind = kind;
  e.command = c.kind;
  e.value = c.value;
  e.vec = c.vec;
  e.step = static_cast<long long>(d.step);
  e.t = d.t;
  return e;
}
}  // namespace

void LiveStream::log_and_ack(const Data& d, const Command& c) {
  if (log_.size() < log_.capacity()) log_.push_back({static_cast<long long>(d.step), d.t, c.kind, c.value, c.vec});
  else ++dropped_log_;
  events_.push(command_event(LiveEvent::Kind::kAck, d, c));
}

void LiveStream::refuse(const Data& d, const Command& c, const std::string& why) {
  LiveEvent e = command_event(LiveEvent::Kind::kRefused, d, c);
  const std::size_t n = std::min(why.size(), e.message.size() - 1);
  std::memcpy(e.message.data(), why.data(), n);
  e.message[n] = '\0';
  events_.push(e);
}

void LiveStream::apply(const Model& m, Data& d) {
  for (;;) {
    if (pending_.empty()) return;
    for (const Command& c : pending_) {
      const PerturbResult r = apply_physics(m, d, c);
      if (r.ok) log_and_ack(d, c);
      else refuse(d, c, r.message);
    }
    pending_.clear();
    if (!(paused_ && step_budget_ == 0)) return;
    wait_while_paused(m, d);  // paused: show the changed state and wait on (returns at once for a new physics command)
  }
}

void LiveStream::wait_while_paused(const Model& m, const Data& d) {
  publish(m, d, RunStatus::kRunning);
  while (paused_ && step_budget_ == 0 && pending_.empty()) {
    if (opts_.stop != nullptr && opts_.stop->load(std::memory_order_relaxed)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const bool was_paused = paused_;
    drain(d);
    if (was_paused && paused_ && step_budget_ == 0 && Clock::now() >= next_frame_) publish(m, d, RunStatus::kRunning);
  }
  rebase(d);
}

void LiveStream::on_start(const Model& m, const Data& d) {
  wall_start_ = Clock::now();
  rebase(d);
  drain(d);
  if (paused_) wait_while_paused(m, d);
  else publish(m, d, RunStatus::kRunning);
}

void LiveStream::on_step(const Model& m, const Data& d) {
  if (paused_ && step_budget_ > 0) --step_budget_;  // the step just taken was one of those asked for
  drain(d);
  if (paused_) {
    if (step_budget_ == 0) {
      wait_while_paused(m, d);
      return;
    }
    publish(m, d, RunStatus::kRunning);  // every single step is shown
    return;
  }
  if (!opts_.as_fast && speed_ > 0.0) {
    const auto due = wall_base_ + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>((d.t - t_base_) / speed_));
    if (due > Clock::now()) std::this_thread::sleep_until(due);
  }
  if (Clock::now() >= next_frame_) publish(m, d, RunStatus::kRunning);
}

void LiveStream::on_finish(const Model& m, const Data& d, const RunSummary& summary) {
  drain(d);
  for (const Command& c : pending_) refuse(d, c, std::string(command_name(c.kind)) + ": the run has ended");
  pending_.clear();
  paused_ = false;
  publish(m, d, summary.status);
  end_.kind = LiveEvent::Kind::kEnd;
  end_.status = summary.status;
  end_.t = summary.t_end;
  end_.step = summary.steps;
  finished_.store(true, std::memory_order_release);
  if (opts_.end_on_finish) announce_end();
}

void LiveStream::announce_end() {
  if (!finished() || end_sent_) return;
  end_sent_ = true;
  events_.push(end_);
}

std::string LiveStream::commands_csv() const {
  std::string out = "step,t,command,value\n";
  for (const Logged& l : log_) {
    std::string value;
    switch (l.kind) {
      case CommandKind::kStep:
      case CommandKind::kSpeed:
      case CommandKind::kLock:
      case CommandKind::kUnlock: value = format_number(l.value); break;
      case CommandKind::kTarget: value = format_number(l.vec[0]) + " " + format_number(l.vec[1]); break;
      case CommandKind::kPush:
        value = format_number(l.vec[0]) + " " + format_number(l.vec[1]) + " " + format_number(l.vec[2]);
        break;
      default: break;
    }
    out += std::to_string(l.step) + "," + format_number(l.t) + "," + command_name(l.kind) + "," + value + "\n";
  }
  return out;
}

}  // namespace tentacle::view
