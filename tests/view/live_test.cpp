// Live mode in one process: the stream observer on a real run, the server's WebSocket refused with a bad Host,
// Origin or token and accepted with good ones; hello, frames, commands (step, resume, bad ones), the end, the
// final frame equal to the run's last shape, and the command log with the steps the commands took effect at.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "tentacle/io/run_writer.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/view/live_stream.hpp"
#include "tentacle/view/view_server.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

ScenarioSpec tiny_spec() {
  Diagnostics d;
  ScenarioSpec s = parse_scenario(default_scenario_yaml(),
                                  {"phases[0].duration=0.2", "output.snapshots=[0.0, 0.1, 0.2]"}, d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  return s;
}

TEST(LiveView, HandshakeChecksFramesCommandsAndTheEnd) {
  TempDir tmp;
  const ScenarioSpec spec = tiny_spec();
  const auto model = std::make_shared<const Model>(compile(spec));
  view::LiveOptions lo;
  lo.as_fast = true;
  lo.start_paused = true;  // waits at t = 0 for the page
  view::LiveStream live(spec, *model, lo);
  const auto meta = nlohmann::json::parse(live.meta_json());
  EXPECT_EQ(meta["status"], "running");
  EXPECT_EQ(meta["frames"]["points"], live.points());
  EXPECT_EQ(meta["series"].size(), static_cast<std::size_t>(live.columns()));

  view::ServerOptions so;
  so.web_dir = stub_web_dir(tmp.path());
  so.token = "live-token";
  view::ViewServer server(so, {}, &live);
  std::string error;
  ASSERT_TRUE(server.start(error)) << error;
  const int port = server.port();
  const std::string host = "127.0.0.1:" + std::to_string(port), origin = "http://" + host;

  RunOptions ro;
  ro.out_dir = (tmp.path() / "out").string();
  ro.progress = false;
  ro.model = model;
  ro.observers.push_back(&live);
  RunOutcome outcome;
  std::thread runner([&] { outcome = run_to_directory(spec, ro, std::cerr); });

  // refused upgrades: 403, no 101
  {
    WsClient bad_host(port, "/api/live?token=live-token", "evil.example:" + std::to_string(port), "");
    EXPECT_EQ(bad_host.status(), 403) << bad_host.head();
    WsClient bad_origin(port, "/api/live?token=live-token", host, "http://evil.example");
    EXPECT_EQ(bad_origin.status(), 403) << bad_origin.head();
    WsClient other_port(port, "/api/live?token=live-token", host, "http://127.0.0.1:1");
    EXPECT_EQ(other_port.status(), 403) << other_port.head();
    WsClient bad_token(port, "/api/live?token=wrong", host, origin);
    EXPECT_EQ(bad_token.status(), 403) << bad_token.head();
    WsClient no_token(port, "/api/live", host, origin);
    EXPECT_EQ(no_token.status(), 403) << no_token.head();
  }
  // the recorded-run API in live mode: run 0 is the live run
  EXPECT_EQ(http_get(port, "/api/runs/0/meta?token=live-token").body, live.meta_json());
  EXPECT_EQ(http_get(port, "/api/runs/0/frames?token=live-token").status, 404);

  WsClient ws(port, "/api/live?token=live-token", host, origin);
  ASSERT_EQ(ws.status(), 101) << ws.head();
  const auto hello = ws.next();
  ASSERT_EQ(hello.opcode, 1);
  const auto hj = nlohmann::json::parse(hello.data);
  EXPECT_EQ(hj["type"], "hello");
  EXPECT_EQ(hj["meta"]["name"], "seq1");
  // the first frame: paused at step 0
  const auto first = ws.next_matching(2);
  ASSERT_EQ(first.opcode, 2);
  {
    const Tvf f = decode_tvf(first.data);
    EXPECT_EQ(f.header["type"], "frame");
    EXPECT_EQ(f.header["step"], 0);
    EXPECT_EQ(f.header["paused"], true);
    EXPECT_EQ(f.header["status"], "running");
    EXPECT_EQ(f.values<float>("positions").size(), static_cast<std::size_t>(3 * live.points()));
    EXPECT_EQ(f.values<float>("angles").size(), static_cast<std::size_t>(2 * live.points()));
    EXPECT_EQ(f.values<float>("row").size(), static_cast<std::size_t>(live.columns()));
  }
  // bad commands: an error each, the run unharmed
  ws.send_text("{not json");
  EXPECT_NE(ws.next_matching(1, "\"error\"").data.find("a command is a JSON object"), std::string::npos);
  ws.send_text(R"({"type":"speed","value":1000})");
  EXPECT_NE(ws.next_matching(1, "\"error\"").data.find("speed: value must be a number in 0.01..100"), std::string::npos);
  ws.send_text(R"({"type":"fly"})");
  EXPECT_NE(ws.next_matching(1, "\"error\"").data.find("unknown command type 'fly'"), std::string::npos);
  ws.send_text(R"({"type":"step","n":0})");
  EXPECT_NE(ws.next_matching(1, "\"error\"").data.find("step: n must be an integer"), std::string::npos);
  // three single steps, then paused at step 3
  ws.send_text(R"({"type":"step","n":3})");
  const auto ack = nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data);
  EXPECT_EQ(ack["command"], "step");
  EXPECT_EQ(ack["step"], 0);
  bool saw_step3 = false;
  for (int i = 0; i < 20 && !saw_step3; ++i) {
    const auto m = ws.next_matching(2, "", 5.0);
    if (m.opcode != 2) break;
    const Tvf f = decode_tvf(m.data);
    if (f.header["step"] == 3) saw_step3 = f.header["paused"] == true;
    EXPECT_LE(f.header["step"].get<int>(), 3);
  }
  EXPECT_TRUE(saw_step3);
  ws.send_text(R"({"type":"speed","value":2.5})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["value"], 2.5);
  ws.send_text(R"({"type":"resume"})");
  // to the end: the last frame before "end" is the final state
  std::string last_frame;
  nlohmann::json end;
  for (;;) {
    const auto m = ws.next(20.0);
    ASSERT_GE(m.opcode, 0) << "no end message";
    if (m.opcode == 2) last_frame = m.data;
    if (m.opcode == 1 && m.data.find("\"end\"") != std::string::npos) {
      end = nlohmann::json::parse(m.data);
      break;
    }
  }
  runner.join();
  EXPECT_EQ(end["status"], "ok");
  EXPECT_EQ(end["steps"], 200);
  ASSERT_FALSE(last_frame.empty());
  const Tvf f = decode_tvf(last_frame);
  EXPECT_EQ(f.header["step"], 200);
  EXPECT_EQ(f.header["status"], "ok");
  // equal to the run's last snapshot (t = 0.2) as float
  const Csv shapes = read_csv((tmp.path() / "out" / "shapes.csv").string());
  const auto pos = f.values<float>("positions");
  const std::size_t P = static_cast<std::size_t>(live.points());
  ASSERT_EQ(shapes.rows.size() % P, 0u);
  const std::size_t first_row = shapes.rows.size() - P;
  for (std::size_t i = 0; i < P; ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(pos[3 * i + k], static_cast<float>(number(shapes.rows[first_row + i][4 + k]))) << i;
  // a command after the end
  ws.send_text(R"({"type":"pause"})");
  EXPECT_NE(ws.next_matching(1, "\"error\"").data.find("the run has ended"), std::string::npos);
  // a late client still gets hello, the final frame and the end
  WsClient late(port, "/api/live?token=live-token", "localhost:" + std::to_string(port), "");
  ASSERT_EQ(late.status(), 101) << late.head();
  EXPECT_EQ(late.next().opcode, 1);
  EXPECT_EQ(late.next().data, last_frame);
  EXPECT_NE(late.next().data.find("\"end\""), std::string::npos);

  EXPECT_EQ(live.commands_csv(), "step,t,command,value\n0,0,step,3\n3,0.003,speed,2.5\n3,0.003,resume,\n");
  ws.close_now();
  late.close_now();
  server.stop();
}

}  // namespace
}  // namespace tentacle::test
