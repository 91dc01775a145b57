// Live physics commands (target, push, lock, unlock) over the socket on a chain run: malformed values and commands
// the run cannot apply get an error back, the applied ones are acknowledged at the step they took effect at and
// logged; replaying the log (view/command_log.hpp) reproduces the run directory bit for bit. The log's parser
// names every problem of a bad file as FILE:LINE.
#include <gtest/gtest.h>

#include <thread>

#include "tentacle/io/run_writer.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/view/command_log.hpp"
#include "tentacle/view/live_stream.hpp"
#include "tentacle/view/view_server.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

ScenarioSpec chain_spec() {
  Diagnostics d;
  ScenarioSpec s = load_scenario_file(std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/experiment.yaml",
                                      {"phases[0].duration=0.08", "phases[1].duration=0.01", "phases[2].duration=0.01",
                                       "output.snapshots=[0.0, 0.05, 0.09]"},
                                      d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  return s;
}

nlohmann::json summary_without_wall(const fs::path& p) {
  nlohmann::json j = nlohmann::json::parse(read_text(p));
  j.erase("wall_seconds");
  return j;
}

// waits for a paused frame at `step`
void wait_paused_at(WsClient& ws, int step) {
  for (int i = 0; i < 200; ++i) {
    const auto m = ws.next_matching(2, "", 10.0);
    ASSERT_EQ(m.opcode, 2) << "no frame at step " << step;
    const Tvf f = decode_tvf(m.data);
    if (f.header["step"] == step && f.header["paused"] == true) return;
  }
  FAIL() << "no paused frame at step " << step;
}

TEST(LivePhysics, CommandsOverTheSocketAreLoggedAndReplayExactly) {
  TempDir tmp;
  const ScenarioSpec spec = chain_spec();
  const auto model = std::make_shared<const Model>(compile(spec));
  view::LiveOptions lo;
  lo.as_fast = true;
  lo.start_paused = true;
  lo.physics = true;
  view::LiveStream live(spec, *model, lo);
  view::ServerOptions so;
  so.web_dir = stub_web_dir(tmp.path());
  so.token = "t";
  view::ViewServer server(so, {}, &live);
  std::string error;
  ASSERT_TRUE(server.start(error)) << error;
  const std::string host = "127.0.0.1:" + std::to_string(server.port());

  RunOptions ro;
  ro.out_dir = (tmp.path() / "live").string();
  ro.progress = false;
  ro.model = model;
  ro.observers.push_back(&live);
  ro.perturbation = &live;
  RunOutcome outcome;
  std::thread runner([&] { outcome = run_to_directory(spec, ro, std::cerr); });

  WsClient ws(server.port(), "/api/live?token=t", host, "http://" + host);
  ASSERT_EQ(ws.status(), 101) << ws.head();
  const auto error_of = [&](const std::string& cmd) {
    ws.send_text(cmd);
    return nlohmann::json::parse(ws.next_matching(1, "\"error\"").data)["message"].get<std::string>();
  };
  const auto ack_of = [&](const std::string& cmd) {
    ws.send_text(cmd);
    return nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data);
  };
  // malformed values: an error each, nothing applied or logged
  EXPECT_EQ(error_of(R"({"type":"push","value":[1,2]})"),
            "push: value must be [fx, fy, fz], three finite numbers (N, world frame)");
  EXPECT_EQ(error_of(R"({"type":"push","value":[1,"x",2]})"),
            "push: value must be [fx, fy, fz], three finite numbers (N, world frame)");
  EXPECT_EQ(error_of(R"({"type":"target","value":"high"})"),
            "target: value must be a finite number or [kappa_theta, kappa_q] (rad/m)");
  EXPECT_EQ(error_of(R"({"type":"target","value":[1,2,3]})"),
            "target: value must be a finite number or [kappa_theta, kappa_q] (rad/m)");
  EXPECT_EQ(error_of(R"({"type":"lock","segment":0})"), "lock: segment must be an integer >= 1 (1-based)");
  EXPECT_EQ(error_of(R"({"type":"unlock"})"), "unlock: segment must be an integer >= 1 (1-based)");
  // well-formed but not for this run: refused by the run (sim/perturbation.hpp), with the step
  {
    ws.send_text(R"({"type":"lock","segment":3})");
    const auto e = nlohmann::json::parse(ws.next_matching(1, "\"error\"").data);
    EXPECT_EQ(e["command"], "lock");
    EXPECT_EQ(e["step"], 0);
    EXPECT_EQ(e["message"], "lock: segment must be in 1..2, got 3");
  }
  // while paused at step 0: applied at once, acknowledged at step 0
  auto a = ack_of(R"({"type":"target","value":1.0})");
  EXPECT_EQ(a["command"], "target");
  EXPECT_EQ(a["step"], 0);
  EXPECT_EQ(a["value"], nlohmann::json::array({1.0, 0.0}));
  EXPECT_EQ(ack_of(R"({"type":"step","n":20})")["step"], 0);
  wait_paused_at(ws, 20);
  a = ack_of(R"({"type":"push","value":[0.0,0.0,-0.25]})");
  EXPECT_EQ(a["step"], 20);
  EXPECT_EQ(a["value"], nlohmann::json::array({0.0, 0.0, -0.25}));
  a = ack_of(R"({"type":"unlock","segment":2})");
  EXPECT_EQ(a["step"], 20);
  EXPECT_EQ(a["segment"], 2);
  EXPECT_EQ(ack_of(R"({"type":"step","n":15})")["step"], 20);
  wait_paused_at(ws, 35);
  EXPECT_EQ(ack_of(R"({"type":"lock","segment":2})")["step"], 35);
  EXPECT_EQ(ack_of(R"({"type":"push","value":[0,0,0]})")["step"], 35);
  EXPECT_EQ(ack_of(R"({"type":"target","value":[0.5,0]})")["step"], 35);
  EXPECT_EQ(ack_of(R"({"type":"resume"})")["step"], 35);
  EXPECT_NE(ws.next_matching(1, "\"end\"", 60.0).data.find("\"status\":\"ok\""), std::string::npos);
  runner.join();
  ws.close_now();
  server.stop();
  ASSERT_EQ(outcome.status, RunStatus::kFinished) << outcome.message;

  const std::string log = live.commands_csv();
  EXPECT_EQ(log,
            "step,t,command,value\n"
            "0,0,target,1 0\n"
            "0,0,step,20\n"
            "20,0.02,push,0 0 -0.25\n"
            "20,0.02,unlock,2\n"
            "20,0.02,step,15\n"
            "35,0.035,lock,2\n"
            "35,0.035,push,0 0 0\n"
            "35,0.035,target,0.5 0\n"
            "35,0.035,resume,\n");

  // the replay: the physics rows at their steps, the pacing rows ignored
  Diagnostics diags;
  auto commands = view::parse_command_log(log, "commands.csv", *model, diags);
  ASSERT_TRUE(commands) << diags.to_string();
  EXPECT_EQ(commands->size(), 6u);
  view::CommandReplay replay(std::move(*commands), "commands.csv");
  RunOptions rr;
  rr.out_dir = (tmp.path() / "replay").string();
  rr.progress = false;
  rr.model = model;
  rr.perturbation = &replay;
  ASSERT_EQ(run_to_directory(spec, rr, std::cerr).status, RunStatus::kFinished);
  EXPECT_EQ(replay.applied(), 6u);
  RunOptions pr;  // and without the commands: another run
  pr.out_dir = (tmp.path() / "plain").string();
  pr.progress = false;
  ASSERT_EQ(run_to_directory(spec, pr, std::cerr).status, RunStatus::kFinished);
  for (const char* f : {"timeseries.csv", "shapes.csv", "resolved.yaml"})
    EXPECT_EQ(read_text(tmp.path() / "live" / f), read_text(tmp.path() / "replay" / f)) << f;
  EXPECT_EQ(summary_without_wall(tmp.path() / "live/summary.json"), summary_without_wall(tmp.path() / "replay/summary.json"));
  EXPECT_NE(read_text(tmp.path() / "live/timeseries.csv"), read_text(tmp.path() / "plain/timeseries.csv"));
}

