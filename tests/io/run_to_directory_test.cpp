// run_to_directory (io/run_writer.hpp) from the library: the caller's controllers and observers, a controller
// that fails (published like a numerical failure), the outcome's summary; RecordSchedule (sim/record_schedule.hpp)
// and run_summary_json (io/run_summary.hpp), which any other recorder shares with the writer.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tentacle/io/run_summary.hpp"
#include "tentacle/io/run_writer.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/record_schedule.hpp"

namespace tentacle {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

class TmpDir {
 public:
  TmpDir() {
    std::string t = (fs::temp_directory_path() / "tentacle-rtd-XXXXXX").string();
    if (mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path = t;
  }
  ~TmpDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TmpDir(const TmpDir&) = delete;
  TmpDir& operator=(const TmpDir&) = delete;
  fs::path path;
};

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// the scenario of the tests: a 2-D arm, 0.05 s at dt = 1e-4, an external controller at 1 kHz, a row every 1 ms
ScenarioSpec external_scenario() {
  const char* yaml = R"yaml(name: external_run
integrator: {dt: 1.0e-4}
sensors:
  angle_network: {positions: [0.0, 0.5, 1.0], width: 0.12012}
controller: {kind: external, timing: sampled, rate_hz: 1000}
phases:
  - {name: only, duration: 0.05}
output: {sample_every: 1.0e-3, snapshots: [0.0, 0.01]}
)yaml";
  Diagnostics diags;
  ScenarioSpec s = parse_scenario(yaml, {}, diags);
  EXPECT_TRUE(diags.ok()) << diags.to_string();
  return s;
}

// a constant command; NaN from call `bad_call` (1-based; 0 = never)
class Constant final : public Controller {
 public:
  explicit Constant(int bad_call = 0) : bad_(bad_call) {}
  void compute(const Readings&, Channels& tau) override {
    ++calls;
    tau = {0.05, 0.0};
    if (calls == bad_) tau[0] = std::numeric_limits<double>::quiet_NaN();
  }
  bool linear_law(LinearLaw&) const override { return false; }
  [[nodiscard]] std::string_view name() const override { return "constant"; }
  int calls = 0;

 private:
  int bad_;
};

struct StepCounter : RunObserver {
  int starts = 0, steps = 0, finishes = 0;
  long long last_step = -1;
  void on_start(const Model&, const Data&) override { ++starts; }
  void on_step(const Model&, const Data& d) override {
    ++steps;
    last_step = d.step;
  }
  void on_finish(const Model&, const Data&, const RunSummary&) override { ++finishes; }
};

TEST(RunToDirectory, TakesTheCallersControllersAndObservers) {
  TmpDir tmp;
  const ScenarioSpec spec = external_scenario();
  Constant law;
  StepCounter counter;
  RunOptions opts;
  opts.out_dir = (tmp.path / "o").string();
  opts.progress = false;
  opts.external = {&law};
  opts.observers = {&counter};
  std::ostringstream log;
  const RunOutcome r = run_to_directory(spec, opts, log);
  ASSERT_EQ(r.status, RunStatus::kFinished) << r.message;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.steps, 500);
  EXPECT_EQ(law.calls, 50);  // 0.05 s at 1 kHz
  EXPECT_EQ(counter.starts, 1);
  EXPECT_EQ(counter.steps, 500);  // once per step, as the writer
  EXPECT_EQ(counter.last_step, 500);
  EXPECT_EQ(counter.finishes, 1);
  // the outcome carries the loop's summary and the summary.json text
  EXPECT_EQ(r.summary.status, RunStatus::kFinished);
  EXPECT_EQ(r.summary.steps, 500);
  ASSERT_EQ(r.summary.phases.size(), 1u);
  EXPECT_EQ(r.summary.phases[0].phase, "only");
  EXPECT_EQ(r.summary.phases[0].peak_abs_tau_theta, 0.05);
  EXPECT_EQ(r.summary_json, read_all(tmp.path / "o" / "summary.json"));
  const json j = json::parse(r.summary_json);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["scenario"]["phases"][0]["controller"], "external");
}

