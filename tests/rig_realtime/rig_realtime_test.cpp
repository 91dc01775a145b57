// End to end, real time: `tentacle rig serve --realtime` and `tentacle rig control` on the wall clock over loopback
// UDP. The link faults (drop, duplicate, reorder, corrupt, delay, jitter, outage) are detected and put the runtime
// in its safe state; SIGINT sends the safe command and leaves a valid run directory; a 2 s run at 1 kHz completes
// and reports its jitter. These tests run alone (ctest RUN_SERIAL): they measure time.
#include <signal.h>

#include "rig/rig_process.hpp"

namespace tentacle::test {
namespace {

struct Realtime {
  int control_rc = -1, serve_rc = -1;
  std::string control_err, serve_err;
  nlohmann::json summary;
};

// a real-time run of the shortened experiment with `faults` on the rig; lock_all safe state; the deadline budget
// wide (a loaded CI machine misses deadlines: not the subject here)
Realtime run_realtime(const TempDir& dir, const std::string& faults, const std::vector<std::string>& extra = {},
                      const std::string& d1 = "0.6") {
  const auto sets = concat(concat(experiment_sets(d1, "0.05", "0.2"),
                                  {"--set", "rig.safe_state=lock_all", "--set", "rig.deadline_budget=1000"}),
                           extra);
  std::vector<std::string> serve_args = concat({"rig", "serve", experiment(), "--realtime", "--port", "0", "--wait", "20"}, sets);
  if (!faults.empty()) serve_args = concat(serve_args, {"--faults", faults});
  Background serve(dir.path(), serve_args, "serve");
  const int port = serve.port();
  EXPECT_GT(port, 0) << serve.err();
  Background control(dir.path(), concat({"rig", "control", experiment(), "--link", "udp://127.0.0.1:" + std::to_string(port),
                                         "--out", "ctl"}, sets), "control");
  Realtime r;
  r.control_rc = control.wait();
  r.serve_rc = serve.wait();
  r.control_err = control.err();
  r.serve_err = serve.err();
  if (fs::exists(dir / "ctl/summary.json")) r.summary = read_json(dir / "ctl/summary.json");
  return r;
}

bool has_cause(const nlohmann::json& s, const std::string& cause) {
  for (const auto& e : s["safety"]["events"])
    if (e["cause"] == cause) return true;
  return false;
}

// the run directory is whole and its commands are safe from the first event on
void expect_valid_and_safe_after_trip(const TempDir& dir, const Realtime& r, const std::string& cause) {
  ASSERT_FALSE(r.summary.is_null()) << r.control_err;
  EXPECT_EQ(r.control_rc, 1) << r.control_err;
  EXPECT_EQ(r.summary["status"], "safe") << r.summary.dump(2);
  EXPECT_TRUE(has_cause(r.summary, cause)) << r.summary["safety"].dump(2);
  const double t_trip = r.summary["safety"]["events"][0]["t"].get<double>();
  const Csv ctl = read_csv(dir / "ctl/timeseries.csv");
  EXPECT_EQ(static_cast<long>(ctl.rows.size()), r.summary["instants"].get<long>());
  std::size_t safe_rows = 0;
  for (const auto& row : ctl.rows) {
    if (number(row[0]) < t_trip - 1e-12) continue;
    ++safe_rows;
    EXPECT_EQ(row[static_cast<std::size_t>(ctl.column("safe"))], "1");  // from the tripping instant on
    EXPECT_EQ(number(row[static_cast<std::size_t>(ctl.column("tau_cmd_theta"))]), 0.0);
    EXPECT_EQ(number(row[static_cast<std::size_t>(ctl.column("pressure_cmd0"))]), 7.0e5);
  }
  EXPECT_GT(safe_rows, 0u);
  EXPECT_EQ(read_csv(dir / "ctl/timing.csv").rows.size(), ctl.rows.size());
  EXPECT_NE(r.serve_err.find("safe commands received"), std::string::npos) << r.serve_err;
}

TEST(RigRealtime, TwoSecondsAtOneKilohertzCompleteAndReportTheirJitter) {
  TempDir dir;
  // the watchdog wide: a simulated rig is not a real-time process, and on a loaded machine it can stall for
  // a few ms (not the subject here: the watchdog's own tests are below)
  const Realtime r = run_realtime(dir, "", {"--set", "rig.watchdog_periods=50"}, "1.75");
  ASSERT_FALSE(r.summary.is_null()) << r.control_err;
  EXPECT_EQ(r.control_rc, 0) << r.control_err << r.summary.dump(2);
  EXPECT_EQ(r.summary["status"], "ok");
  EXPECT_EQ(r.summary["mode"], "realtime");
  const auto& j = r.summary["timing"]["jitter"];
  const long instants = r.summary["instants"].get<long>();
  // the rig's clock starts first (the runtime designs the first phase after the first frame): its plant ends a few
  // periods before the runtime's schedule does
  EXPECT_GE(instants, 1950);
  EXPECT_EQ(j["count"].get<long>(), instants);
  EXPECT_GT(j["p50_ns"].get<double>(), 0.0);
  EXPECT_LE(j["p50_ns"].get<double>(), j["p99_ns"].get<double>());
  EXPECT_LE(j["p99_ns"].get<double>(), j["max_ns"].get<double>());
  EXPECT_LT(j["p50_ns"].get<double>(), 1.0e6);  // the median wake within a period of its deadline
  EXPECT_GT(r.summary["timing"]["round_trip"]["count"].get<long>(), instants / 2);
  EXPECT_EQ(r.summary["packets"]["corrupt"], 0);
  EXPECT_EQ(r.serve_rc, 0) << r.serve_err;
}

TEST(RigRealtime, AnOutageTripsTheWatchdogAfterItsPeriods) {
  TempDir dir;
  // 20 periods (20 ms): the simulated rig is an ordinary process, and a loaded machine can stall it for a few ms
  // (seen on CI: a 3-period watchdog tripped 7 ms into the run, before the outage). The outage is 100 periods.
  const Realtime r = run_realtime(dir, "outage=0.3:0.1", {"--set", "rig.watchdog_periods=20"});
  expect_valid_and_safe_after_trip(dir, r, "no_frame");
  const auto& e = r.summary["safety"]["events"][0];
  EXPECT_EQ(e["cause"], "no_frame");
  EXPECT_GE(e["value"].get<double>(), 20.0);  // rig.watchdog_periods frames missing
  // the runtime's clock starts a few ms after the rig's: the outage begins near 0.3 s on it, the trip 20 ms later
  EXPECT_GT(e["t"].get<double>(), 0.27);
  EXPECT_LT(e["t"].get<double>(), 0.4);
}

// a link fault, the cause it must trip, and the packet counters that must show it (their sum > 0)
struct LinkFault {
  const char* name;
  const char* faults;
  const char* cause;
  std::vector<const char*> counters;
};

class RigRealtimeLinkFault : public testing::TestWithParam<LinkFault> {};

TEST_P(RigRealtimeLinkFault, IsCountedAndTripsTheSafeState) {
  const LinkFault& f = GetParam();
  TempDir dir;
  const Realtime r = run_realtime(dir, f.faults);
  expect_valid_and_safe_after_trip(dir, r, f.cause);
  long seen = 0;
  for (const char* c : f.counters) seen += r.summary["packets"][c].get<long>();
  EXPECT_GT(seen, 0) << r.summary["packets"].dump();
}

INSTANTIATE_TEST_SUITE_P(
    Faults, RigRealtimeLinkFault,
    testing::Values(LinkFault{"drop", "drop=0.5,seed=2", "no_frame", {"lost"}},
                    LinkFault{"duplicate", "dup=0.05,seed=4", "stale_frame", {"duplicated"}},
                    // a frame held back past the next one arrives within the same period: the newer is taken, the
                    // older refused
                    LinkFault{"reorder", "reorder=0.05,seed=5", "out_of_order_frame", {"reordered", "late"}},
                    LinkFault{"corrupt", "corrupt=0.02,seed=6", "corrupt_frame", {"corrupt"}}),
    [](const testing::TestParamInfo<LinkFault>& i) { return std::string(i.param.name); });

TEST(RigRealtime, ADelayedLinkIsStale) {
  TempDir dir;
  const Realtime r = run_realtime(dir, "delay=10ms");
  expect_valid_and_safe_after_trip(dir, r, "stale_frame");
  EXPECT_GT(r.summary["timing"]["round_trip"]["p50_ns"].get<double>(), 1.0e7);  // the 10 ms show in the round trip
}

TEST(RigRealtime, JitterOnTheLinkIsStale) {
  TempDir dir;
  const Realtime r = run_realtime(dir, "jitter=20ms,seed=7");
  expect_valid_and_safe_after_trip(dir, r, "stale_frame");
}

TEST(RigRealtime, SigintSendsTheSafeCommandAndLeavesAValidRunDirectory) {
  TempDir dir;
  const auto sets = experiment_sets("3", "0.05", "1");
  Background serve(dir.path(), concat({"rig", "serve", experiment(), "--realtime", "--port", "0", "--wait", "20"}, sets), "serve");
  const int port = serve.port();
  ASSERT_GT(port, 0) << serve.err();
  Background control(dir.path(), concat({"rig", "control", experiment(), "--link", "udp://127.0.0.1:" + std::to_string(port),
                                         "--out", "ctl"}, sets), "control");
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  kill(control.pid(), SIGINT);
  EXPECT_EQ(control.wait(20), 130) << control.err();  // 128 + SIGINT, as `tentacle run`
  const auto s = read_json(dir / "ctl/summary.json");
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_TRUE(has_cause(s, "interrupted"));
  const Csv ctl = read_csv(dir / "ctl/timeseries.csv");
  EXPECT_EQ(static_cast<long>(ctl.rows.size()), s["instants"].get<long>());
  EXPECT_LT(s["instants"].get<long>(), 4050);
  kill(serve.pid(), SIGTERM);
  EXPECT_EQ(serve.wait(20), 143) << serve.err();
  // the rig received the safe command (the final one, kCommandSafe | kCommandFinal)
  const std::string err = serve.err();
  const auto at = err.find(" safe commands received");
  ASSERT_NE(at, std::string::npos) << err;
  const auto start = err.rfind(' ', at - 1);
  EXPECT_GE(std::stoi(err.substr(start + 1, at - start - 1)), 1) << err;
}

}  // namespace
}  // namespace tentacle::test
