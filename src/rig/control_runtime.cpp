#include "tentacle/rig/control_runtime.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "tentacle/control/phase_controller.hpp"
#include "tentacle/io/checked_file.hpp"
#include "tentacle/io/output_directory.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/rig/frame_mapping.hpp"
#include "tentacle/rig/realtime.hpp"
#include "tentacle/rig/sequence.hpp"
#include "tentacle/rig/spsc_ring.hpp"
#include "tentacle/rig/timing_stats.hpp"

namespace tentacle::rig {

const char* to_string(SafeCause c) {
  switch (c) {
    case SafeCause::kNoFrame: return "no_frame";
    case SafeCause::kCorrupt: return "corrupt_frame";
    case SafeCause::kOutOfOrder: return "out_of_order_frame";
    case SafeCause::kStale: return "stale_frame";
    case SafeCause::kDeadlines: return "missed_deadlines";
    case SafeCause::kStuck: return "stuck_sensor";
    case SafeCause::kSpike: return "sensor_spike";
    case SafeCause::kMotorSaturated: return "motor_saturated";
    case SafeCause::kDesignFailed: return "design_failed";
    case SafeCause::kControllerFailed: return "controller_failed";
    case SafeCause::kRigSafe: return "rig_safe";
    case SafeCause::kInterrupted: return "interrupted";
    case SafeCause::kResumed: return "resumed";
  }
  return "unknown";
}

namespace {

constexpr const char* kCh[2] = {"theta", "q"};
constexpr std::size_t kMaxEvents = 4096;  // the safety log's capacity (preallocated); later events are counted only
constexpr std::size_t kSendSlots = 1024;  // send times kept for the round trip, by command sequence

TimingSummary summarise(const TimingStats& s) {
  TimingSummary t;
  t.count = s.count();
  t.p50 = s.quantile(0.5);
  t.p99 = s.quantile(0.99);
  t.max = static_cast<double>(s.max());
  t.mean = s.mean();
  return t;
}

nlohmann::json to_json(const TimingSummary& t) {
  return {{"count", t.count}, {"p50_ns", t.p50}, {"p99_ns", t.p99}, {"max_ns", t.max}, {"mean_ns", t.mean}};
}

// shortest round-trip text, as the offline writer (io/run_writer.cpp); NaN: an empty cell
void put_cell(fmt::memory_buffer& b, double x) {
  if (std::isfinite(x)) fmt::format_to(std::back_inserter(b), FMT_COMPILE("{}"), x);
}

}  // namespace

struct ControlRuntime::Impl {
  std::shared_ptr<const Model> model_ptr;
  const Model& m;
  int period_steps;
  RigLink& link;
  RuntimeOptions opts;
  RigLayout layout;
  double dt;
  std::int64_t period_ns;
  // the instants: steps and phases (the offline run's: k % period == 0 and each phase's first step)
  std::vector<std::int64_t> steps;
  std::vector<int> phase_of;
  FrameReader reader;
  SensorFrame frame, incoming, previous;
  bool have_previous = false;
  CommandFrame cmd;
  SequenceTracker tracker;
  // the law of the current phase, and the designer thread's next one (swapped in when ready)
  PhaseController pc, designed;
  int phase = -1;
  bool design_pending = false, design_ok = true;
  std::array<Eigen::VectorXd, 2> job_angles;
  int job_phase = -1;
  std::atomic<int> job_seq{0}, done_seq{0};
  std::atomic<bool> job_ok{false}, quit{false};
  std::thread designer;
  // state of the loop
  bool safe = false;
  int good_streak = 0, missing = 0, consecutive_misses = 0, stuck_count = 0, saturated_count = 0;
  std::uint64_t rejected_seen = 0;
  bool out_of_order_seen = false, stale_seen = false;
  Channels last_tau{0.0, 0.0}, hold_tau{0.0, 0.0};
  double current_limit = 0.0;
  std::array<std::int64_t, kSendSlots> send_ns{};
  std::array<std::uint32_t, kSendSlots> send_seq{};
  std::array<std::array<double, 2>, kSendSlots> send_current{};  // the set-points sent, by command sequence
  TimingStats jitter, compute, rtt;
  std::vector<SafetyEvent> events;
  std::uint64_t events_dropped = 0;
  RuntimeOutcome out;
  // records: rows in a preallocated pool, their indices through two rings (loop -> writer, writer -> loop)
  std::vector<std::string> names, timing_names;
  std::size_t width = 0;
  std::vector<double> pool;
  std::unique_ptr<SpscRing<std::uint32_t>> filled, free_rows;
  std::atomic<bool> writer_done{false};
  std::uint64_t records_dropped = 0;
  // column offsets
  std::size_t c_tau = 0, c_cur = 0, c_pcmd = 0, c_y = 0, c_yr = 0, c_km = 0, c_film = 0, c_curm = 0, c_pm = 0,
              c_pos = 0, c_timing = 0;

  Impl(std::shared_ptr<const Model> mp, int ps, RigLink& l, RuntimeOptions o)
      : model_ptr(std::move(mp)), m(*model_ptr), period_steps(ps), link(l), opts(o), layout(rig_layout(m)),
        dt(m.spec.integrator.dt), period_ns(std::llround(ps * dt * 1e9)), reader(m), frame(make_sensor_frame(layout)),
        incoming(make_sensor_frame(layout)), previous(make_sensor_frame(layout)), cmd(make_command_frame(layout)) {
    for (const PhaseModel& ph : m.phases)
      for (std::int64_t k = ph.first_step; k < ph.first_step + ph.n_steps; ++k)
        if (k % period_steps == 0 || k == ph.first_step) {
          steps.push_back(k);
          phase_of.push_back(static_cast<int>(&ph - m.phases.data()));
        }
    for (int ch = 0; ch < 2; ++ch) job_angles[ch] = queued_angles[ch] = Eigen::VectorXd::Zero(layout.n_links);
    safe_pressure.assign(static_cast<std::size_t>(layout.n_segments), 0.0);
    // before the first command, the first phase's pressures (what a safe command then holds)
    if (m.is_chain && !m.phases.empty())
      for (std::size_t k = 0; k < cmd.pressure.size(); ++k) cmd.pressure[k] = m.phases[0].pressures[k];
    // the motor's limit, tightened by rig.current_limit; without a motor only rig.current_limit (the torque it
    // would give through the motor spec's gearing bounds the command)
    const bool motor = m.is_chain && m.chain.spec.actuator == ChainActuator::kTendonMotor;
    current_limit = motor ? m.chain.spec.motor.current_limit : 0.0;
    if (m.spec.rig.current_limit > 0.0)
      current_limit = motor ? std::min(current_limit, m.spec.rig.current_limit) : m.spec.rig.current_limit;
    events.reserve(kMaxEvents);
    build_columns();
    designer = std::thread([this] { design_loop(); });
  }