TEST(RunToDirectory, WithoutTheControllerAnExternalPhaseIsAnInputError) {
  TmpDir tmp;
  RunOptions opts;
  opts.out_dir = (tmp.path / "o").string();
  opts.progress = false;
  std::ostringstream log;
  try {
    (void)run_to_directory(external_scenario(), opts, log);
    FAIL() << "ran without the external controller";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phases[0].controller.kind = external: needs a Controller supplied"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp.path / "o"));
}

TEST(RunToDirectory, AFailingControllerIsPublishedAsAFailureUpToTheLastGoodState) {
  TmpDir tmp;
  ScenarioSpec spec = external_scenario();
  spec.output.sample_every = 2.5e-3;  // rows at steps 0, 25, ..., 100: the failure falls between rows
  Constant law(13);  // commands at steps 0, 10, ...: the 13th, at step 120 (t = 0.012 s), is NaN
  RunOptions opts;
  opts.out_dir = (tmp.path / "o").string();
  opts.progress = false;
  opts.external = {&law};
  std::ostringstream log;
  const RunOutcome r = run_to_directory(spec, opts, log);
  EXPECT_EQ(r.status, RunStatus::kControllerFailed);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.steps, 120);
  EXPECT_EQ(r.t_end, 0.012);
  EXPECT_EQ(r.message, "controller 'constant' failed at t = 0.012 s: returned a non-finite torque (nan, 0)");
  ASSERT_TRUE(fs::exists(tmp.path / "o" / "summary.json")) << "published";
  // timeseries.csv: whole rows up to the last good state, t = 0, 0.0025, ..., 0.01 < t_fail
  std::ifstream ts(tmp.path / "o" / "timeseries.csv");
  std::string header, line, last;
  ASSERT_TRUE(std::getline(ts, header));
  const auto cells = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  int rows = 0;
  while (std::getline(ts, line)) {
    EXPECT_EQ(cells(line), cells(header)) << line;
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 5);
  const double t_last = std::stod(last.substr(0, last.find(',')));
  EXPECT_EQ(t_last, 0.01);
  EXPECT_LT(t_last, 0.012);
  const json j = json::parse(read_all(tmp.path / "o" / "summary.json"));
  EXPECT_EQ(j["status"], "controller_failed");
  EXPECT_EQ(j["message"], r.message);
  EXPECT_EQ(j["failed_at"], 0.012);
  EXPECT_EQ(j["t_end"], 0.012);
  EXPECT_EQ(j["final"]["values"]["t"], 0.012);  // the final (valid) state
  EXPECT_EQ(j["final"]["values"]["tau_theta"], 0.05);
  // shapes.csv holds the snapshots reached: t = 0 and 0.01
  std::ifstream sh(tmp.path / "o" / "shapes.csv");
  std::set<std::string> times;
  ASSERT_TRUE(std::getline(sh, line));
  while (std::getline(sh, line)) times.insert(line.substr(0, line.find(',')));
  EXPECT_EQ(times, (std::set<std::string>{"0", "0.01"}));
}

TEST(RunToDirectory, ARunWhoseFirstCommandFailsIsPublishedWithItsTZeroState) {
  TmpDir tmp;
  Constant law(1);
  RunOptions opts;
  opts.out_dir = (tmp.path / "o").string();
  opts.progress = false;
  opts.external = {&law};
  StepCounter counter;
  opts.observers = {&counter};
  std::ostringstream log;
  const RunOutcome r = run_to_directory(external_scenario(), opts, log);
  EXPECT_EQ(r.status, RunStatus::kControllerFailed);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(counter.starts, 1);
  EXPECT_EQ(counter.steps, 0);
  EXPECT_EQ(counter.finishes, 1);
  const json j = json::parse(read_all(tmp.path / "o" / "summary.json"));
  EXPECT_EQ(j["status"], "controller_failed");
  EXPECT_EQ(j["message"], "controller 'constant' failed at t = 0 s: returned a non-finite torque (nan, 0)");
  EXPECT_EQ(j["failed_at"], 0.0);
}

