// The CLI: `tentacle view` (serving, export, bad input: every problem, exit 2) and `tentacle run --view` (the live
// run's directory equals `tentacle run`'s whatever the page commands; commands.csv; a port in use).
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>

#include "rig/rig_process.hpp"
#include "tentacle/view/run_reader.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

std::string base64_decode(const std::string& s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (char c : s) {
    const int v = val(c);
    if (v < 0) continue;  // '=' padding
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xffu);
    }
  }
  return out;
}

/// Waits up to `seconds` for a file.
bool wait_for(const fs::path& p, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (fs::exists(p)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::pair<int, std::string> wait_url(const Background& b, double seconds = 20.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    const auto u = parse_url(b.out());
    if (u.first > 0) return u;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return {0, ""};
}

class CliView : public testing::Test {
 protected:
  void SetUp() override {
    web = stub_web_dir(tmp.path());
    setenv("TENTACLE_WEB_DIR", web.c_str(), 1);
  }
  void TearDown() override { unsetenv("TENTACLE_WEB_DIR"); }
  TempDir tmp;
  fs::path web;
};

TEST_F(CliView, LiveRunEqualsPlainRunAndLogsTheCommands) {
  make_tiny_run(tmp.path(), "plain");
  Background live(tmp.path(),
                  concat({"run", "--quiet", "--out", "live", "--view", "--as-fast", "--paused", "--view-port", "0"},
                         tiny_run_sets()),
                  "live");
  const auto [port, token] = wait_url(live);
  ASSERT_GT(port, 0) << live.out() << live.err();
  const std::string host = "127.0.0.1:" + std::to_string(port);
  WsClient ws(port, "/api/live?token=" + token, host, "http://" + host);
  ASSERT_EQ(ws.status(), 101) << ws.head();
  ws.send_text(R"({"type":"step","n":5})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["step"], 0);
  ws.send_text(R"({"type":"speed","value":0.5})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["step"], 5);
  ws.send_text(R"({"type":"resume"})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["step"], 5);
  EXPECT_NE(ws.next_matching(1, "\"end\"", 30.0).data.find("\"status\":\"ok\""), std::string::npos);
  // "end" comes once the directory is published and the command log written
  EXPECT_TRUE(fs::exists(tmp.path() / "live" / "summary.json"));
  ASSERT_TRUE(fs::exists(tmp.path() / "live" / "commands.csv")) << live.err();
  ws.close_now();
  kill(live.pid(), SIGTERM);  // it serves on after the run until a signal
  EXPECT_EQ(live.wait(20.0), 0) << live.err();
  for (const char* f : {"timeseries.csv", "shapes.csv", "resolved.yaml"})
    EXPECT_EQ(read_text(tmp / ("live/" + std::string(f))), read_text(tmp / ("plain/" + std::string(f)))) << f;
  EXPECT_EQ(read_text(tmp / "live/commands.csv"),
            "step,t,command,value\n0,0,step,5\n5,0.005,speed,0.5\n5,0.005,resume,\n");
  EXPECT_NE(live.err().find("the run has ended; still serving"), std::string::npos) << live.err();
}

TEST_F(CliView, CommandsReplayALiveSessionsPhysicsBitForBit) {
  Background live(tmp.path(),
                  concat({"run", "--quiet", "--out", "live", "--view", "--as-fast", "--paused", "--view-port", "0"},
                         tiny_run_sets()),
                  "live");
  const auto [port, token] = wait_url(live);
  ASSERT_GT(port, 0) << live.out() << live.err();
  const std::string host = "127.0.0.1:" + std::to_string(port);
  WsClient ws(port, "/api/live?token=" + token, host, "http://" + host);
  ASSERT_EQ(ws.status(), 101) << ws.head();
  ws.send_text(R"({"type":"target","value":-2.5})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["step"], 0);
  ws.send_text(R"({"type":"lock","segment":1})");  // the distributed plant: refused, not logged
  EXPECT_NE(ws.next_matching(1, "\"error\"").data.find("live locking needs plant.kind = chain"), std::string::npos);
  ws.send_text(R"({"type":"step","n":40})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["step"], 0);
  ws.send_text(R"({"type":"push","value":[0.02,0,-0.01]})");
  EXPECT_EQ(nlohmann::json::parse(ws.next_matching(1, "\"ack\"").data)["step"], 40);
  ws.send_text(R"({"type":"resume"})");
  EXPECT_NE(ws.next_matching(1, "\"end\"", 30.0).data.find("\"status\":\"ok\""), std::string::npos);
  ws.close_now();
  kill(live.pid(), SIGTERM);
  EXPECT_EQ(live.wait(20.0), 0) << live.err();
  EXPECT_EQ(read_text(tmp / "live/commands.csv"),
            "step,t,command,value\n0,0,target,-2.5 0\n0,0,step,40\n40,0.04,push,0.02 0 -0.01\n40,0.04,resume,\n");
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "replay", "--commands", "live/commands.csv"},
                                                 tiny_run_sets()));
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* f : {"timeseries.csv", "shapes.csv", "resolved.yaml"})
    EXPECT_EQ(read_text(tmp / ("live/" + std::string(f))), read_text(tmp / ("replay/" + std::string(f)))) << f;
  auto summary = [&](const char* dir) {
    auto j = nlohmann::json::parse(read_text(tmp / (std::string(dir) + "/summary.json")));
    j.erase("wall_seconds");
    return j;
  };
  EXPECT_EQ(summary("live"), summary("replay"));
  make_tiny_run(tmp.path(), "plain");  // the commands changed the run
  EXPECT_NE(read_text(tmp / "live/timeseries.csv"), read_text(tmp / "plain/timeseries.csv"));
}

TEST_F(CliView, BadCommandsFilesExit2WithFileAndLine) {
  write_text(tmp.path() / "bad.csv", "step,t,command,value\n0,0,push,1 2\n5,0.005,jump,\n");
  const CliResult r = run_cli(tmp.path(), concat({"run", "--out", "x", "--commands", "bad.csv"}, tiny_run_sets()));
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("tentacle run --commands: 2 problems:\n"
                       "bad.csv:2: push: value = '1 2': must be \"fx fy fz\" (N), space-separated finite numbers\n"
                       "bad.csv:3: command = 'jump': must be one of pause, resume, step, speed, target, push, lock, "
                       "unlock\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "x"));
  const CliResult missing = run_cli(tmp.path(), concat({"run", "--out", "x", "--commands", "none.csv"}, tiny_run_sets()));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("--commands = none.csv: cannot read the file"), std::string::npos) << missing.err;
  const CliResult both =
      run_cli(tmp.path(), concat({"run", "--out", "x", "--view", "--commands", "bad.csv"}, tiny_run_sets()));
  EXPECT_EQ(both.rc, 2) << both.err;  // --commands excludes --view: a usage error
}

TEST_F(CliView, LiveRunAsFastWithoutAPageWritesAnEmptyCommandLog) {
  Background live(tmp.path(), concat({"run", "--quiet", "--out", "live", "--view", "--as-fast"}, tiny_run_sets()),
                  "live");
  ASSERT_TRUE(wait_for(tmp.path() / "live" / "commands.csv", 30.0)) << live.err();
  EXPECT_GT(parse_url(live.out()).first, 0) << live.out();
  kill(live.pid(), SIGTERM);
  EXPECT_EQ(live.wait(20.0), 0) << live.err();
  EXPECT_EQ(read_text(tmp / "live/commands.csv"), "step,t,command,value\n");
  EXPECT_TRUE(fs::exists(tmp.path() / "live" / "summary.json"));
}

TEST_F(CliView, PortInUseIsExitTwoWithTheMessage) {
  make_tiny_run(tmp.path(), "run");
  Occupied busy;
  const std::string p = std::to_string(busy.port());
  const std::string message = "cannot listen on 127.0.0.1:" + p + ": the port is in use";
  const CliResult v = run_cli(tmp.path(), {"view", "run", "--port", p});
  EXPECT_EQ(v.rc, 2);
  EXPECT_NE(v.err.find("tentacle view: " + message), std::string::npos) << v.err;
  const CliResult r = run_cli(tmp.path(), concat({"run", "--out", "live", "--view", "--view-port", p}, tiny_run_sets()));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("tentacle run --view: " + message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "live"));  // nothing run
}

TEST_F(CliView, BadInputReportsEveryProblem) {
  fs::create_directories(tmp.path() / "empty");
  const CliResult r = run_cli(tmp.path(), {"view", "empty", "missing", "--port", "70000", "--host", "localhost"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err, "tentacle view: 4 problems:\n"
                   "--port = 70000: must be in 0..65535 (0: any free port)\n"
                   "--host = localhost: must be an IPv4 address (127.0.0.1: this machine only)\n"
                   "run_dir = empty: not a run directory of tentacle run: missing resolved.yaml, summary.json, "
                   "shapes.csv\n"
                   "run_dir = missing: no such directory\n");
  const CliResult s = run_cli(tmp.path(), concat({"run", "--view", "--speed", "1000"}, tiny_run_sets()));
  EXPECT_EQ(s.rc, 2);
  EXPECT_NE(s.err.find("--speed = 1000: must be in 0.01..100"), std::string::npos) << s.err;
  const CliResult n = run_cli(tmp.path(), concat({"run", "--speed", "2"}, tiny_run_sets()));
  EXPECT_EQ(n.rc, 2);
  EXPECT_NE(n.err.find("--speed requires --view"), std::string::npos) << n.err;
  // no bundle
  fs::create_directories(tmp.path() / "noweb");
  setenv("TENTACLE_WEB_DIR", (tmp.path() / "noweb").c_str(), 1);
  make_tiny_run(tmp.path(), "run");
  const CliResult w = run_cli(tmp.path(), {"view", "run"});
  EXPECT_EQ(w.rc, 2);
  EXPECT_NE(w.err.find("TENTACLE_WEB_DIR = " + (tmp.path() / "noweb").string() + ": holds no index.html"),
            std::string::npos)
      << w.err;
}

TEST_F(CliView, ServesRecordedRunsUntilASignal) {
  make_tiny_run(tmp.path(), "a");
  make_tiny_run(tmp.path(), "b");
  Background v(tmp.path(), {"view", "a", "b", "--port", "0"}, "view");
  const auto [port, token] = wait_url(v);
  ASSERT_GT(port, 0) << v.out() << v.err();
  EXPECT_EQ(http_get(port, "/").status, 200);
  const auto list = nlohmann::json::parse(http_get(port, "/api/runs?token=" + token).body);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1]["dir_name"], "b");
  EXPECT_EQ(http_get(port, "/api/runs?token=x").status, 403);
  kill(v.pid(), SIGTERM);
  EXPECT_EQ(v.wait(20.0), 0) << v.err();
}

TEST_F(CliView, ExportWritesOneSelfContainedPage) {
  const fs::path run = make_tiny_run(tmp.path(), "run");
  const CliResult r = run_cli(tmp.path(), {"view", "run", "--export", "page.html"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string html = read_text(tmp / "page.html");
  EXPECT_EQ(html.find("src=\"viewer.js\""), std::string::npos);
  EXPECT_EQ(html.find("href=\"viewer.css\""), std::string::npos);
  EXPECT_NE(html.find("<script type=\"module\">\nconsole.log('stub-viewer-js'); const s = '<\\/script>';"),
            std::string::npos);
  EXPECT_NE(html.find("<style>\nbody { margin: 0 } /* stub-viewer-css */"), std::string::npos);
  const std::string open = "<script id=\"tentacle-data\" type=\"application/json\">";
  const auto at = html.find(open);
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(at, html.find("</head>"));
  const auto end = html.find("</script>", at);
  const auto data = nlohmann::json::parse(html.substr(at + open.size(), end - at - open.size()));
  Diagnostics d;
  const auto assets = view::read_run_directory(run, d);
  ASSERT_TRUE(assets.has_value()) << d.to_string();
  ASSERT_EQ(data["runs"].size(), 1u);
  EXPECT_EQ(data["runs"][0]["meta"], nlohmann::json::parse(assets->meta_json));
  EXPECT_EQ(base64_decode(data["runs"][0]["frames_b64"].get<std::string>()), assets->frames);
}

}  // namespace
}  // namespace tentacle::test