  ~Impl() {
    quit = true;
    job_seq.fetch_add(1);
    job_seq.notify_one();
    if (designer.joinable()) designer.join();
  }

  void build_columns() {
    const int nc = layout.n_channels;
    names = {"t", "phase", "fresh", "frame_seq", "rig_time", "cmd_seq", "safe"};
    const auto per_ch = [&](const std::string& base) {
      for (int ch = 0; ch < nc; ++ch) names.push_back(base + "_" + kCh[ch]);
    };
    c_tau = names.size();
    per_ch("tau_cmd");
    c_cur = names.size();
    per_ch("current_cmd");
    c_pcmd = names.size();
    for (int k = 0; k < layout.n_segments; ++k) names.push_back("pressure_cmd" + std::to_string(k));
    c_y = names.size();
    for (int i = 0; i < layout.n_sensors; ++i) per_ch("y" + std::to_string(i));
    c_yr = names.size();
    for (int i = 0; i < layout.n_sensors; ++i) per_ch("yrate" + std::to_string(i));
    c_km = names.size();
    if (layout.has_tip) {
      per_ch("kappa_m");
      per_ch("kappa_m_rate");
    }
    c_film = names.size();
    for (int f = 0; f < layout.n_films; ++f)
      for (const char* c : {"_kappa", "_kappa_rate", "_counts"}) names.push_back("film" + std::to_string(f) + c);
    c_curm = names.size();
    if (m.is_chain) per_ch("current");
    c_pm = names.size();
    for (int k = 0; k < layout.n_segments; ++k) names.push_back("pressure" + std::to_string(k));
    c_pos = names.size();
    if (m.is_chain) per_ch("motor_position");
    c_timing = names.size();
    timing_names = {"wake_jitter_ns", "compute_ns", "round_trip_ns"};
    width = c_timing + timing_names.size();
    const std::size_t rows = std::max<std::size_t>(opts.ring_rows, 16);
    pool.assign(rows * width, 0.0);
    filled = std::make_unique<SpscRing<std::uint32_t>>(rows);
    free_rows = std::make_unique<SpscRing<std::uint32_t>>(rows);
    for (std::uint32_t r = 0; r < rows; ++r) free_rows->push(r);
  }

  // ---- the designer thread: designs the phase announced by job_seq from job_angles ---------------------------
  void design_loop() {
    int seen = 0;
    for (;;) {
      job_seq.wait(seen);
      seen = job_seq.load();
      if (quit) return;
      bool ok = false;
      try {  // a design that throws (bad_alloc under a memlock limit) is a failed design, not a terminate
        ok = design_phase(m, job_phase, job_angles, designed);
      } catch (...) {
        ok = false;
      }
      job_ok.store(ok);
      done_seq.store(seen, std::memory_order_release);
      done_seq.notify_one();
    }
  }

  // hands phase p's design to the worker (the angles copied into preallocated vectors: no allocation); while the
  // worker still designs an earlier phase (a phase shorter than a design, in real time) the request waits in
  // `queued` and is posted when the worker is idle (it never reads angles being written)
  void request_design(int p) {
    if (design_pending) {
      for (int ch = 0; ch < layout.n_channels; ++ch) queued_angles[ch] = reader.angles()[ch];
      queued_phase = p;
      return;
    }
    for (int ch = 0; ch < layout.n_channels; ++ch) job_angles[ch] = reader.angles()[ch];
    post(p);
  }
  void post(int p) {
    job_phase = p;
    design_pending = true;
    job_seq.fetch_add(1, std::memory_order_release);
    job_seq.notify_one();
  }
  std::array<Eigen::VectorXd, 2> queued_angles;
  int queued_phase = -1;

  // the design is ready: swap it in (the old controller is released by the worker's next design)
  bool take_design(bool wait) {
    if (!design_pending) return true;
    const int want = job_seq.load();
    if (wait) {
      int d = done_seq.load(std::memory_order_acquire);
      while (d != want) {
        done_seq.wait(d);
        d = done_seq.load(std::memory_order_acquire);
      }
    } else if (done_seq.load(std::memory_order_acquire) != want) {
      return false;
    }
    if (queued_phase >= 0) {  // that design is of a phase already over: the queued one instead
      std::swap(job_angles, queued_angles);  // the worker is idle; same sizes: no allocation
      const int p = queued_phase;
      queued_phase = -1;
      post(p);
      return take_design(wait);
    }
    // the rate limit goes on from the law's last command, as in the simulation (sim/simulation.cpp begin_phase)
    designed.reset(pc.last());
    std::swap(pc, designed);
    design_ok = job_ok.load();
    design_pending = false;
    return true;
  }

  void log_event(double t, std::int64_t i, SafeCause c, double value) noexcept {
    if (events.size() < kMaxEvents)
      events.push_back({t, i, c, value});  // reserved: no allocation
    else
      ++events_dropped;
  }

