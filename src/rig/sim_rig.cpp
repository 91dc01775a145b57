#include "tentacle/rig/sim_rig.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <ostream>

#include "tentacle/plant/chain/chain_step.hpp"
#include "tentacle/rig/frame_mapping.hpp"
#include "tentacle/rig/realtime.hpp"
#include "tentacle/sim/command_source.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle::rig {
namespace {

constexpr std::int64_t kResendNs = 50'000'000;  // lockstep: the frame again every 50 ms while waiting

// ADC counts per rad/m of film curvature about zero (the spike fault's film offset)
double film_counts_per_unit(const Model& m) {
  if (!m.is_chain) return 100.0;
  return static_cast<double>(film_counts_of(m.chain.spec.film, 0.5) - film_counts_of(m.chain.spec.film, -0.5));
}

// The rig's end of the link as the run's command source (sim/command_source.hpp).
class SimRigSource final : public CommandSource {
 public:
  SimRigSource(const Model& m, UdpRigServer& srv, const SimRigOptions& o, int period_steps, const LinkInfo& info)
      : srv_(srv), opts_(o), info_(info), layout_(rig_layout(m)), frame_(make_sensor_frame(layout_)),
        cmd_(make_command_frame(layout_)), sfaults_(o.faults, layout_, film_counts_per_unit(m)),
        period_ns_(std::llround(period_steps * m.spec.integrator.dt * 1e9)) {}

  void start() noexcept {
    start_ns_ = monotonic_ns();
    last_cmd_ns_ = start_ns_;
  }

  bool command(const Model& m, const Data& d, Channels& tau, std::span<double> pressure) noexcept override {
    const std::int64_t sim_ns = std::llround(d.t * 1e9);
    if (!opts_.lockstep) {  // real time: instant k is due at start + t_k
      const std::int64_t due = start_ns_ + sim_ns;
      if (monotonic_ns() > due + period_ns_) ++out_.overruns;
      sleep_until_ns(due);
    }
    const std::int64_t now_fault = fault_clock(sim_ns);
    frame_.sequence = ++seq_;
    frame_.timestamp_ns = opts_.lockstep ? sim_ns : monotonic_ns() - start_ns_;
    frame_.flags = rig_safe_ ? kSensorRigSafe : 0u;
    frame_.ack_sequence = last_applied_;
    sense_frame(m, d, frame_);
    sfaults_.apply(d.t, frame_);
    srv_.poll(now_fault);
    srv_.send_sensor(frame_, now_fault);
    ++out_.exchanges;
    bool got = false;
    if (opts_.lockstep) {
      // the runtime may be slow (a phase design) or the link lossy: re-send every 50 ms, give up after --wait
      const std::int64_t t0 = monotonic_ns(), give_up = t0 + std::llround(opts_.hello_timeout * 1e9);
      std::int64_t resend = t0 + kResendNs;
      while (!got) {
        if (opts_.stop != nullptr && opts_.stop->load()) {
          reason_ = "interrupted (SIGINT or SIGTERM)";
          return false;
        }
        const std::int64_t until = std::min({resend, give_up, monotonic_ns() + 20'000'000});
        if (srv_.receive_command(cmd_, until, now_fault, &info_)) {
          got = cmd_.ack_sequence == seq_;  // an older answer (a duplicate, a late one) is not this exchange's
          continue;
        }
        const std::int64_t now = monotonic_ns();
        if (now >= give_up) {
          reason_ = "no command from the runtime within --wait";
          return false;
        }
        if (now >= resend) {
          srv_.poll(now_fault);
          srv_.send_sensor(frame_, now_fault);
          ++out_.resent;
          resend = now + kResendNs;
        }
      }
    } else {  // wait up to half a period for this frame's answer; take the newest command that arrives
      const std::int64_t until = monotonic_ns() + period_ns_ / 2;
      while (monotonic_ns() < until) {
        if (!srv_.receive_command(cmd_, until, now_fault, &info_)) break;
        if (!got || seq_newer(cmd_.sequence)) {
          got = true;
          take(m, tau, pressure);
        }
        if (cmd_.ack_sequence == seq_) break;
      }
      if (opts_.stop != nullptr && opts_.stop->load()) {
        reason_ = "interrupted (SIGINT or SIGTERM)";
        return false;
      }
    }
    if (opts_.lockstep && got) take(m, tau, pressure);
    if (got) {
      last_cmd_ns_ = monotonic_ns();
      armed_ = true;
    } else {
      ++out_.missed;
      // the rig's own watchdog, armed by the first command (before it the rig holds its initial zero command)
      if (armed_ && monotonic_ns() - last_cmd_ns_ > opts_.rig_timeout_periods * period_ns_) rig_safe_ = true;
      if (rig_safe_) tau = {0.0, 0.0};
    }
    if (rig_safe_) ++out_.rig_safe_periods;
    if (sfaults_.motor_saturated(d.t) && m.is_chain) {  // the driver drives its current limit with the command's sign
      const double sat = motor_torque_of_current(m.chain, m.chain.spec.motor.current_limit);
      for (int ch = 0; ch < m.plant.n_channels; ++ch)
        if (tau[ch] != 0.0) tau[ch] = std::copysign(sat, tau[ch]);
    }
    return true;
  }