TEST(LivePhysics, WithoutPhysicsTheCommandsAreRefused) {
  TempDir tmp;
  const ScenarioSpec spec = chain_spec();
  const Model model = compile(spec);
  Data data = make_data(model);
  view::LiveOptions lo;
  lo.as_fast = true;
  view::LiveStream live(spec, model, lo);
  live.on_start(model, data);
  ASSERT_TRUE(live.submit({view::CommandKind::kLock, 1.0}));
  step(model, data);
  live.on_step(model, data);
  live.apply(model, data);
  view::LiveEvent e;
  bool refused = false;
  while (live.pop_event(e))
    if (e.kind == view::LiveEvent::Kind::kRefused)
      refused = std::string(e.message.data()) == "lock: this run takes no physics commands";
  EXPECT_TRUE(refused);
  EXPECT_EQ(live.commands_csv(), "step,t,command,value\n");
}

TEST(CommandLog, BadFilesNameEveryProblemByLine) {
  const Model model = compile(chain_spec());  // 100 steps of 1 ms
  Diagnostics d;
  const std::string text =
      "step,t,command,value\n"
      "0,0,target,1\n"
      "x,0,pause,\n"
      "5,0.005,push,0 0 -0.1\n"
      "3,0.003,lock,1\n"
      "7,0.007,fly,\n"
      "8,0.5,lock,1\n"
      "9,0.009,lock,0\n"
      "100,0.1,push,1 0 0\n"
      "100,0.1,speed,1000\n"
      "1,2\n";                    // 12
  EXPECT_FALSE(view::parse_command_log(text, "c.csv", model, d));
  EXPECT_EQ(d.to_string(),
            "c.csv:2: target: value = '1': must be \"kappa_theta kappa_q\" (rad/m), space-separated finite numbers\n"
            "c.csv:3: step = 'x': must be an integer >= 0\n"
            "c.csv:5: step = 3: steps must not go back (the previous row has 5)\n"
            "c.csv:6: command = 'fly': must be one of pause, resume, step, speed, target, push, lock, unlock\n"
            "c.csv:7: t = 0.5 is not step 8 times integrator.dt = 0.001 s: a log of another scenario?\n"
            "c.csv:8: lock: value = '0': must be a segment, an integer >= 1\n"
            "c.csv:9: push at step 100: the run has 100 steps; a command takes effect in the step after its own, so "
            "it must be < 100\n"
            "c.csv:10: speed: value = '1000': must be a number in 0.01..100\n"
            "c.csv:11: a row has 4 fields (step,t,command,value), got 2\n");
  Diagnostics h;
  EXPECT_FALSE(view::parse_command_log("step,t,cmd\n", "c.csv", model, h));
  EXPECT_EQ(h.to_string(), "c.csv:1: the header must be step,t,command,value, got 'step,t,cmd'\n");
  Diagnostics ok;
  const auto good = view::parse_command_log("step,t,command,value\n0,0,step,3\n3,0.003,push,0 0 -0.1\n", "c.csv",
                                            model, ok);
  ASSERT_TRUE(good) << ok.to_string();
  ASSERT_EQ(good->size(), 1u);
  EXPECT_EQ((*good)[0].step, 3);
  EXPECT_EQ((*good)[0].command.vec[2], -0.1);
}

}  // namespace
}  // namespace tentacle::test