  // ---- one instant: checks, command (no allocation) -----------------------------------------------------
  // fresh: a new frame this instant. Returns the cause that trips the watchdog now, if any (and sets *value).
  bool check(bool fresh, SafeCause& cause, double& value) noexcept {
    const RigSpec& rs = m.spec.rig;
    const std::uint64_t rejected = link.counters().rejected();
    if (rejected != rejected_seen) {
      value = static_cast<double>(rejected - rejected_seen);
      rejected_seen = rejected;
      cause = SafeCause::kCorrupt;
      return true;
    }
    if (out_of_order_seen) {
      out_of_order_seen = false;
      cause = SafeCause::kOutOfOrder;
      value = 1;
      return true;
    }
    if (stale_seen) {
      stale_seen = false;
      cause = SafeCause::kStale;
      value = static_cast<double>(stale_age) * 1e-9;
      stale_age = 0;
      return true;
    }
    if (!fresh) {
      if (missing >= rs.watchdog_periods) {
        cause = SafeCause::kNoFrame;
        value = missing;
        return true;
      }
      return false;
    }
    // the rig's own safe state: not the echo of ours (a frame acknowledging a command older than the first one
    // sent after a resume still shows the safe state that command carried)
    if ((frame.flags & kSensorRigSafe) != 0 && !safe && !seq_before(frame.ack_sequence, resume_seq)) {
      cause = SafeCause::kRigSafe;
      value = 1;
      return true;
    }
    if (have_previous) {
      // spikes: a reading that jumps, beyond what its rate readings predict over the interval (the trapezoid of the
      // two frames' rates: a fast but smooth motion is not a spike), by more than the bound (times the frames between
      // the two compared: a lost frame doubles what the prediction may miss)
      const double gap = std::max<double>(1.0, static_cast<double>(seq_distance(previous.sequence, frame.sequence)));
      const double interval = gap * static_cast<double>(period_ns) * 1e-9;
      const auto miss = [interval](double now, double before, double rate_now, double rate_before) {
        return now - before - 0.5 * (rate_now + rate_before) * interval;
      };
      if (rs.max_reading_step > 0)
        for (std::size_t i = 0; i < frame.y.size(); ++i) {
          const double e = miss(frame.y[i], previous.y[i], frame.y_rate[i], previous.y_rate[i]);
          if (std::abs(e) > gap * rs.max_reading_step) {
            cause = SafeCause::kSpike;
            value = e;
            return true;
          }
        }
      if (rs.max_curvature_step > 0) {
        for (int ch = 0; ch < layout.n_channels && layout.has_tip; ++ch) {
          const double e = miss(frame.kappa_m[ch], previous.kappa_m[ch], frame.kappa_m_rate[ch], previous.kappa_m_rate[ch]);
          if (std::abs(e) > gap * rs.max_curvature_step) {
            cause = SafeCause::kSpike;
            value = e;
            return true;
          }
        }
        // the films deliver no rate: their jump itself (a film moves a few rad/m per s: mrad/m per period)
        for (int f = 0; f < layout.n_films; ++f) {
          const ChainThickFilmSpec& film = m.chain.spec.film;
          const double jump = film_curvature_from_counts(film, frame.film_counts[static_cast<std::size_t>(f)]) -
                              film_curvature_from_counts(film, previous.film_counts[static_cast<std::size_t>(f)]);
          if (std::abs(jump) > gap * rs.max_curvature_step) {
            cause = SafeCause::kSpike;
            value = jump;
            return true;
          }
        }
      }
      // a stuck sensor: rate readings bit-identical while the angle samples move, or a film that disagrees with
      // the curvature of its span's angle samples (its own definition, plant/chain/thick_film.hpp)
      if (rs.stuck_frames > 0) {
        const bool rates = !frame.y_rate.empty() || layout.has_tip;
        const bool same = rates && frame.y_rate == previous.y_rate && frame.kappa_m_rate == previous.kappa_m_rate;
        const bool moved = frame.angles != previous.angles;
        double disagree = 0.0;
        if (rs.max_film_disagreement > 0)
          for (int f = 0; f < layout.n_films; ++f) {
            const auto up = static_cast<std::size_t>(m.chain.film_upper[static_cast<std::size_t>(f)]);
            const auto lo = static_cast<std::size_t>(m.chain.film_lower[static_cast<std::size_t>(f)]);
            const double from_angles = (frame.angles[up] - frame.angles[lo]) / m.chain.film_length;
            const std::int32_t counts = frame.film_counts[static_cast<std::size_t>(f)];
            const std::int32_t top = (std::int32_t{1} << (m.chain.spec.film.adc_bits - 1)) - 1;
            if (counts >= top || counts <= -top - 1) continue;  // the converter clipped: not a stuck film
            const double measured = film_curvature_from_counts(m.chain.spec.film, counts);
            disagree = std::max(disagree, std::abs(measured - from_angles));
          }
        const bool film_bad = disagree > rs.max_film_disagreement;
        stuck_count = (same && moved) || film_bad ? stuck_count + 1 : (same ? stuck_count : 0);
        if (stuck_count >= rs.stuck_frames) {
          cause = SafeCause::kStuck;
          value = film_bad ? disagree : stuck_count;
          return true;
        }
      }
    }
    // a saturated motor: the current near its limit (>= 95 %) for two frames while the set-point is below 80 % of it
    // (a healthy current loop, tau_e = 0.5 ms, leaves that band within a frame of a step down from the limit)
    if (m.is_chain && m.chain.spec.actuator == ChainActuator::kTendonMotor) {
      const double lim = m.chain.spec.motor.current_limit;
      bool sat = false;
      // against the set-point of the command this frame says the rig applied (a delayed frame shows an older one)
      const std::size_t slot = frame.ack_sequence % kSendSlots;
      const bool known = frame.ack_sequence != 0 && send_seq[slot] == frame.ack_sequence;
      for (int ch = 0; ch < layout.n_channels && known; ++ch)
        sat = sat || (std::abs(frame.motor_current[ch]) >= 0.95 * lim && std::abs(send_current[slot][ch]) < 0.8 * lim);
      saturated_count = sat ? saturated_count + 1 : 0;
      if (saturated_count >= 2) {
        cause = SafeCause::kMotorSaturated;
        value = std::max(std::abs(frame.motor_current[0]), std::abs(frame.motor_current[1]));
        return true;
      }
    }
    return false;
  }

