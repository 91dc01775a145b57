// The server of recorded runs over a raw socket: the bundle's files, /api/runs, meta and frames bytes; 404 for every
// spelling of a way out of the web directory and for directories; a wrong token 403; no WebSocket without a live run.
#include <gtest/gtest.h>

#include "tentacle/view/view_server.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

// One server for the suite (civetweb's mg_stop takes about 2 s).
struct RecordedState {
  TempDir tmp;
  fs::path run_dir;
  view::RunAssets assets;
  std::unique_ptr<view::ViewServer> server;
  int port = 0;
};

class RecordedServer : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    state = new RecordedState;
    RecordedState& s = *state;
    s.run_dir = make_tiny_run(s.tmp.path(), "run");
    Diagnostics d;
    auto a = view::read_run_directory(s.run_dir, d);
    ASSERT_TRUE(a.has_value()) << d.to_string();
    s.assets = *a;
    const fs::path web = stub_web_dir(s.tmp.path());
    fs::create_directories(web / "sub");
    write_text(web / "sub" / "a.js", "sub-a");
    write_text(s.tmp.path() / "secret.txt", "secret-outside");
    fs::create_symlink(s.tmp.path() / "secret.txt", web / "leak.txt");
    view::ServerOptions o;
    o.web_dir = web;
    o.token = "t0k3n";
    s.server = std::make_unique<view::ViewServer>(o, std::vector<view::RunAssets>{s.assets});
    std::string error;
    ASSERT_TRUE(s.server->start(error)) << error;
    s.port = s.server->port();
  }
  static void TearDownTestSuite() {
    delete state;
    state = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(state, nullptr);
    ASSERT_GT(state->port, 0);
    port = state->port;
  }
  static RecordedState* state;
  int port = 0;
  const view::RunAssets& assets = state->assets;
  view::ViewServer* server = state->server.get();
  const TempDir& tmp = state->tmp;
};
RecordedState* RecordedServer::state = nullptr;

TEST_F(RecordedServer, ServesTheBundleAndTheRuns) {
  EXPECT_EQ(server->url(), "http://127.0.0.1:" + std::to_string(port) + "/?token=t0k3n");
  const HttpResponse index = http_get(port, "/");
  EXPECT_EQ(index.status, 200) << index.head;
  EXPECT_NE(index.body.find("stub-index"), std::string::npos);
  EXPECT_NE(index.head.find("Content-Type: text/html"), std::string::npos) << index.head;
  const HttpResponse js = http_get(port, "/viewer.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_NE(js.head.find("text/javascript"), std::string::npos) << js.head;
  EXPECT_EQ(http_get(port, "/sub/a.js").body, "sub-a");
  EXPECT_EQ(http_get(port, "/index.html?token=x").status, 200);

  const HttpResponse runs = http_get(port, "/api/runs?token=t0k3n");
  ASSERT_EQ(runs.status, 200) << runs.head;
  const auto list = nlohmann::json::parse(runs.body);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], 0);
  EXPECT_EQ(list[0]["name"], "seq1");
  EXPECT_EQ(list[0]["dir_name"], "run");
  const HttpResponse meta = http_get(port, "/api/runs/0/meta?token=t0k3n");
  EXPECT_EQ(meta.status, 200);
  EXPECT_EQ(meta.body, assets.meta_json);
  const HttpResponse frames = http_get(port, "/api/runs/0/frames?token=t0k3n");
  EXPECT_EQ(frames.status, 200);
  EXPECT_EQ(frames.body, assets.frames);
  EXPECT_EQ(http_get(port, "/api/runs/1/meta?token=t0k3n").status, 404);
  EXPECT_EQ(http_get(port, "/api/runs/0/other?token=t0k3n").status, 404);
  EXPECT_EQ(http_get(port, "/api/runs/x/meta?token=t0k3n").status, 404);
}

TEST_F(RecordedServer, RefusesPathsOutsideTheBundle) {
  for (const std::string p :
       {"/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/%2e%2e/secret.txt", "/..%2fsecret.txt",
        "/sub%2fa.js", "/%2e%2e%2fsecret.txt", "/leak.txt", "/sub/", "/sub", "//etc/passwd", "/etc/passwd",
        "/index.html%00", "/%5c..%5csecret.txt", "/missing.js", "/api/../secret.txt?token=t0k3n",
        "/api/runs/0/../../../secret.txt?token=t0k3n"}) {
    const HttpResponse r = http_get(port, p);
    EXPECT_TRUE(r.status == 404 || r.status == 400) << p << ": " << r.head;
    EXPECT_EQ(r.body.find("secret-outside"), std::string::npos) << p;
    EXPECT_EQ(r.body.find("sub-a"), std::string::npos) << p;
  }
  // absolute-form targets and the absolute path of a file outside
  for (const std::string p : {"http://127.0.0.1:" + std::to_string(port) + "/../secret.txt",
                              (tmp.path() / "secret.txt").string(), std::string("secret.txt")}) {
    const HttpResponse r = http_get(port, p);
    EXPECT_NE(r.status, 200) << p << ": " << r.head;
    EXPECT_EQ(r.body.find("secret-outside"), std::string::npos) << p;
  }
}

TEST_F(RecordedServer, NeedsTheTokenOnTheApi) {
  EXPECT_EQ(http_get(port, "/api/runs").status, 403);
  EXPECT_EQ(http_get(port, "/api/runs?token=wrong").status, 403);
  EXPECT_EQ(http_get(port, "/api/runs/0/frames?token=t0k3").status, 403);
  EXPECT_EQ(http_get(port, "/api/runs/0/frames?token=t0k3n0").status, 403);
  // no live run: no WebSocket
  WsClient ws(port, "/api/live?token=t0k3n", "127.0.0.1:" + std::to_string(port), "");
  EXPECT_EQ(ws.status(), 404) << ws.head();
}

TEST(ViewServer, PortInUseAndMissingBundleAreClearErrors) {
  TempDir tmp;
  const fs::path web = stub_web_dir(tmp.path());
  Occupied busy;
  view::ServerOptions o;
  o.web_dir = web;
  o.port = busy.port();
  view::ViewServer s(o, {});
  std::string error;
  EXPECT_FALSE(s.start(error));
  EXPECT_NE(error.find("cannot listen on 127.0.0.1:" + std::to_string(busy.port())), std::string::npos) << error;
  EXPECT_EQ(error, "cannot listen on 127.0.0.1:" + std::to_string(busy.port()) +
                       ": the port is in use (another program listens there; --port 0 picks a free one)");

  view::ServerOptions m;
  m.web_dir = tmp.path() / "nothing";
  view::ViewServer s2(m, {});
  EXPECT_FALSE(s2.start(error));
  EXPECT_NE(error.find("the viewer's web assets are not built"), std::string::npos) << error;
  EXPECT_NE(error.find("scripts/build-web.sh"), std::string::npos) << error;

  view::ServerOptions h;
  h.web_dir = web;
  h.host = "example.org";
  view::ViewServer s3(h, {});
  EXPECT_FALSE(s3.start(error));
  EXPECT_EQ(error, "--host = example.org: must be an IPv4 address (127.0.0.1: this machine only)");
}

TEST(ViewServer, RandomTokensDiffer) {
  const std::string a = view::random_token(), b = view::random_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace tentacle::test
