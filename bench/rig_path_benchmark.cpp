// The rig runtime's per-period code paths (Google Benchmark), on the real code (rig/packet.hpp, rig/udp_link.hpp,
// rig/control_runtime.hpp, rig/frame_mapping.hpp), for two scenarios:
//   seq1        scenarios/paper/seq1.yaml (distributed plant, N = 96 nodes, angle network of 3 sensors, tip sensor,
//               Theorem 1), with controller.timing = sampled at 4000 Hz and integrator.dt = 0.25 ms (the rig needs
//               a sampled law, rig/rig_scenario.hpp; at 1000 Hz the sampled loop of k2 = 8 is unstable and the
//               data would diverge within the 100 steps below)
//   experiment  scenarios/paper/experiment.yaml (vertebra chain: 24 vertebrae, 2 films, 2 segments, Theorem 2 film
//               law, 1000 Hz as written)
// The frames are the simulated rig's (sense_frame) from the scenario's data after 100 integrator steps.
//   BM_EncodeSensor / BM_DecodeSensor / BM_EncodeCommand / BM_DecodeCommand   the codec; counter bytes = packet size
//   BM_Crc32Sensor    crc32 over a sensor packet (its share of encode and decode)
//   BM_ControlOnce    ControlRuntime::control_once: readings, watchdog checks, law, limits (the loop's sense +
//                     control path; its first call, before the timed loop, designs the first phase)
//   BM_PeriodPath     one whole period of the runtime's work on the wire: decode_sensor + control_once +
//                     encode_command (what a period costs besides the wait and the socket calls)
//   BM_ReadAndLaw     FrameReader::read + PhaseController::command of the first phase's design (design_phase from
//                     the frame's angle samples, as the runtime designs it): the law's share of a period.
//   BM_UdpRoundTrip   loopback UDP, one sensor frame and one command per iteration: UdpRigServer::send_sensor ->
//                     UdpRigLink::receive -> UdpRigLink::send -> UdpRigServer::receive_command (after the real
//                     handshake: connect / wait_hello / send_info). Both ends run on the benchmark thread.
// Run: ./build/bench/rig_path_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//      (Release build, -DTENTACLE_BUILD_BENCHMARKS=ON; docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tentacle/control/phase_controller.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/rig/control_runtime.hpp"
#include "tentacle/rig/frame_mapping.hpp"
#include "tentacle/rig/packet.hpp"
#include "tentacle/rig/realtime.hpp"
#include "tentacle/rig/rig_scenario.hpp"
#include "tentacle/rig/udp_link.hpp"
#include "tentacle/sim/simulation.hpp"

using namespace tentacle;
using namespace tentacle::rig;

namespace {

enum class Which { kSeq1, kExperiment };

// A link that is never used: ControlRuntime's constructor needs one, control_once does not touch it.
class NullRigLink final : public RigLink {
 public:
  std::string connect(const LinkInfo&, LinkInfo&, double) override { return ""; }
  bool send(const CommandFrame&) noexcept override { return true; }
  bool receive(SensorFrame&, std::int64_t) noexcept override { return false; }
  [[nodiscard]] const LinkCounters& counters() const noexcept override { return counters_; }