  // the command of instant i (t, phase p), into cmd
  void command(std::int64_t i, double t, int p, bool design_ready) noexcept {
    const PhaseModel& ph = m.phases[static_cast<std::size_t>(p)];
    const ControllerSpec& c = ph.spec.controller;
    Channels tau = last_tau;
    bool failed = false, clamped = false;
    if (!safe) {
      if (c.kind == ControllerKind::kNone) {
        if (ph.spec.torque.kind != TorqueScheduleSpec::Kind::kHold)
          for (int ch = 0; ch < 2; ++ch) tau[ch] = ph.schedule.eval(ch, t - ph.t_start);
      } else if (design_ready && design_ok && pc.law() != nullptr) {
        tau = pc.command(reader.readings(), t);
        bool finite = true;
        for (int ch = 0; ch < layout.n_channels; ++ch) finite = finite && std::isfinite(tau[ch]);
        if (!finite || !pc.law()->failure().empty()) failed = true;
      }
      if (failed) {
        enter_safe(t, i, SafeCause::kControllerFailed, 0.0);
        tau = last_tau;
      }
    }
    for (std::size_t k = 0; k < cmd.pressure.size(); ++k) cmd.pressure[k] = ph.pressures[k];
    if (safe) {  // the brakes as they were at the trip (lock_all: all locked), whatever the schedule says next
      const RigSpec::SafeState s = m.spec.rig.safe_state;
      for (std::size_t k = 0; k < cmd.pressure.size(); ++k) cmd.pressure[k] = safe_pressure[k];
      if (s == RigSpec::SafeState::kHoldTorque) {
        tau = hold_tau;
      } else {
        tau = {0.0, 0.0};
        if (s == RigSpec::SafeState::kLockAll)
          for (double& pr : cmd.pressure) pr = m.spec.plant.chain.pneumatic.max_pressure;
      }
    }
    // the limits, whatever the law computed: current (and the torque with it), pressures
    for (int ch = 0; ch < 2; ++ch) {
      if (ch >= layout.n_channels) tau[ch] = 0.0;
      double cur = 0.0;
      if (m.is_chain && m.chain.spec.actuator == ChainActuator::kTendonMotor) {
        cur = motor_current_command(m.chain, tau[ch]);  // clamped to the motor's limit, as the drive does
        if (std::abs(cur) > current_limit) {            // a tighter rig.current_limit: the torque follows
          cur = std::copysign(current_limit, cur);
          tau[ch] = motor_torque_of_current(m.chain, cur);
          clamped = true;
        }
      } else if (current_limit > 0.0 && m.is_chain) {  // no motor: rig.current_limit bounds the equivalent torque
        const double tmax = motor_torque_of_current(m.chain, current_limit);
        tau[ch] = std::clamp(tau[ch], -tmax, tmax);
      }
      cmd.current[ch] = cur;
    }
    if (m.is_chain)
      for (double& pr : cmd.pressure) pr = std::clamp(pr, 0.0, m.spec.plant.chain.pneumatic.max_pressure);
    if (clamped && !safe) pc.reset(tau);  // the rate limit goes on from what was sent
    cmd.torque = tau;
    last_tau = tau;
    cmd.flags = safe ? kCommandSafe : 0u;
    cmd.ack_sequence = frame.sequence;
  }

  // the safe state now; every cause is logged the first time it trips (also while already safe: what else went wrong)
  void enter_safe(double t, std::int64_t i, SafeCause c, double value) noexcept {
    good_streak = 0;
    const auto bit = 1u << static_cast<unsigned>(c);
    if (!safe || (causes_logged & bit) == 0) log_event(t, i, c, value);
    causes_logged |= bit;
    if (safe) return;
    safe = true;
    hold_tau = last_tau;
    for (std::size_t k = 0; k < safe_pressure.size(); ++k) safe_pressure[k] = cmd.pressure[k];  // the brakes as they were
  }
  // back to the law: its rate limit starts from the command last sent (the safe one), and the rig's safe flag
  // counts again from the first command sent now
  void resume() noexcept {
    safe = false;
    good_streak = 0;
    pc.reset(last_tau);
    resume_seq = cmd.sequence + 1;
  }
  std::vector<double> safe_pressure;  // the pressures sent when the safe state began (n_segments)
  std::uint32_t resume_seq = 0;
  unsigned causes_logged = 0;

  // ---- receiving ------------------------------------------------------------------------------------------
  // takes every frame that has arrived (real time: until `deadline`); the newest new one becomes `frame`
  bool drain(std::int64_t deadline, std::int64_t& received_at) noexcept {
    bool fresh = false;
    while (link.receive(incoming, deadline)) {
      const auto v = tracker.accept(incoming.sequence);
      if (v == SequenceTracker::Verdict::kNew) {
        std::swap(frame, incoming);  // same sizes: no allocation
        fresh = true;
        received_at = monotonic_ns();
        deadline = received_at;  // anything else already queued, then go on
      } else if (v == SequenceTracker::Verdict::kDuplicate) {
        stale_seen = true;
      } else {
        out_of_order_seen = true;
      }
    }
    return fresh;
  }

  // lockstep: the rig's next frame (duplicates of the one answered: the answer again); false after the timeout
  bool wait_lockstep(std::int64_t& received_at, bool& plant_stopped) noexcept {
    const std::int64_t give_up = monotonic_ns() + std::llround(m.spec.rig.lockstep_timeout * 1e9);
    while (monotonic_ns() < give_up) {
      if (opts.stop != nullptr && opts.stop->load()) return false;
      if (!link.receive(incoming, std::min(give_up, monotonic_ns() + 20'000'000))) continue;
      const auto v = tracker.accept(incoming.sequence);
      if (v == SequenceTracker::Verdict::kNew) {
        std::swap(frame, incoming);
        received_at = monotonic_ns();
        plant_stopped = (frame.flags & kSensorPlantStopped) != 0;
        return true;
      }
      if (v == SequenceTracker::Verdict::kLate) out_of_order_seen = true;  // lockstep never reorders by itself
      if (incoming.sequence == frame.sequence && cmd.sequence != 0) link.send(cmd);  // the rig missed our answer
    }
    return false;
  }

