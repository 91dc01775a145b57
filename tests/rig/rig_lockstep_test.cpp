// End to end, lockstep: `tentacle rig serve --lockstep` and `tentacle rig control` over loopback UDP against the
// offline `tentacle run` of the same scenario (issue: the lockstep run directory equals the offline one bit for
// bit), the faults a lockstep rig can inject, and bad input (exit 2, every problem named).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "rig/rig_process.hpp"

namespace tentacle::test {
namespace {

const std::string kLink = "udp://127.0.0.1:";

// summary.json without its wall-clock field
nlohmann::json without_wall(nlohmann::json j) {
  j.erase("wall_seconds");
  return j;
}

struct Lockstep {
  CliResult offline, control;
  int serve_rc = -1;
  std::string serve_err;
};

// the offline run (off/), the rig's run (rig/) and the runtime's (ctl/), all with `sets`
Lockstep run_lockstep(const TempDir& dir, const std::string& scenario, const std::vector<std::string>& sets,
                      const std::vector<std::string>& serve_extra = {}) {
  Lockstep r;
  r.offline = run_cli(dir.path(), concat({"run", scenario, "--out", "off", "--quiet"}, sets));
  Background serve(dir.path(), concat(concat({"rig", "serve", scenario, "--lockstep", "--port", "0", "--out", "rig"}, sets), serve_extra), "serve");
  const int port = serve.port();
  EXPECT_GT(port, 0) << serve.err();
  r.control = run_cli(dir.path(), concat({"rig", "control", scenario, "--link", kLink + std::to_string(port), "--out", "ctl"}, sets));
  r.serve_rc = serve.wait();
  r.serve_err = serve.err();
  return r;
}

// the runtime's readings and commands against the offline run's columns of the same name: readings at the same
// t; the command sent at instant j is the offline tau_cmd recorded at the next instant (held over the period
// between them)
// (offline_command: the offline column of the command, tau_cmd_theta on the chain, tau_theta on the distributed plant
// where the command is the torque applied)
void expect_runtime_matches_offline(const TempDir& dir, const std::vector<std::string>& readings,
                                    const std::string& offline_command = "tau_cmd_theta") {
  const Csv off = read_csv(dir / "off/timeseries.csv"), ctl = read_csv(dir / "ctl/timeseries.csv");
  const auto at = rows_by_time(off);
  ASSERT_FALSE(ctl.rows.empty());
  const auto cell = [](const Csv& c, std::size_t row, const std::string& name) {
    return c.rows[row][static_cast<std::size_t>(c.column(name))];
  };
  for (const auto& name : readings) {
    ASSERT_GE(ctl.column(name), 0) << name;
    ASSERT_GE(off.column(name), 0) << name;
  }
  ASSERT_GE(off.column(offline_command), 0) << offline_command;
  std::size_t compared = 0, commands = 0, mismatches = 0;
  for (std::size_t j = 0; j < ctl.rows.size(); ++j) {
    const auto it = at.find(cell(ctl, j, "t"));
    if (it == at.end()) continue;
    for (const auto& name : readings) {
      ++compared;
      if (cell(ctl, j, name) != cell(off, it->second, name) && ++mismatches <= 5)
        ADD_FAILURE() << name << " at t = " << cell(ctl, j, "t") << ": runtime " << cell(ctl, j, name) << ", offline "
                      << cell(off, it->second, name);
    }
    if (j + 1 < ctl.rows.size()) {
      const auto next = at.find(cell(ctl, j + 1, "t"));
      if (next == at.end()) continue;
      ++commands;
      if (cell(ctl, j, "tau_cmd_theta") != cell(off, next->second, offline_command) && ++mismatches <= 5)
        ADD_FAILURE() << "the command sent at t = " << cell(ctl, j, "t") << ": runtime " << cell(ctl, j, "tau_cmd_theta")
                      << ", offline " << cell(off, next->second, offline_command);
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GE(compared, readings.size() * (off.rows.size() - 1));  // every offline row was an instant of the runtime
  EXPECT_GE(commands, (off.rows.size() - 1) / 11);
}

void expect_directories_equal(const TempDir& dir) {
  // byte for byte (the first differing line is named, not the whole files)
  for (const char* f : {"resolved.yaml", "timeseries.csv", "shapes.csv"}) {
    const std::string a = read_text(dir / (std::string("rig/") + f)), b = read_text(dir / (std::string("off/") + f));
    if (a == b) continue;
    std::istringstream ia(a), ib(b);
    std::string la, lb;
    int line = 0;
    while (std::getline(ia, la) && std::getline(ib, lb) && la == lb) ++line;
    ADD_FAILURE() << f << " differs from line " << line + 1 << ":\n  rig:     " << la.substr(0, 300)
                  << "\n  offline: " << lb.substr(0, 300);
  }
  EXPECT_TRUE(without_wall(read_json(dir / "rig/summary.json")) == without_wall(read_json(dir / "off/summary.json")))
      << "summary.json differs";
}

TEST(RigLockstep, ExperimentOnTheChainEqualsTheOfflineRunBitForBit) {
  // the Section 6 experiment: tendons driven by the DC motor, two pneumatic locks, two thick films, Theorem 2 on
  // film 1, a lock phase holding the last command, Theorem 2 on film 2 (each phase designed by the runtime)
  TempDir dir;
  const Lockstep r = run_lockstep(dir, experiment(), experiment_sets("0.4", "0.1", "0.4"));
  ASSERT_EQ(r.offline.rc, 0) << r.offline.err;
  ASSERT_EQ(r.control.rc, 0) << r.control.err;
  ASSERT_EQ(r.serve_rc, 0) << r.serve_err;
  expect_directories_equal(dir);
  expect_runtime_matches_offline(dir, {"film0_kappa", "film0_kappa_rate", "film0_counts", "film1_kappa",
                                       "film1_kappa_rate", "film1_counts", "current_theta", "pressure0", "pressure1"});
  const auto s = read_json(dir / "ctl/summary.json");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["mode"], "lockstep");
  EXPECT_EQ(s["instants"], 900);
  EXPECT_EQ(s["instants_scheduled"], 900);
  EXPECT_TRUE(s["safety"]["events"].empty());
  EXPECT_EQ(s["packets"]["lost"], 0);
  EXPECT_EQ(s["packets"]["corrupt"], 0);
  EXPECT_EQ(read_csv(dir / "ctl/timing.csv").rows.size(), 900u);
}

TEST(RigLockstep, ChainWithTheAngleNetworkAndTheorem1EqualsTheOfflineRun) {
  // Problem A, Sequence 1 on the chain: three angle-network sensors, Theorem 1 at 10 kHz (one step a period)
  TempDir dir;
  const std::string sc = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/chain/seq1.yaml";
  const Lockstep r = run_lockstep(dir, sc, {"--set", "phases[0].duration=0.15", "--set", "output.snapshots=[0.0,0.15]",
                                            "--set", "output.sample_every=0"});
  ASSERT_EQ(r.offline.rc, 0) << r.offline.err;
  ASSERT_EQ(r.control.rc, 0) << r.control.err;
  ASSERT_EQ(r.serve_rc, 0) << r.serve_err;
  expect_directories_equal(dir);
  expect_runtime_matches_offline(dir, {"y0_theta", "y1_theta", "y2_theta", "yrate0_theta", "yrate2_theta",
                                       "kappa_m_theta", "kappa_m_rate_theta"});
  EXPECT_EQ(read_json(dir / "ctl/summary.json")["instants"], 1500);
}

TEST(RigLockstep, TheDistributedPlantAtFourKilohertzEqualsTheOfflineRun) {
  // the paper's Sequence 1 on the PDE (N = 96), Theorem 1 sampled at 4 kHz (at 1 kHz its ZOH loop is unstable):
  // the rig's frames carry the 97 node angles, the three network readings and the tip sensor
  TempDir dir;
  const std::string sc = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/seq1.yaml";
  const Lockstep r = run_lockstep(dir, sc, {"--set", "controller.timing=sampled", "--set", "controller.rate_hz=4000",
                                            "--set", "integrator.dt=2.5e-4", "--set", "phases[0].duration=0.1",
                                            "--set", "output.snapshots=[0.0,0.1]", "--set", "output.sample_every=0"});
  ASSERT_EQ(r.offline.rc, 0) << r.offline.err;
  ASSERT_EQ(r.control.rc, 0) << r.control.err;  // the paper's violent start is fast, not a spike: no safe state
  ASSERT_EQ(r.serve_rc, 0) << r.serve_err;
  expect_directories_equal(dir);
  expect_runtime_matches_offline(dir, {"y0_theta", "y1_theta", "y2_theta", "yrate1_theta", "kappa_m_theta",
                                       "kappa_m_rate_theta"}, "tau_theta");
  EXPECT_EQ(read_json(dir / "ctl/summary.json")["instants"], 400);
}

// ---- faults in lockstep: deterministic (the faults' clock is the simulated time) -----------------------------

nlohmann::json first_event(const TempDir& dir) {
  const auto s = read_json(dir / "ctl/summary.json");
  EXPECT_FALSE(s["safety"]["events"].empty()) << s.dump(2);
  return s["safety"]["events"].empty() ? nlohmann::json{} : s["safety"]["events"][0];
}

// the runtime's own rows: from the tripping instant on, every command is the safe one
void expect_safe_from(const TempDir& dir, double t_trip, const std::string& safe_state) {
  const Csv ctl = read_csv(dir / "ctl/timeseries.csv");
  const auto col = [&](const char* n) { return static_cast<std::size_t>(ctl.column(n)); };
  std::size_t safe_rows = 0;
  for (const auto& row : ctl.rows) {
    const double t = number(row[col("t")]);
    if (t < t_trip - 1e-12) {
      EXPECT_EQ(row[col("safe")], "0") << "t = " << t;
      continue;
    }
    ++safe_rows;
    EXPECT_EQ(row[col("safe")], "1") << "t = " << t;
    EXPECT_EQ(number(row[col("tau_cmd_theta")]), 0.0) << "t = " << t;
    EXPECT_EQ(number(row[col("current_cmd_theta")]), 0.0) << "t = " << t;
    if (safe_state == "lock_all") {
      EXPECT_EQ(number(row[col("pressure_cmd0")]), 7.0e5) << "t = " << t;
      EXPECT_EQ(number(row[col("pressure_cmd1")]), 7.0e5) << "t = " << t;
    }
  }
  EXPECT_GT(safe_rows, 0u);
}

Lockstep run_fault(const TempDir& dir, const std::string& faults, const std::vector<std::string>& extra) {
  return run_lockstep(dir, experiment(), concat(experiment_sets("0.4", "0.1", "0.4"), extra), {"--faults", faults});
}

// a lockstep run with `faults` whose runtime must end safe (exit 1) with `cause` as its first event: that event
nlohmann::json tripped(const TempDir& dir, const std::string& faults, const std::vector<std::string>& extra,
                       const std::string& cause, Lockstep* run = nullptr) {
  const Lockstep r = run_fault(dir, faults, extra);
  EXPECT_EQ(r.control.rc, 1) << r.control.err;
  const auto e = first_event(dir);
  EXPECT_EQ(e["cause"], cause);
  if (run != nullptr) *run = r;
  return e;
}

TEST(RigLockstepFaults, ASpikeOnTheAngleNetworkIsNotMistakenForFastMotion) {
  // Sequence 1 on the PDE: the readings move fast at the start (the tip curvature by several rad/m per period),
  // which their rate readings predict; the spike at 0.05 s (0.2 rad m on every network reading) they do not
  TempDir dir;
  const std::string sc = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/seq1.yaml";
  const Lockstep r = run_lockstep(dir, sc, {"--set", "controller.timing=sampled", "--set", "controller.rate_hz=4000",
                                            "--set", "integrator.dt=2.5e-4", "--set", "phases[0].duration=0.1",
                                            "--set", "output.snapshots=[0.0,0.1]"},
                                  {"--faults", "spike=0.05:0.2"});
  EXPECT_EQ(r.control.rc, 1) << r.control.err;
  const auto e = first_event(dir);
  EXPECT_EQ(e["cause"], "sensor_spike");
  EXPECT_DOUBLE_EQ(e["t"].get<double>(), 0.05);
  EXPECT_NEAR(e["value"].get<double>(), 0.2, 0.01);  // the jump beyond the rates' prediction
}

TEST(RigLockstepFaults, ASpikeTripsTheSafeStateAtTheFrameItArrivesIn) {
  TempDir dir;
  Lockstep r;
  const auto e = tripped(dir, "spike=0.25:2", {"--set", "rig.safe_state=lock_all"}, "sensor_spike", &r);
  EXPECT_DOUBLE_EQ(e["t"].get<double>(), 0.25);  // the spiked frame's own instant: the same period
  EXPECT_NEAR(std::abs(e["value"].get<double>()), 2.0, 0.1);  // the jump of the film reading (> 1 rad/m), rad/m
  expect_safe_from(dir, 0.25, "lock_all");
  EXPECT_NE(r.control.err.find("sensor_spike at t = 0.25 s"), std::string::npos) << r.control.err;
  // the rig applied it: from the next step the motor current decays to zero and the valves open to the supply
  const Csv rig = read_csv(dir / "rig/timeseries.csv");
  const auto value = [&](double t, const char* name) {
    for (const auto& row : rig.rows)
      if (number(row[0]) >= t - 1e-9) return number(row[static_cast<std::size_t>(rig.column(name))]);
    ADD_FAILURE() << "no row at t = " << t;
    return 0.0;
  };
  EXPECT_NE(value(0.25, "tau_cmd_theta"), 0.0);
  EXPECT_EQ(value(0.251, "tau_cmd_theta"), 0.0);  // the step after the spiked frame
  EXPECT_LT(value(0.25, "pressure0"), 1.0e3);   // segment 1 free in step 1
  EXPECT_GT(value(0.35, "pressure0"), 6.0e5);   // locked by the safe state (the valve's lag: 0.05 s)
}

TEST(RigLockstepFaults, AStuckFilmIsCaughtByItsDisagreementWithTheAngleSamples) {
  TempDir dir;
  const auto e = tripped(dir, "stuck=0.05:0.5", {"--set", "rig.stuck_frames=2", "--set", "rig.max_film_disagreement=0.05",
                                                 "--set", "rig.safe_state=lock_all"}, "stuck_sensor");
  const double t = e["t"].get<double>();
  EXPECT_GE(t, 0.05);
  EXPECT_LE(t, 0.1);  // film 1 moves at about 5 rad/m/s then: 0.05 rad/m within a few periods
  EXPECT_GT(e["value"].get<double>(), 0.05);
  expect_safe_from(dir, t, "lock_all");
}

TEST(RigLockstepFaults, ASaturatingMotorIsCaughtWithinTheCurrentLoopsRiseTime) {
  TempDir dir;
  const auto e = tripped(dir, "saturate=0.3", {"--set", "rig.safe_state=lock_all"}, "motor_saturated");
  const double t = e["t"].get<double>();
  EXPECT_GE(t, 0.3);
  EXPECT_LE(t, 0.304);  // 95 % of the limit (3 tau_e = 1.5 ms) seen in two frames
  EXPECT_GE(e["value"].get<double>(), 0.95 * 3.0);
  expect_safe_from(dir, t, "lock_all");
}

TEST(RigLockstepFaults, ACorruptFrameIsRejectedCountedAndTripsTheSafeState) {
  TempDir dir;
  Lockstep r;
  const auto e = tripped(dir, "corrupt=0.01,seed=3", {"--set", "rig.safe_state=lock_all"}, "corrupt_frame", &r);
  const auto s = read_json(dir / "ctl/summary.json");
  EXPECT_GE(s["packets"]["corrupt"].get<int>(), 1);
  EXPECT_EQ(s["link"]["corrupt"], s["packets"]["corrupt"]);
  EXPECT_EQ(s["instants"], 900);  // the rig re-sent the frame: the exchange went on, safely
  expect_safe_from(dir, e["t"].get<double>(), "lock_all");
  EXPECT_NE(r.serve_err.find("frames re-sent"), std::string::npos);
}

TEST(RigLockstepFaults, ZeroCurrentSafeStateLetsTheRigRelaxWithoutFailing) {
  // the default safe state on the chain: zero motor current, segment 1 still locked in step 2 (the chain's
  // friction active set cycled here until issue 10's fix: the plant must survive its own safe state)
  TempDir dir;
  Lockstep r;
  tripped(dir, "spike=0.45:2", {}, "sensor_spike", &r);
  EXPECT_EQ(r.serve_rc, 0) << r.serve_err;  // the plant ran to the end
  EXPECT_EQ(read_json(dir / "rig/summary.json")["status"], "ok");
  expect_safe_from(dir, 0.45, "zero_current");
}

TEST(RigLockstepFaults, ResumingKeepsTheRateLimitAndDoesNotFlap) {
  // recovery = resume: the law comes back 10 instants after the spike, its first commands rate-limited from the
  // safe command (0), and the rig's safe flag (the echo of the safe commands) does not trip it again
  TempDir dir;
  const double rate = 100.0;  // N m/s: 0.1 N m per 1 ms period
  tripped(dir, "spike=0.2:5", {"--set", "controller.torque_rate_limit=100", "--set", "rig.recovery=resume"},
          "sensor_spike");
  const auto s = read_json(dir / "ctl/summary.json");
  ASSERT_EQ(s["safety"]["events"].size(), 2u) << s["safety"].dump(2);
  EXPECT_EQ(s["safety"]["events"][1]["cause"], "resumed");
  const Csv ctl = read_csv(dir / "ctl/timeseries.csv");
  const auto col = static_cast<std::size_t>(ctl.column("tau_cmd_theta"));
  double worst = 0.0;
  for (std::size_t j = 1; j < ctl.rows.size(); ++j) {
    if (number(ctl.rows[j][static_cast<std::size_t>(ctl.column("safe"))]) != 0.0) continue;  // the safe command: 0 at once
    worst = std::max(worst, std::abs(number(ctl.rows[j][col]) - number(ctl.rows[j - 1][col])));
  }
  EXPECT_LE(worst, rate * 1e-3 * (1 + 1e-12));
  EXPECT_EQ(s["status"], "safe");  // it passed through the safe state
}

TEST(RigLockstepFaults, TheBrakesHoldWhatTheyHeldWhenTheSafeStateBegan) {
  // zero_current trips at 0.3 s in step 1 (segment 1 free, segment 2 locked); the schedule would lock segment 1 at
  // 0.4 s and release segment 2 at 0.5 s: the safe commands keep the pressures of the trip instead
  TempDir dir;
  tripped(dir, "spike=0.3:2", {}, "sensor_spike");
  const Csv ctl = read_csv(dir / "ctl/timeseries.csv");
  std::size_t after = 0;
  for (const auto& row : ctl.rows) {
    if (number(row[0]) < 0.3 - 1e-12) continue;
    ++after;
    EXPECT_EQ(number(row[static_cast<std::size_t>(ctl.column("pressure_cmd0"))]), 0.0) << row[0];
    EXPECT_EQ(number(row[static_cast<std::size_t>(ctl.column("pressure_cmd1"))]), 7.0e5) << row[0];
  }
  EXPECT_EQ(after, 600u);
}

// ---- bad input: exit 2, every problem named ---------------------------------------------------------------

TEST(RigBadInput, ControlNamesEveryProblemAtOnce) {
  TempDir dir;
  const std::string seq1 = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/seq1.yaml";
  const CliResult r = run_cli(dir.path(), {"rig", "control", seq1, "--link", "tcp://localhost", "--rate", "3000",
                                           "--set", "rig.watchdog_periods=0", "--set", "rig.safe_state=lock_all"});
  EXPECT_EQ(r.rc, 2);
  for (const char* expect : {"--link = tcp://localhost: ", "--rate = 3000: the period 1/rate must be a whole number",
                             "rig.watchdog_periods = 0: must be >= 1",
                             "rig.safe_state = lock_all: needs the chain's pneumatic locks"})
    EXPECT_NE(r.err.find(expect), std::string::npos) << "missing: " << expect << "\n" << r.err;
}

TEST(RigBadInput, AContinuousOrExternalControllerCannotRunOnARig) {
  TempDir dir;
  const std::string seq1 = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/seq1.yaml";
  const CliResult r = run_cli(dir.path(), {"rig", "control", seq1, "--link", "udp://127.0.0.1:9", "--set",
                                           "controller.timing=continuous"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("phases[0].controller.timing = continuous: must be sampled on a rig"), std::string::npos) << r.err;
}

TEST(RigBadInput, ServeNamesEveryProblemAtOnce) {
  TempDir dir;
  const CliResult r = run_cli(dir.path(), {"rig", "serve", experiment(), "--lockstep", "--port", "70000", "--faults",
                                           "drop=2,delay=1ms,bogus=1", "--rate", "300"});
  EXPECT_EQ(r.rc, 2);
  for (const char* expect : {"--port = 70000: must be in 0..65535", "--faults.drop = 2: ", "--faults.bogus",
                             "--faults.delay = 0.001: needs --realtime", "--rate = 300: the period"})
    EXPECT_NE(r.err.find(expect), std::string::npos) << "missing: " << expect << "\n" << r.err;
}

TEST(RigBadInput, APortInUseIsNamed) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = 0;
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const int port = ntohs(a.sin_port);
  TempDir dir;
  const CliResult r = run_cli(dir.path(), {"rig", "serve", experiment(), "--port", std::to_string(port)});
  close(fd);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--port = " + std::to_string(port) + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("port " + std::to_string(port) + " in use"), std::string::npos) << r.err;
}

TEST(RigBadInput, ARigWithAnotherLayoutIsRefusedByName) {
  // the rig simulates the chain experiment; the runtime is given the chain's Sequence 1 (another layout)
  TempDir dir;
  Background serve(dir.path(), concat({"rig", "serve", experiment(), "--lockstep", "--port", "0", "--wait", "5"},
                                      experiment_sets("0.1", "0.05", "0.1")), "serve");
  const int port = serve.port();
  ASSERT_GT(port, 0);
  const std::string seq1 = std::string(TENTACLE_SOURCE_DIR) + "/scenarios/chain/seq1.yaml";
  const CliResult r = run_cli(dir.path(), {"rig", "control", seq1, "--rate", "1000", "--link",
                                           kLink + std::to_string(port), "--out", "ctl", "--wait", "3"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("link_failed (the rig announced 1 channel(s), 0 sensors, 2 films, 2 segments"),
            std::string::npos) << r.err;
  EXPECT_EQ(read_json(dir / "ctl/summary.json")["status"], "link_failed");
  kill(serve.pid(), SIGTERM);
  serve.wait();
}

}  // namespace
}  // namespace tentacle::test