  [[nodiscard]] std::string_view stop_reason() const override { return reason_; }

  // the last frame: the plant stopped (its end, or a failure)
  void send_final(const Model& m, const Data& d) noexcept {
    const bool failed = d.status != RunStatus::kFinished;
    frame_.sequence = ++seq_;
    frame_.timestamp_ns = opts_.lockstep ? std::llround(d.t * 1e9) : monotonic_ns() - start_ns_;
    frame_.flags = kSensorPlantStopped | (failed ? kSensorPlantFailed : 0u) | (rig_safe_ ? kSensorRigSafe : 0u);
    frame_.ack_sequence = last_applied_;
    sense_frame(m, d, frame_);
    const std::int64_t now_fault = fault_clock(std::llround(d.t * 1e9));
    for (int k = 0; k < 3; ++k) {  // three times: a lossy link still carries one
      srv_.poll(now_fault + k * kResendNs);
      srv_.send_sensor(frame_, now_fault);
    }
    srv_.poll(now_fault + 10 * kResendNs + std::llround((opts_.faults.delay + opts_.faults.jitter) * 1e9));
  }

  SimRigOutcome out_;
  [[nodiscard]] const SensorFaults& sensor_faults() const { return sfaults_; }

 private:
  // the faults' clock: simulated time in lockstep (deterministic), the wall clock since the start in real time
  [[nodiscard]] std::int64_t fault_clock(std::int64_t sim_ns) const noexcept {
    return opts_.lockstep ? sim_ns : monotonic_ns() - start_ns_;
  }
  [[nodiscard]] bool seq_newer(std::uint32_t s) const noexcept { return s != newest_cmd_ && s - newest_cmd_ < 0x80000000u; }
  void take(const Model& m, Channels& tau, std::span<double> pressure) noexcept {
    newest_cmd_ = cmd_.sequence;
    last_applied_ = cmd_.sequence;
    rig_safe_ = (cmd_.flags & kCommandSafe) != 0;
    if (rig_safe_) ++out_.safe_commands;
    for (int ch = 0; ch < m.plant.n_channels; ++ch) tau[ch] = cmd_.torque[ch];
    for (std::size_t k = 0; k < pressure.size() && k < cmd_.pressure.size(); ++k) pressure[k] = cmd_.pressure[k];
  }