  // real time: a frame's age is its one-way delay (receive time minus the rig's timestamp) above the smallest seen
  // (the clocks' offset); older than watchdog_periods periods: stale
  bool have_offset = false;
  std::int64_t min_offset = 0, offset_stamp = 0;
  void check_age(std::int64_t received_at) noexcept {
    const std::int64_t off = received_at - frame.timestamp_ns;
    // the smallest offset seen, leaking upwards by 200 ppm of the time between frames: two clocks that drift apart
    // (a rig's oscillator) are followed, a frame that arrives later than the others is not
    if (have_offset) min_offset += (frame.timestamp_ns - offset_stamp) / 5000;
    offset_stamp = frame.timestamp_ns;
    if (!have_offset || off < min_offset) {
      min_offset = off;
      have_offset = true;
    }
    const std::int64_t age = off - min_offset;
    if (age > m.spec.rig.watchdog_periods * period_ns) {
      stale_seen = true;
      stale_age = age;
    }
  }
  std::int64_t stale_age = 0;
  int lag_count = 0;

  // the rig's plant stopped: its normal end (status unchanged), or a failure
  void rig_stopped(std::string& status, std::string& message) const {
    const double t = static_cast<double>(frame.timestamp_ns) * 1e-9;
    if ((frame.flags & kSensorPlantFailed) != 0) {
      status = "rig_stopped";
      message = "the rig's plant stopped early, at rig time " + format_number(t) + " s";
    } else {
      message = "the rig's plant reached its end (rig time " + format_number(t) + " s)";
    }
  }

  // the round trip of the command this frame acknowledges, recorded once per command; NaN when there is none
  double record_rtt(std::int64_t received_at) noexcept {
    const std::uint32_t a = frame.ack_sequence;
    const std::size_t slot = a % kSendSlots;
    if (a == 0 || send_seq[slot] != a || send_ns[slot] == 0) return std::numeric_limits<double>::quiet_NaN();
    const std::int64_t round_trip = received_at - send_ns[slot];
    rtt.record(round_trip);
    send_ns[slot] = 0;  // once per command
    return static_cast<double>(round_trip);
  }

  // ---- the record of one instant (the loop: no allocation) ---------------------------------------------------
  void push_record(double t, int p, bool fresh, std::int64_t jit, std::int64_t comp, double round_trip) noexcept {
    std::uint32_t r = 0;
    if (!free_rows->pop(r)) {
      ++records_dropped;
      return;
    }
    double* row = pool.data() + static_cast<std::size_t>(r) * width;
    const int nc = layout.n_channels;
    row[0] = t;
    row[1] = p;
    row[2] = fresh ? 1 : 0;
    row[3] = frame.sequence;
    row[4] = static_cast<double>(frame.timestamp_ns) * 1e-9;
    row[5] = cmd.sequence;
    row[6] = safe ? 1 : 0;
    for (int ch = 0; ch < nc; ++ch) {
      row[c_tau + ch] = cmd.torque[ch];
      row[c_cur + ch] = cmd.current[ch];
    }
    for (int k = 0; k < layout.n_segments; ++k) row[c_pcmd + k] = cmd.pressure[static_cast<std::size_t>(k)];
    const Readings& rd = reader.readings();
    for (int i = 0; i < layout.n_sensors; ++i)
      for (int ch = 0; ch < nc; ++ch) {
        row[c_y + i * nc + ch] = rd.y[ch](i);
        row[c_yr + i * nc + ch] = rd.y_rate[ch](i);
      }
    if (layout.has_tip)
      for (int ch = 0; ch < nc; ++ch) {
        row[c_km + ch] = rd.kappa_m[ch];
        row[c_km + nc + ch] = rd.kappa_m_rate[ch];
      }
    for (int f = 0; f < layout.n_films; ++f) {
      row[c_film + 3 * f] = rd.film_kappa[static_cast<std::size_t>(f)];
      row[c_film + 3 * f + 1] = rd.film_kappa_rate[static_cast<std::size_t>(f)];
      row[c_film + 3 * f + 2] = frame.film_counts[static_cast<std::size_t>(f)];
    }
    if (m.is_chain)
      for (int ch = 0; ch < nc; ++ch) {
        row[c_curm + ch] = frame.motor_current[ch];
        row[c_pos + ch] = frame.motor_position[ch];
      }
    for (int k = 0; k < layout.n_segments; ++k) row[c_pm + k] = frame.pressure[static_cast<std::size_t>(k)];
    row[c_timing] = static_cast<double>(jit);
    row[c_timing + 1] = static_cast<double>(comp);
    row[c_timing + 2] = round_trip;
    filled->push(r);
  }