 private:
  LinkCounters counters_;
};

// One scenario, compiled and prepared for the rig, with a frame from its data.
struct Setup {
  std::shared_ptr<const Model> model;
  int period_steps = 0;
  RigLayout layout;
  SensorFrame frame;
  CommandFrame command;
  std::int64_t steps_done = 0;
};

const Setup& setup(Which w) {
  static std::map<Which, std::unique_ptr<Setup>> cache;
  auto& slot = cache[w];
  if (slot) return *slot;
  Diagnostics diags;
  const std::string path = std::string(TENTACLE_SOURCE_DIR) +
                           (w == Which::kSeq1 ? "/scenarios/paper/seq1.yaml" : "/scenarios/paper/experiment.yaml");
  std::vector<std::string> overrides;
  if (w == Which::kSeq1) overrides = {"controller.timing=sampled", "controller.rate_hz=4000", "integrator.dt=2.5e-4"};
  ScenarioSpec spec = load_scenario_file(path, overrides, diags);
  if (!diags.ok()) throw std::runtime_error(diags.to_string());
  auto s = std::make_unique<Setup>();
  s->period_steps = prepare_rig_scenario(spec, 0.0, diags);
  if (s->period_steps <= 0 || !diags.ok()) throw std::runtime_error(path + ": " + diags.to_string());
  s->model = std::make_shared<const Model>(compile(spec));
  const Model& m = *s->model;
  s->layout = rig_layout(m);
  Data d = make_data(m);
  for (int k = 0; k < 100 && step(m, d) == RunStatus::kRunning; ++k) ++s->steps_done;
  if (s->steps_done != 100) throw std::runtime_error(path + ": the run stopped before 100 steps");
  s->frame = make_sensor_frame(s->layout);
  sense_frame(m, d, s->frame);
  s->frame.sequence = 1;
  s->command = make_command_frame(s->layout);
  s->command.torque = {0.01, 0.0};
  s->command.current = {0.1, 0.0};
  for (std::size_t k = 0; k < s->command.pressure.size(); ++k) s->command.pressure[k] = 1e4 * static_cast<double>(k);
  slot = std::move(s);
  return *slot;
}

void layout_counters(benchmark::State& state, const RigLayout& l) {
  state.counters["nodes_or_links"] = l.n_links;
  state.counters["sensors"] = l.n_sensors;
  state.counters["films"] = l.n_films;
  state.counters["segments"] = l.n_segments;
  state.counters["tip"] = l.has_tip ? 1 : 0;
}

// ---- the codec --------------------------------------------------------------------------------------------
// encode `frame` (encode_sensor or encode_command) into a packet buffer, timed
template <class Frame, class Encode>
void encode_bench(benchmark::State& state, const Frame& frame, const RigLayout& layout, Encode encode,
                  std::size_t expected) {
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  std::size_t n = 0;
  for (auto _ : state) {
    n = encode(frame, layout, std::span<std::uint8_t>(buf));
    benchmark::DoNotOptimize(buf.data());
    benchmark::ClobberMemory();
  }
  if (n != expected) state.SkipWithError("encode failed");
  state.counters["bytes"] = static_cast<double>(n);
}

// decode the packet of `frame` into `into` (made for the layout), timed
template <class Frame, class Encode, class Decode>
void decode_bench(benchmark::State& state, const Frame& frame, Frame into, const RigLayout& layout, Encode encode,
                  Decode decode) {
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  const std::size_t n = encode(frame, layout, std::span<std::uint8_t>(buf));
  const std::span<const std::uint8_t> packet(buf.data(), n);
  DecodeStatus st = DecodeStatus::kOk;
  for (auto _ : state) {
    st = decode(packet, layout, into);
    benchmark::DoNotOptimize(&into);
    benchmark::ClobberMemory();
  }
  if (n == 0 || st != DecodeStatus::kOk) state.SkipWithError(to_string(st));
  state.counters["bytes"] = static_cast<double>(n);
}

void BM_EncodeSensor(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  encode_bench(state, s.frame, s.layout, encode_sensor, sensor_packet_size(s.layout));
  layout_counters(state, s.layout);
}

void BM_DecodeSensor(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  decode_bench(state, s.frame, make_sensor_frame(s.layout), s.layout, encode_sensor, decode_sensor);
}

void BM_EncodeCommand(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  encode_bench(state, s.command, s.layout, encode_command, command_packet_size(s.layout));
}

void BM_DecodeCommand(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  decode_bench(state, s.command, make_command_frame(s.layout), s.layout, encode_command, decode_command);
}

// the CRC-32 over a sensor packet's bytes (the share of the checksum in encode and decode)
void BM_Crc32Sensor(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  const std::size_t n = encode_sensor(s.frame, s.layout, buf);
  const std::span<const std::uint8_t> bytes(buf.data(), n - kCrcSize);
  std::uint32_t crc = 0;
  for (auto _ : state) {
    crc = crc32(bytes);
    benchmark::DoNotOptimize(crc);
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}

// ---- one period's sense + control --------------------------------------------------------------------------
// control_once alone, or (on_the_wire) with the sensor packet's decoding before it and the command's encoding after
void period_bench(benchmark::State& state, Which w, bool on_the_wire) {
  const Setup& s = setup(w);
  NullRigLink link;
  RuntimeOptions opts;
  opts.realtime_scheduling = false;
  opts.ring_rows = 16;
  ControlRuntime rt(s.model, s.period_steps, link, opts);
  std::vector<std::uint8_t> in(sensor_packet_size(s.layout)), out(command_packet_size(s.layout));
  if (encode_sensor(s.frame, s.layout, in) == 0) {
    state.SkipWithError("encode_sensor failed");
    return;
  }
  SensorFrame f = s.frame;
  CommandFrame c = make_command_frame(s.layout);
  rt.control_once(s.frame, c);  // designs the first phase (not timed)
  for (auto _ : state) {
    if (on_the_wire && decode_sensor(in, s.layout, f) != DecodeStatus::kOk) {
      state.SkipWithError("decode_sensor failed");
      return;
    }
    rt.control_once(f, c);
    if (on_the_wire) benchmark::DoNotOptimize(encode_command(c, s.layout, out));
    benchmark::DoNotOptimize(c.torque.data());
    benchmark::ClobberMemory();
  }
  state.counters["safe"] = (c.flags & kCommandSafe) != 0 ? 1 : 0;
  state.counters["tau0"] = c.torque[0];
  layout_counters(state, s.layout);
}

void BM_ControlOnce(benchmark::State& state, Which w) { period_bench(state, w, false); }
void BM_PeriodPath(benchmark::State& state, Which w) { period_bench(state, w, true); }

void BM_ReadAndLaw(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  const Model& m = *s.model;
  int p = -1;
  for (std::size_t i = 0; i < m.phases.size() && p < 0; ++i)
    if (m.phases[i].spec.controller.kind != ControllerKind::kNone) p = static_cast<int>(i);
  if (p < 0) {
    state.SkipWithError("no phase with a law");
    return;
  }
  FrameReader reader(m);
  const double dt = m.spec.integrator.dt;
  std::int64_t k = s.steps_done;
  reader.read(s.frame, static_cast<double>(k) * dt, k);
  PhaseController pc;
  if (!design_phase(m, p, reader.angles(), pc)) {
    state.SkipWithError(("design failed: " + pc.message()).c_str());
    return;
  }
  Channels tau{0.0, 0.0};
  for (auto _ : state) {
    k += s.period_steps;
    const double t = static_cast<double>(k) * dt;
    const Readings& r = reader.read(s.frame, t, k);
    tau = pc.command(r, t);
    benchmark::DoNotOptimize(tau);
  }
  state.counters["tau0"] = tau[0];
  layout_counters(state, s.layout);
}

// ---- loopback UDP: one sensor frame out, one command back --------------------------------------------------
void BM_UdpRoundTrip(benchmark::State& state, Which w) {
  const Setup& s = setup(w);
  UdpRigServer server(0, s.layout);
  UdpRigLink link(LinkEndpoint{"127.0.0.1", server.port()}, s.layout);
  LinkInfo info;
  info.layout = s.layout;
  info.period_ns = std::llround(s.period_steps * s.model->spec.integrator.dt * 1e9);
  bool served = false;
  std::thread rig([&] {
    LinkInfo hello;
    served = server.wait_hello(hello, monotonic_ns() + 5'000'000'000LL) && server.send_info(info);
  });
  LinkInfo answer;
  const std::string err = link.connect(info, answer, 5.0);
  rig.join();
  if (!err.empty() || !served) {
    state.SkipWithError(("handshake failed: " + err).c_str());
    return;
  }
  SensorFrame out = s.frame, in = make_sensor_frame(s.layout);
  CommandFrame cmd = s.command, got = make_command_frame(s.layout);
  std::uint32_t seq = 0;
  for (auto _ : state) {
    ++seq;
    out.sequence = seq;
    cmd.sequence = seq;
    const std::int64_t now = monotonic_ns();
    const std::int64_t deadline = now + 1'000'000'000LL;
    if (!server.send_sensor(out, now) || !link.receive(in, deadline)) {
      state.SkipWithError("sensor frame lost");
      break;
    }
    cmd.ack_sequence = in.sequence;
    if (!link.send(cmd) || !server.receive_command(got, deadline, now)) {
      state.SkipWithError("command lost");
      break;
    }
  }
  state.counters["sensor_bytes"] = static_cast<double>(sensor_packet_size(s.layout));
  state.counters["command_bytes"] = static_cast<double>(command_packet_size(s.layout));
  state.counters["rejected"] = static_cast<double>(link.counters().rejected() + server.counters().rejected);
}

}  // namespace

BENCHMARK_CAPTURE(BM_EncodeSensor, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_EncodeSensor, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_DecodeSensor, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_DecodeSensor, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_EncodeCommand, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_EncodeCommand, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_DecodeCommand, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_DecodeCommand, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_Crc32Sensor, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_Crc32Sensor, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_ControlOnce, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_ControlOnce, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_PeriodPath, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_PeriodPath, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_ReadAndLaw, seq1, Which::kSeq1);
BENCHMARK_CAPTURE(BM_ReadAndLaw, experiment, Which::kExperiment);
BENCHMARK_CAPTURE(BM_UdpRoundTrip, seq1, Which::kSeq1)->UseRealTime();
BENCHMARK_CAPTURE(BM_UdpRoundTrip, experiment, Which::kExperiment)->UseRealTime();

BENCHMARK_MAIN();