  UdpRigServer& srv_;
  const SimRigOptions& opts_;
  LinkInfo info_;
  RigLayout layout_;
  SensorFrame frame_;
  CommandFrame cmd_;
  SensorFaults sfaults_;
  std::int64_t period_ns_ = 0, start_ns_ = 0, last_cmd_ns_ = 0;
  std::uint32_t seq_ = 0, last_applied_ = 0, newest_cmd_ = 0;
  bool rig_safe_ = false, armed_ = false;
  const char* reason_ = "";
};

// sends the rig's last frame from the run's final state
class FinalFrame final : public RunObserver {
 public:
  explicit FinalFrame(SimRigSource& s) : s_(s) {}
  void on_finish(const Model& m, const Data& d, const RunSummary& summary) override {
    (void)summary;
    s_.send_final(m, d);
  }

 private:
  SimRigSource& s_;
};

}  // namespace

SimRigOutcome serve_sim_rig(const ScenarioSpec& spec, int period_steps, const SimRigOptions& opts, std::ostream& log) {
  auto model = std::make_shared<const Model>(compile(spec));  // throws InputError
  const Model& m = *model;
  LinkInfo info;
  info.layout = rig_layout(m);
  info.period_ns = std::llround(period_steps * spec.integrator.dt * 1e9);
  info.mode = opts.lockstep ? 1u : 0u;
  UdpRigServer srv(opts.port, info.layout, opts.faults);  // throws: port in use
  if (opts.on_listening) opts.on_listening(srv.port());
  // the handshake: the runtime's layout and period must be the rig's (it refuses the rig otherwise, and may retry)
  const std::int64_t give_up = monotonic_ns() + std::llround(opts.hello_timeout * 1e9);
  SimRigOutcome out;
  for (;;) {
    LinkInfo hello;
    if (opts.stop != nullptr && opts.stop->load()) {
      out.run.status = RunStatus::kInterrupted;
      out.run.message = "interrupted before a runtime connected";
      out.run.exit_code = 1;
      return out;
    }
    if (monotonic_ns() >= give_up) {
      out.run.status = RunStatus::kInterrupted;
      out.run.message = "no runtime connected within " + format_number(opts.hello_timeout) + " s";
      out.run.exit_code = 1;
      return out;
    }
    if (!srv.wait_hello(hello, std::min(give_up, monotonic_ns() + 100'000'000))) continue;
    srv.send_info(info);
    if (hello.layout == info.layout && hello.period_ns == info.period_ns) break;
    log << "tentacle rig serve: a runtime announced another layout or period (" << hello.period_ns
        << " ns); answered with the rig's and waiting for a matching one\n";
  }
  SimRigSource source(m, srv, opts, period_steps, info);
  RunOptions ro;
  ro.model = model;
  ro.progress = false;
  ro.force = opts.force;
  ro.stop = opts.stop;
  ro.command_source = &source;
  ro.command_period_steps = period_steps;
  FinalFrame final_frame(source);  // the plant stopped: the runtime hears it from the last state
  ro.observers.push_back(&final_frame);
  source.start();
  if (!opts.out_dir.empty()) {
    ro.out_dir = opts.out_dir;
    out.run = run_to_directory(spec, ro, log);
  } else {  // no files: the same loop without the writer
    Data d = make_data(m);
    attach_command_source(d, &source, period_steps);
    RunControl rc;
    rc.stop = opts.stop;
    RunObserver* observers[] = {&final_frame};
    const RunSummary s = run(m, d, observers, rc);
    out.run.status = s.status;
    out.run.message = s.message;
    out.run.t_end = s.t_end;
    out.run.steps = s.steps;
    out.run.exit_code = s.finished() ? 0 : 1;
    out.run.summary = s;
  }
  SimRigOutcome counted = source.out_;  // the exchange counters; the run, the socket's and the faults' below
  counted.run = std::move(out.run);
  out = std::move(counted);
  out.link = srv.counters();
  out.faults = srv.fault_counters();
  const FaultCounters& sf = source.sensor_faults().counters();
  out.faults.spikes = sf.spikes;
  out.faults.stuck_frames = sf.stuck_frames;
  return out;
}

}  // namespace tentacle::rig