  // ---- the writer thread ------------------------------------------------------------------------------------
  void write_files(CheckedFile& ts, CheckedFile& tm, std::string& error) {
    try {
      fmt::memory_buffer a, b;
      const auto header = [](fmt::memory_buffer& buf, const std::vector<std::string>& cols) {
        for (std::size_t i = 0; i < cols.size(); ++i) {
          if (i) buf.push_back(',');
          buf.append(cols[i]);
        }
        buf.push_back('\n');
      };
      header(a, names);
      std::vector<std::string> tcols{"t"};
      tcols.insert(tcols.end(), timing_names.begin(), timing_names.end());
      header(b, tcols);
      for (;;) {
        std::uint32_t r = 0;
        bool any = false;
        const bool done_before = writer_done.load();
        while (filled->pop(r)) {
          any = true;
          const double* row = pool.data() + static_cast<std::size_t>(r) * width;
          for (std::size_t i = 0; i < c_timing; ++i) {
            if (i) a.push_back(',');
            put_cell(a, row[i]);
          }
          a.push_back('\n');
          put_cell(b, row[0]);
          for (std::size_t i = c_timing; i < width; ++i) {
            b.push_back(',');
            put_cell(b, row[i]);
          }
          b.push_back('\n');
          free_rows->push(r);
          if (a.size() > (1u << 16)) {
            ts.write(a);
            a.clear();
          }
          if (b.size() > (1u << 16)) {
            tm.write(b);
            b.clear();
          }
        }
        if (!any) {
          if (done_before) break;  // the producer had stopped before this empty pass: nothing more comes
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      }
      ts.write(a);
      tm.write(b);
    } catch (const std::exception& e) {
      error = e.what();
      // keep draining so the loop never waits on a full ring
      std::uint32_t r = 0;
      while (!writer_done.load() || filled->pop(r)) {
        while (filled->pop(r)) free_rows->push(r);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
  }

  nlohmann::json summary(const std::string& status) const {
    nlohmann::json ev = nlohmann::json::array();
    for (const SafetyEvent& e : events)
      ev.push_back({{"t", e.t}, {"instant", e.instant}, {"cause", to_string(e.cause)}, {"value", e.value}});
    nlohmann::json j;
    j["status"] = status;
    j["message"] = out.message;
    j["mode"] = out.lockstep ? "lockstep" : "realtime";
    j["rate_hz"] = 1.0 / (period_steps * dt);
    j["instants"] = out.instants;
    j["instants_scheduled"] = steps.size();
    j["t_end"] = out.t_end;
    j["safety"] = {{"events", ev},
                   {"events_not_logged", events_dropped},
                   {"safe_at_end", safe},
                   {"safe_instants", out.safe_instants},
                   {"safe_state", m.spec.rig.safe_state == RigSpec::SafeState::kZeroCurrent ? "zero_current"
                                  : m.spec.rig.safe_state == RigSpec::SafeState::kLockAll   ? "lock_all"
                                                                                            : "hold_torque"},
                   {"recovery", m.spec.rig.recovery == RigSpec::Recovery::kResume ? "resume" : "stay_safe"}};
    j["timing"] = {{"period_ns", period_ns},
                   {"jitter", to_json(out.jitter)},
                   {"compute", to_json(out.compute)},
                   {"round_trip", to_json(out.round_trip)},
                   {"missed_deadlines", out.missed_deadlines},
                   {"design_hold_instants", out.design_hold_instants},
                   {"records_dropped", out.records_dropped}};
    j["packets"] = {{"frames", out.frames},           {"lost", out.lost},     {"late", out.late},
                    {"duplicated", out.duplicated},   {"reordered", out.reordered},
                    {"corrupt", out.corrupt},         {"rejected", out.rejected},
                    {"commands_sent", out.link.sent}, {"send_failed", out.link.send_failed}};
    j["link"] = {{"received", out.link.received}, {"accepted", out.link.accepted}, {"corrupt", out.link.corrupt},
                 {"bad_version", out.link.bad_version}, {"bad_size", out.link.bad_size},
                 {"bad_other", out.link.bad_other}};
    j["realtime"] = {{"warnings", out.warnings}};
    return j;
  }
};

ControlRuntime::ControlRuntime(std::shared_ptr<const Model> model, int period_steps, RigLink& link,
                               RuntimeOptions options)
    : impl_(std::make_unique<Impl>(std::move(model), period_steps, link, options)) {}

ControlRuntime::~ControlRuntime() = default;

void ControlRuntime::control_once(const SensorFrame& f, CommandFrame& c) noexcept {
  Impl& s = *impl_;
  s.frame.y = f.y;  // same sizes: no allocation
  s.frame.y_rate = f.y_rate;
  s.frame.kappa_m = f.kappa_m;
  s.frame.kappa_m_rate = f.kappa_m_rate;
  s.frame.film_counts = f.film_counts;
  s.frame.angles = f.angles;
  s.frame.motor_current = f.motor_current;
  s.frame.flags = f.flags;
  s.reader.read(s.frame, 0.0, 0);
  if (s.phase < 0) {  // the first call designs the first phase from this frame's angle samples (allocates, once)
    s.phase = 0;
    s.design_ok = design_phase(s.m, 0, s.reader.angles(), s.pc);
  }
  const int p = s.phase;
  SafeCause cause{};
  double value = 0;
  if (s.check(true, cause, value)) s.enter_safe(0.0, 0, cause, value);
  std::swap(s.previous, s.frame);
  s.frame = s.previous;  // keep `frame` current (same sizes)
  s.have_previous = true;
  s.command(0, 0.0, p, true);
  c.torque = s.cmd.torque;
  c.current = s.cmd.current;
  c.flags = s.cmd.flags;
  c.pressure = s.cmd.pressure;
}

RuntimeOutcome ControlRuntime::run(const std::filesystem::path& out_dir) {
  Impl& s = *impl_;
  const Model& m = s.m;
  std::unique_ptr<OutputDirectory> dir;
  if (!out_dir.empty()) dir = std::make_unique<OutputDirectory>(out_dir, s.opts.force);  // refused: OutputError
  RuntimeOutcome& out = s.out;
  // the handshake
  LinkInfo hello, rig;
  hello.layout = s.layout;
  hello.period_ns = s.period_ns;
  const std::string err = s.link.connect(hello, rig, s.opts.connect_timeout);
  const auto fail_early = [&](const std::string& status, const std::string& msg) {
    out.status = status;
    out.message = msg;
    out.exit_code = 1;
    out.summary_json = s.summary(status).dump(2) + "\n";
    if (dir) {
      write_file_checked(dir->staging() / "resolved.yaml", to_yaml(m.spec), (out_dir / "resolved.yaml").string());
      write_file_checked(dir->staging() / "summary.json", out.summary_json, (out_dir / "summary.json").string());
      dir->publish();
    }
    return out;
  };
  if (!err.empty()) return fail_early("link_failed", err);
  if (!(rig.layout == s.layout) || rig.period_ns != s.period_ns) {
    const auto text = [](const RigLayout& l, std::int64_t p) {
      return fmt::format("{} channel(s), {} sensors, {} films, {} segments, {} angle samples, tip {}, period {} ns",
                         l.n_channels, l.n_sensors, l.n_films, l.n_segments, l.n_links, l.has_tip ? "yes" : "no", p);
    };
    return fail_early("link_failed", "the rig announced " + text(rig.layout, rig.period_ns) + "; the scenario needs " +
                                         text(s.layout, s.period_ns));
  }
  out.lockstep = rig.mode == 1;
  // files: resolved.yaml now, the rows from the writer thread while the loop runs
  std::unique_ptr<CheckedFile> ts, tm;
  std::string write_error;
  std::thread writer;
  if (dir) {
    write_file_checked(dir->staging() / "resolved.yaml", to_yaml(m.spec), (out_dir / "resolved.yaml").string());
    ts = std::make_unique<CheckedFile>(dir->staging() / "timeseries.csv", (out_dir / "timeseries.csv").string());
    tm = std::make_unique<CheckedFile>(dir->staging() / "timing.csv", (out_dir / "timing.csv").string());
    writer = std::thread([&] { s.write_files(*ts, *tm, write_error); });
  } else {
    writer = std::thread([&] {  // no files: drain the ring
      std::uint32_t r = 0;
      while (!s.writer_done.load() || s.filled->pop(r)) {
        while (s.filled->pop(r)) s.free_rows->push(r);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
  }
  // the first frame, and the first phase's design, before the loop
  std::int64_t received_at = 0;
  bool plant_stopped = false, have_first = false;
  {
    const std::int64_t give_up = monotonic_ns() + std::llround(s.opts.connect_timeout * 1e9);
    while (!have_first && monotonic_ns() < give_up && !(s.opts.stop && s.opts.stop->load()))
      have_first = s.drain(std::min(give_up, monotonic_ns() + 20'000'000), received_at);
  }
  std::string status = "ok";
  bool interrupted = false;
  if (!have_first && s.opts.stop != nullptr && s.opts.stop->load()) {
    interrupted = true;  // before the first frame: the safe command all the same (below)
  } else if (!have_first) {
    out.message = "no sensor frame within " + format_number(s.opts.connect_timeout) + " s of the handshake";
    status = "link_failed";
  } else if (!out.lockstep && s.frame.timestamp_ns > 1'000'000'000) {
    // in real time the runtime's schedule starts with the rig's: a rig already 1 s into its run was not started
    // for this runtime (its plant would be mid-run while the runtime begins with phase 0)
    out.message = "the rig's first frame is at rig time " +
                  format_number(static_cast<double>(s.frame.timestamp_ns) * 1e-9) +
                  " s: it is mid-run (restart the rig for this runtime)";
    status = "link_failed";
    have_first = false;
  }
  s.stale_seen = s.out_of_order_seen = false;
  s.rejected_seen = s.link.counters().rejected();
  RealtimeSetup rt;
  if (have_first) {
    s.reader.read(s.frame, 0.0, 0);
    s.phase = 0;
    s.design_ok = design_phase(m, 0, s.reader.angles(), s.pc);  // before the loop
    if (!out.lockstep && s.opts.realtime_scheduling) rt = enter_realtime();
    out.warnings = rt.warnings;
  }
  // ---- the loop ----
  const std::int64_t t0 = monotonic_ns();
  std::int64_t i = 0;
  const auto n = static_cast<std::int64_t>(s.steps.size());
  const std::int64_t step_ns = s.period_ns / s.period_steps;
  const auto stopped = [&] { return s.opts.stop != nullptr && s.opts.stop->load(); };
  // one instant: watchdog, design, command, send, record (no allocation)
  const auto process = [&](std::int64_t idx, bool fresh, std::int64_t jit, std::int64_t c0) {
    const std::int64_t k = s.steps[static_cast<std::size_t>(idx)];
    const double t = static_cast<double>(k) * s.dt;
    const int p = s.phase_of[static_cast<std::size_t>(idx)];
    double round_trip = std::numeric_limits<double>::quiet_NaN();
    if (fresh) {
      s.missing = 0;
      round_trip = s.record_rtt(received_at);
      s.reader.read(s.frame, t, k);
      if (!out.lockstep) {
        s.check_age(received_at);
        // a link that delays every frame: the rig's feedback lags the commands by more than K + 1 periods, K frames
        // in a row (a constant delay from the start cannot show in the frames' age)
        const int K = m.spec.rig.watchdog_periods;
        if (std::isfinite(round_trip) && round_trip > static_cast<double>((K + 1) * s.period_ns)) {
          if (++s.lag_count >= K) {
            s.stale_seen = true;
            s.stale_age = static_cast<std::int64_t>(round_trip);
          }
        } else if (std::isfinite(round_trip)) {
          s.lag_count = 0;
        }
      }
    } else {
      ++s.missing;
    }
    if (p != s.phase) {  // a new phase: its design from this frame's angles, off the loop thread
      s.phase = p;
      s.request_design(p);
    }
    const bool ready = s.take_design(out.lockstep);
    if (!ready) ++out.design_hold_instants;
    if (ready && !s.design_ok && !s.safe) s.enter_safe(t, idx, SafeCause::kDesignFailed, p);
    SafeCause cause{};
    double value = 0;
    if (s.check(fresh, cause, value)) {
      s.enter_safe(t, idx, cause, value);
    } else if (s.safe && m.spec.rig.recovery == RigSpec::Recovery::kResume && fresh && s.design_ok) {
      if (++s.good_streak >= m.spec.rig.recovery_periods) {
        s.resume();
        s.log_event(t, idx, SafeCause::kResumed, 0);
      }
    }
    if (fresh) {
      s.previous = s.frame;  // same sizes: a copy without allocation
      s.have_previous = true;
    }
    s.command(idx, t, p, ready);
    ++s.cmd.sequence;
    s.cmd.timestamp_ns = out.lockstep ? std::llround(t * 1e9) : monotonic_ns() - t0;
    const std::int64_t sent = monotonic_ns();
    s.link.send(s.cmd);
    const std::size_t slot = s.cmd.sequence % kSendSlots;
    s.send_seq[slot] = s.cmd.sequence;
    s.send_ns[slot] = sent;
    s.send_current[slot] = s.cmd.current;
    const std::int64_t comp = sent - c0;
    s.compute.record(comp);
    if (s.safe) ++out.safe_instants;
    if (!out.lockstep) {  // a deadline missed: this instant's work ended after the next instant was due
      const std::int64_t next_due =
          t0 + (idx + 1 < n ? s.steps[static_cast<std::size_t>(idx + 1)] : k + s.period_steps) * step_ns;
      if (monotonic_ns() > next_due) {
        ++out.missed_deadlines;
        if (++s.consecutive_misses > m.spec.rig.deadline_budget && !s.safe)
          s.enter_safe(t, idx, SafeCause::kDeadlines, s.consecutive_misses);
      } else {
        s.consecutive_misses = 0;
      }
    }
    s.push_record(t, p, fresh, jit, comp, round_trip);
    out.instants = idx + 1;
    out.t_end = t;
  };
  if (have_first && out.lockstep) {
    // lockstep: the rig's frames drive the instants (each frame's time names its instant); a wait that times out
    // is a period without a frame for the watchdog, and the rig, still waiting, gets the (safe) answer again
    bool fresh = true;  // the first frame, taken before the loop
    std::int64_t silent_ns = 0;
    while (i < n) {
      if (stopped()) {
        interrupted = true;
        break;
      }
      if (!fresh) {
        const std::int64_t w0 = monotonic_ns();
        fresh = s.wait_lockstep(received_at, plant_stopped);
        if (stopped()) {
          interrupted = true;
          break;
        }
        if (plant_stopped) {
          s.rig_stopped(status, out.message);
          break;
        }
        if (!fresh) {  // no frame within rig.lockstep_timeout
          silent_ns += monotonic_ns() - w0;
          ++s.missing;
          SafeCause cause{};
          double value = 0;
          if (s.check(false, cause, value)) s.enter_safe(out.t_end, i, cause, value);
          if (s.safe) {
            s.command(std::max<std::int64_t>(i - 1, 0), out.t_end, std::max(s.phase, 0), false);
            ++s.cmd.sequence;
            s.link.send(s.cmd);
          }
          if (silent_ns > std::llround(s.opts.connect_timeout * 1e9)) {
            status = "rig_stopped";
            out.message = "no frame from the rig for " + format_number(static_cast<double>(silent_ns) * 1e-9) + " s";
            break;
          }
          continue;
        }
        silent_ns = 0;
      }
      fresh = false;
      // the instant this frame belongs to
      const std::int64_t stamp = s.frame.timestamp_ns;
      while (i < n && std::llround(static_cast<double>(s.steps[static_cast<std::size_t>(i)]) * s.dt * 1e9) < stamp) ++i;
      if (i >= n) break;
      if (std::llround(static_cast<double>(s.steps[static_cast<std::size_t>(i)]) * s.dt * 1e9) != stamp) {
        s.out_of_order_seen = true;  // not an instant of this schedule: refused, answered safe below
      }
      process(i, true, 0, monotonic_ns());
      ++i;
    }
  } else if (have_first) {
    for (; i < n; ++i) {
      if (stopped()) {
        interrupted = true;
        break;
      }
      const std::int64_t k = s.steps[static_cast<std::size_t>(i)];
      const std::int64_t due = t0 + k * step_ns;
      sleep_until_ns(due);
      const std::int64_t wake = monotonic_ns();
      const bool fresh = s.drain(wake, received_at) || i == 0;
      if ((s.frame.flags & kSensorPlantStopped) != 0) {
        s.rig_stopped(status, out.message);
        break;
      }
      s.jitter.record(wake - due);
      process(i, fresh, wake - due, wake);
    }
  }
  // ---- after the loop: the safe command on an interrupt, the final command, the files ----
  if (interrupted) {
    s.enter_safe(out.t_end, i, SafeCause::kInterrupted, 0);
    status = "interrupted";
    out.message = "interrupted at t = " + format_number(out.t_end) + " s: the safe command was sent";
  }
  if (have_first || interrupted) {  // the handshake succeeded: leave the rig with the safe (or final) command
    const bool was_safe = s.safe;
    if (interrupted || !out.lockstep) {  // leave the rig safe (real time, or stopped early), brakes as they are
      if (!s.safe) {
        s.hold_tau = s.last_tau;
        for (std::size_t k = 0; k < s.safe_pressure.size(); ++k) s.safe_pressure[k] = s.cmd.pressure[k];
      }
      s.safe = true;
      s.command(i, out.t_end, std::max(s.phase, 0), false);
    }
    s.cmd.flags |= kCommandFinal;
    for (int r = 0; r < 3; ++r) {
      ++s.cmd.sequence;
      s.link.send(s.cmd);
    }
    s.safe = was_safe || interrupted;
  }
  if (rt.fifo || rt.memory_locked) leave_realtime(rt);
  s.writer_done = true;
  writer.join();
  if (status == "ok" && !s.events.empty()) status = "safe";
  if (status == "ok" && out.instants < n && out.lockstep) status = "rig_stopped";
  if (status == "safe") {
    const SafetyEvent& e = s.events.front();
    out.message = std::string("the safe state was entered: ") + to_string(e.cause) + " at t = " + format_number(e.t) +
                  " s" + (s.events.size() > 1 ? " (and " + std::to_string(s.events.size() - 1) + " more events)" : "") +
                  (out.message.empty() ? "" : "; " + out.message);
  } else if (out.message.empty()) {
    out.message = "every instant commanded";
  }
  out.status = status;
  out.exit_code = status == "ok" ? 0 : 1;
  out.events = s.events;
  out.jitter = summarise(s.jitter);
  out.compute = summarise(s.compute);
  out.round_trip = summarise(s.rtt);
  out.frames = s.tracker.received();
  out.lost = s.tracker.lost();
  out.late = s.tracker.late();
  out.duplicated = s.tracker.duplicated();
  out.reordered = s.tracker.reordered();
  out.link = s.link.counters();
  out.corrupt = out.link.corrupt;
  out.rejected = out.link.rejected();
  out.records_dropped = s.records_dropped + s.free_rows->dropped();
  out.summary_json = s.summary(status).dump(2) + "\n";
  if (dir) {
    if (!write_error.empty()) throw OutputError(write_error);
    ts->close();
    tm->close();
    write_file_checked(dir->staging() / "summary.json", out.summary_json, (out_dir / "summary.json").string());
    dir->publish();
  }
  return out;
}

}  // namespace tentacle::rig