// an in-memory recorder built from the shared pieces: the schedule's rows and snapshots, run_summary_json
struct MemoryRecorder : RunObserver {
  const ScenarioSpec* spec = nullptr;
  std::unique_ptr<Monitor> monitor;
  RecordSchedule schedule;
  std::vector<double> row;
  std::vector<char> present;
  std::vector<double> row_times, snapshot_times;
  std::string summary;
  void record(const Model& m, const Data& d) {
    if (schedule.row_due(d.step)) {
      monitor->evaluate(m, d, row, present);
      row_times.push_back(d.t);
    }
    if (schedule.snapshot_due(d.step)) snapshot_times.push_back(d.t);
  }
  void on_start(const Model& m, const Data& d) override {
    monitor = std::make_unique<Monitor>(m);
    schedule = RecordSchedule(*spec, m);
    record(m, d);
  }
  void on_step(const Model& m, const Data& d) override { record(m, d); }
  void on_finish(const Model& m, const Data& d, const RunSummary& s) override {
    if (summary_reads_final_state(d.status)) monitor->evaluate(m, d, row, present);
    summary = run_summary_json(*spec, m, d, s, monitor->names(), row, present, 0.0);
  }
};

TEST(RunToDirectory, AnotherRecorderWithTheSharedScheduleAndSummaryRecordsTheSame) {
  TmpDir tmp;
  ScenarioSpec spec = external_scenario();
  spec.output.sample_every = 2.5e-3;  // 25 steps
  spec.output.snapshot_every = 0.02;
  Constant law;
  MemoryRecorder mem;
  mem.spec = &spec;
  RunOptions opts;
  opts.out_dir = (tmp.path / "o").string();
  opts.progress = false;
  opts.external = {&law};
  opts.observers = {&mem};
  std::ostringstream log;
  const RunOutcome r = run_to_directory(spec, opts, log);
  ASSERT_EQ(r.status, RunStatus::kFinished);
  std::ifstream ts(tmp.path / "o" / "timeseries.csv");
  std::string line;
  std::getline(ts, line);
  std::vector<double> file_times;
  while (std::getline(ts, line)) file_times.push_back(std::stod(line.substr(0, line.find(','))));
  EXPECT_EQ(mem.row_times, file_times);
  EXPECT_EQ(mem.row_times.size(), 21u);  // steps 0, 25, ..., 500
  std::ifstream sh(tmp.path / "o" / "shapes.csv");
  std::getline(sh, line);
  std::vector<double> shape_times;
  while (std::getline(sh, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (shape_times.empty() || shape_times.back() != t) shape_times.push_back(t);
  }
  EXPECT_EQ(mem.snapshot_times, shape_times);
  EXPECT_EQ(mem.snapshot_times, (std::vector<double>{0.0, 0.01, 0.02, 0.04}));
  // the same summary, but for the wall time
  json a = json::parse(mem.summary), b = json::parse(r.summary_json);
  a["wall_seconds"] = 0;
  b["wall_seconds"] = 0;
  EXPECT_EQ(a, b);
}

TEST(RecordSchedule, RowsAndSnapshotsOfTheOutputSection) {
  // 10 steps of dt = 1 ms; a row every 3 steps and the last step; snapshots at t = 4, 2, 4 ms and every 5 ms
  const char* yaml = R"yaml(name: schedule
integrator: {dt: 1.0e-3}
phases:
  - {name: only, duration: 0.01}
output: {sample_every: 3.0e-3, snapshots: [0.004, 0.002, 0.004], snapshot_every: 5.0e-3}
)yaml";
  Diagnostics diags;
  const ScenarioSpec spec = parse_scenario(yaml, {}, diags);
  ASSERT_TRUE(diags.ok()) << diags.to_string();
  const Model m = compile(spec);
  ASSERT_EQ(m.total_steps, 10);
  RecordSchedule rs(spec, m);
  EXPECT_EQ(rs.every(), 3);
  EXPECT_EQ(rs.snapshot_steps(), (std::vector<long long>{0, 2, 4, 5, 10}));
  std::vector<long long> rows, snaps;
  for (long long k = 0; k <= 10; ++k) {
    if (rs.row_due(k)) rows.push_back(k);
    if (rs.snapshot_due(k)) snaps.push_back(k);
  }
  EXPECT_EQ(rows, (std::vector<long long>{0, 3, 6, 9, 10}));
  EXPECT_EQ(snaps, (std::vector<long long>{0, 2, 4, 5, 10}));
  EXPECT_FALSE(rs.snapshot_due(10)) << "each snapshot once";
  // a run observed from step 3 on skips the snapshots before it; reset() rewinds
  rs.reset();
  snaps.clear();
  for (long long k = 3; k <= 10; ++k)
    if (rs.snapshot_due(k)) snaps.push_back(k);
  EXPECT_EQ(snaps, (std::vector<long long>{4, 5, 10}));
}

}  // namespace
}  // namespace tentacle
