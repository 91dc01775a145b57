#include "tentacle/view/view_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <civetweb.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "tentacle/view/live_stream.hpp"
#include "tentacle/view/path_guard.hpp"
#include "tentacle/view/tvf1.hpp"

namespace tentacle::view {

namespace fs = std::filesystem;

std::string random_token() {
  std::random_device rd;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t v = rd();
    for (int k = 0; k < 8; ++k) t += kHex[(v >> (4 * k)) & 15u];
  }
  return t;
}

namespace {

const char* mime_type(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html" || e == ".htm") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json" || e == ".map") return "application/json";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".png") return "image/png";
  if (e == ".ico") return "image/x-icon";
  if (e == ".wasm") return "application/wasm";
  if (e == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

int send_body(mg_connection* c, int status, const char* type, const std::string& body, bool head = false) {
  mg_printf(c,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
            "X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
            status, mg_get_response_code_text(c, status), type, body.size());
  if (!head && !body.empty()) mg_write(c, body.data(), body.size());
  return status;
}

int send_error(mg_connection* c, int status, const std::string& message) {
  return send_body(c, status, "text/plain; charset=utf-8", message + "\n");
}

std::string event_text(const LiveEvent& e) {
  nlohmann::json j;
  if (e.kind == LiveEvent::Kind::kAck || e.kind == LiveEvent::Kind::kRefused) {
    j = {{"type", e.kind == LiveEvent::Kind::kAck ? "ack" : "error"}, {"command", command_name(e.command)},
         {"step", e.step}, {"t", e.t}};
    if (e.command == CommandKind::kStep || e.command == CommandKind::kSpeed) j["value"] = e.value;
    if (e.command == CommandKind::kLock || e.command == CommandKind::kUnlock) j["segment"] = e.value;
    if (e.command == CommandKind::kTarget) j["value"] = {e.vec[0], e.vec[1]};
    if (e.command == CommandKind::kPush) j["value"] = {e.vec[0], e.vec[1], e.vec[2]};
    if (e.kind == LiveEvent::Kind::kRefused) j["message"] = std::string(e.message.data());
  } else {
    j = {{"type", "end"}, {"status", to_string(e.status)}, {"t_end", e.t}, {"steps", e.step}};
  }
  return j.dump();
}

std::string frame_bytes(const LiveFrame& f) {
  nlohmann::json extra = {{"type", "frame"},   {"t", f.t},           {"step", f.step}, {"phase", f.phase},
                          {"status", to_string(f.status)}, {"rtf", f.rtf}, {"paused", f.paused},
                          {"number", f.number}};
  const std::size_t P = f.angles.size() / 2;
  return encode_tvf1({{"positions", Dtype::kF32, {P, 3}, f.positions.data()},
                      {"angles", Dtype::kF32, {P, 2}, f.angles.data()},
                      {"row", Dtype::kF32, {f.row.size()}, f.row.data()}},
                     extra.dump());
}

}  // namespace

struct ViewServer::Impl {
  ServerOptions opts;
  std::vector<RunAssets> runs;
  LiveStream* live = nullptr;
  fs::path web_root;
  mg_context* ctx = nullptr;
  int port = 0;
  std::set<std::string> hosts;  // accepted Host values

  mutable std::mutex clients_mutex;
  std::set<mg_connection*> clients;
  std::string last_frame;  // bytes of the newest frame sent (for clients that connect later)
  std::string end_text;    // the end message once sent
  std::thread broadcaster;
  std::atomic<bool> stopping{false};

  // ---- HTTP ----
  static int begin_request(mg_connection* c) {
    auto* self = static_cast<Impl*>(mg_get_user_data(mg_get_context(c)));
    return self->handle(c);
  }

  bool token_ok(const mg_request_info* ri) const {
    if (ri->query_string == nullptr) return false;
    char buf[128];
    const int n = mg_get_var(ri->query_string, std::strlen(ri->query_string), "token", buf, sizeof buf);
    return n >= 0 && opts.token == std::string(buf, static_cast<std::size_t>(n));
  }

  int handle(mg_connection* c) {
    const mg_request_info* ri = mg_get_request_info(c);
    const std::string method = ri->request_method ? ri->request_method : "";
    if (ri->local_uri_raw == nullptr || ri->request_uri == nullptr || ri->request_uri[0] != '/')
      return send_error(c, 404, "not found");
    const std::string path = ri->local_uri_raw;
    if (method != "GET" && method != "HEAD") return send_error(c, 405, "only GET and HEAD");
    const bool head = method == "HEAD";
    if (path.rfind("/api/", 0) == 0 || path == "/api") {
      if (!token_ok(ri)) return send_error(c, 403, "forbidden: a wrong or missing token (?token=)");
      if (path == "/api/live") return upgrade(c);
      if (path == "/api/runs") {
        nlohmann::json list = nlohmann::json::array();
        if (live != nullptr) list.push_back({{"id", 0}, {"name", nlohmann::json::parse(live->meta_json())["name"]},
                                             {"dir_name", ""}, {"live", true}});
        for (std::size_t i = 0; i < runs.size(); ++i)
          list.push_back({{"id", list.size()}, {"name", runs[i].name}, {"dir_name", runs[i].dir_name}});
        return send_body(c, 200, "application/json", list.dump(), head);
      }
      // /api/runs/<id>/meta|frames
      constexpr std::string_view prefix = "/api/runs/";
      if (path.rfind(prefix, 0) == 0) {
        const std::string rest = path.substr(prefix.size());
        const auto slash = rest.find('/');
        if (slash != std::string::npos && slash > 0 && slash <= 6 &&
            rest.find_first_not_of("0123456789") == slash) {
          std::size_t id = std::stoul(rest.substr(0, slash));
          const std::string what = rest.substr(slash + 1);
          if (live != nullptr) {
            if (id == 0) {
              if (what == "meta") return send_body(c, 200, "application/json", live->meta_json(), head);
              return send_error(c, 404, "not found: a live run has no recorded frames (use /api/live)");
            }
            --id;
          }
          if (id < runs.size()) {
            if (what == "meta") return send_body(c, 200, "application/json", runs[id].meta_json, head);
            if (what == "frames") return send_body(c, 200, "application/octet-stream", runs[id].frames, head);
          }
        }
      }
      return send_error(c, 404, "not found");
    }
    const auto file = resolve_web_path(web_root, path);
    if (!file) return send_error(c, 404, "not found");
    std::ifstream in(*file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    if (!in && !in.eof()) return send_error(c, 404, "not found");
    return send_body(c, 200, mime_type(*file), s.str(), head);
  }

  int upgrade(mg_connection* c) {
    if (live == nullptr) return send_error(c, 404, "not found: no live run (tentacle run --view)");
    const char* upg = mg_get_header(c, "Upgrade");
    if (upg == nullptr || strcasecmp(upg, "websocket") != 0)
      return send_error(c, 400, "bad request: /api/live is a WebSocket");
    const char* host = mg_get_header(c, "Host");
    if (host == nullptr || hosts.count(host) == 0)
      return send_error(c, 403, "forbidden: Host must be 127.0.0.1:PORT, localhost:PORT or the served host");
    const char* origin = mg_get_header(c, "Origin");
    if (origin != nullptr) {
      const std::string o = origin;
      if (o.rfind("http://", 0) != 0 || hosts.count(o.substr(7)) == 0)
        return send_error(c, 403, "forbidden: Origin must be the page's own http://HOST:PORT");
    }
    return 0;  // civetweb goes on with the handshake (the WebSocket handlers below)
  }

  // ---- WebSocket ----
  static int ws_connect(const mg_connection*, void*) { return 0; }
  static void ws_ready(mg_connection* c, void* data) {
    auto* self = static_cast<Impl*>(data);
    const std::string hello = "{\"type\":\"hello\",\"meta\":" + self->live->meta_json() + "}";
    std::lock_guard<std::mutex> lock(self->clients_mutex);
    mg_lock_connection(c);
    mg_websocket_write(c, MG_WEBSOCKET_OPCODE_TEXT, hello.data(), hello.size());
    if (!self->last_frame.empty())
      mg_websocket_write(c, MG_WEBSOCKET_OPCODE_BINARY, self->last_frame.data(), self->last_frame.size());
    if (!self->end_text.empty()) mg_websocket_write(c, MG_WEBSOCKET_OPCODE_TEXT, self->end_text.data(), self->end_text.size());
    mg_unlock_connection(c);
    self->clients.insert(c);
  }
  static void ws_close(const mg_connection* c, void* data) {
    auto* self = static_cast<Impl*>(data);
    std::lock_guard<std::mutex> lock(self->clients_mutex);
    self->clients.erase(const_cast<mg_connection*>(c));
  }
  static void reply(mg_connection* c, const std::string& text) {
    mg_lock_connection(c);
    mg_websocket_write(c, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
    mg_unlock_connection(c);
  }
  static void reply_error(mg_connection* c, const std::string& message) {
    reply(c, nlohmann::json{{"type", "error"}, {"message", message}}.dump());
  }
  static int ws_data(mg_connection* c, int bits, char* data, std::size_t len, void* cb) {
    auto* self = static_cast<Impl*>(cb);
    const int opcode = bits & 0x0f;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return 1;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT) {
      reply_error(c, "commands are JSON text messages");
      return 1;
    }
    const auto j = nlohmann::json::parse(std::string_view(data, len), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("type") || !j["type"].is_string()) {
      reply_error(c, "a command is a JSON object with a \"type\" (pause, resume, step, speed, target, push, lock, "
                     "unlock)");
      return 1;
    }
    const std::string type = j["type"].get<std::string>();
    Command cmd;
    if (type == "pause") {
      cmd.kind = CommandKind::kPause;
    } else if (type == "resume") {
      cmd.kind = CommandKind::kResume;
    } else if (type == "step") {
      cmd.kind = CommandKind::kStep;
      double n = 1.0;
      if (j.contains("n")) {
        if (!j["n"].is_number_integer() || j["n"].get<long long>() < 1 || j["n"].get<long long>() > 1000000) {
          reply_error(c, "step: n must be an integer in 1..1000000");
          return 1;
        }
        n = static_cast<double>(j["n"].get<long long>());
      }
      cmd.value = n;
    } else if (type == "speed") {
      cmd.kind = CommandKind::kSpeed;
      if (!j.contains("value") || !j["value"].is_number() || !(j["value"].get<double>() >= 0.01) ||
          !(j["value"].get<double>() <= 100.0)) {
        reply_error(c, "speed: value must be a number in 0.01..100");
        return 1;
      }
      cmd.value = j["value"].get<double>();
    } else if (type == "target" || type == "push") {
      // target: value = kappa_theta or [kappa_theta, kappa_q] (rad/m); push: value = [fx, fy, fz] (world, N)
      const bool push = type == "push";
      cmd.kind = push ? CommandKind::kPush : CommandKind::kTarget;
      const char* rule = push ? "push: value must be [fx, fy, fz], three finite numbers (N, world frame)"
                              : "target: value must be a finite number or [kappa_theta, kappa_q] (rad/m)";
      const nlohmann::json* v = j.contains("value") ? &j["value"] : nullptr;
      bool good = v != nullptr;
      if (good && v->is_number() && !push) {
        cmd.vec[0] = v->get<double>();
      } else if (good && v->is_array() && v->size() >= 1 && v->size() <= (push ? 3u : 2u) &&
                 (!push || v->size() == 3)) {
        for (std::size_t i = 0; i < v->size(); ++i) {
          if (!(*v)[i].is_number()) good = false;
          else cmd.vec[i] = (*v)[i].get<double>();
        }
      } else {
        good = false;
      }
      for (double x : cmd.vec) good = good && std::isfinite(x);
      if (!good) {
        reply_error(c, rule);
        return 1;
      }
    } else if (type == "lock" || type == "unlock") {
      cmd.kind = type == "lock" ? CommandKind::kLock : CommandKind::kUnlock;
      if (!j.contains("segment") || !j["segment"].is_number_integer() || j["segment"].get<long long>() < 1 ||
          j["segment"].get<long long>() > 1000000) {
        reply_error(c, type + ": segment must be an integer >= 1 (1-based)");
        return 1;
      }
      cmd.value = static_cast<double>(j["segment"].get<long long>());
    } else {
      reply_error(c, "unknown command type '" + type + "' (pause, resume, step, speed, target, push, lock, unlock)");
      return 1;
    }
    if (self->live->finished()) {
      reply_error(c, "the run has ended");
      return 1;
    }
    if (!self->live->submit(cmd)) reply_error(c, "the command queue is full: try again");
    return 1;
  }

  void broadcast(int opcode, const std::string& bytes) {
    for (mg_connection* c : clients) {
      mg_lock_connection(c);
      mg_websocket_write(c, opcode, bytes.data(), bytes.size());
      mg_unlock_connection(c);
    }
  }

  /// One round of the broadcaster: events, then the newest frame. True when something was sent.
  bool pump(LiveFrame& frame) {
    bool any = false;
    LiveEvent e;
    std::vector<LiveEvent> ends;
    while (live->pop_event(e)) {
      if (e.kind == LiveEvent::Kind::kEnd) {
        ends.push_back(e);  // after the final frame
        continue;
      }
      std::lock_guard<std::mutex> lock(clients_mutex);
      broadcast(MG_WEBSOCKET_OPCODE_TEXT, event_text(e));
      any = true;
    }
    if (live->latest_frame(frame)) {
      std::string bytes = frame_bytes(frame);
      std::lock_guard<std::mutex> lock(clients_mutex);
      broadcast(MG_WEBSOCKET_OPCODE_BINARY, bytes);
      last_frame = std::move(bytes);
      any = true;
    }
    for (const LiveEvent& end : ends) {
      std::lock_guard<std::mutex> lock(clients_mutex);
      end_text = event_text(end);
      broadcast(MG_WEBSOCKET_OPCODE_TEXT, end_text);
      any = true;
    }
    return any;
  }

  void broadcaster_loop() {
    LiveFrame frame;
    while (!stopping.load()) {
      pump(frame);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    pump(frame);  // what the run published last
  }
};

ViewServer::ViewServer(ServerOptions opts, std::vector<RunAssets> runs, LiveStream* live)
    : impl_(std::make_unique<Impl>()) {
  impl_->opts = std::move(opts);
  if (impl_->opts.token.empty()) impl_->opts.token = random_token();
  impl_->runs = std::move(runs);
  impl_->live = live;
}

ViewServer::~ViewServer() { stop(); }

bool ViewServer::start(std::string& error) {
  Impl& s = *impl_;
  in_addr addr{};
  if (inet_pton(AF_INET, s.opts.host.c_str(), &addr) != 1) {
    error = "--host = " + s.opts.host + ": must be an IPv4 address (127.0.0.1: this machine only)";
    return false;
  }
  if (s.opts.port < 0 || s.opts.port > 65535) {
    error = "--port = " + std::to_string(s.opts.port) + ": must be in 0..65535 (0: any free port)";
    return false;
  }
  std::error_code ec;
  s.web_root = fs::canonical(s.opts.web_dir, ec);
  if (ec || !fs::is_regular_file(s.web_root / "index.html", ec)) {
    error = "the viewer's web assets are not built (" + s.opts.web_dir.string() +
            "/index.html is missing): run bash scripts/build-web.sh";
    return false;
  }
  // a port in use, named as such (civetweb only says it failed to set up its ports)
  if (s.opts.port != 0) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(s.opts.port));
    a.sin_addr = addr;
    const bool in_use = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE;
    close(fd);
    if (in_use) {
      error = "cannot listen on " + s.opts.host + ":" + std::to_string(s.opts.port) +
              ": the port is in use (another program listens there; --port 0 picks a free one)";
      return false;
    }
  }
  mg_init_library(0);
  const std::string ports = s.opts.host + ":" + std::to_string(s.opts.port);
  const char* options[] = {"listening_ports", ports.c_str(), "num_threads", "16", "enable_directory_listing", "no",
                           "decode_url", "no", "websocket_timeout_ms", "3600000", "request_timeout_ms", "30000",
                           nullptr};
  mg_callbacks callbacks{};
  callbacks.begin_request = &Impl::begin_request;
  mg_init_data init{};
  init.callbacks = &callbacks;
  init.user_data = &s;
  init.configuration_options = options;
  char text[256] = {0};
  unsigned code = 0;
  mg_error_data err{};
  err.code = &code;
  err.text = text;
  err.text_buffer_size = sizeof text;
  s.ctx = mg_start2(&init, &err);
  if (s.ctx == nullptr) {
    error = "cannot listen on " + ports + ": " + (text[0] ? std::string(text) : std::string("civetweb failed")) +
            " (--port 0 picks a free port)";
    return false;
  }
  mg_server_port sp[4];
  const int n = mg_get_server_ports(s.ctx, 4, sp);
  s.port = n > 0 ? sp[0].port : s.opts.port;
  std::string p = std::to_string(s.port);
  p.insert(p.begin(), ':');
  for (std::string h : {std::string("127.0.0.1"), std::string("localhost"), s.opts.host}) s.hosts.insert(h.append(p));
  if (s.live != nullptr) {
    mg_set_websocket_handler(s.ctx, "/api/live$", &Impl::ws_connect, &Impl::ws_ready, &Impl::ws_data, &Impl::ws_close,
                             &s);
    s.broadcaster = std::thread([&s] { s.broadcaster_loop(); });
  }
  return true;
}

void ViewServer::stop() {
  Impl& s = *impl_;
  if (s.broadcaster.joinable()) {
    s.stopping.store(true);
    s.broadcaster.join();
    // "going away" (1001) to every page: a browser answers with its close, which ends the connection at once
    std::lock_guard<std::mutex> lock(s.clients_mutex);
    const char going_away[2] = {static_cast<char>(0x03), static_cast<char>(0xe9)};
    s.broadcast(MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, std::string(going_away, 2));
  }
  if (s.ctx != nullptr) {
    // civetweb's listener polls with a 2 s timeout before it sees the stop flag: connections to the port wake it
    std::atomic<bool> stopped{false};
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(s.port));
    inet_pton(AF_INET, s.opts.host == "0.0.0.0" ? "127.0.0.1" : s.opts.host.c_str(), &a.sin_addr);
    std::thread waker([&stopped, a] {
      while (!stopped.load()) {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        if (fd >= 0) {
          connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
          close(fd);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    mg_stop(s.ctx);
    stopped.store(true);
    waker.join();
    s.ctx = nullptr;
  }
}

int ViewServer::port() const { return impl_->port; }
const std::string& ViewServer::token() const { return impl_->opts.token; }
std::string ViewServer::url() const {
  return "http://" + impl_->opts.host + ":" + std::to_string(impl_->port) + "/?token=" + impl_->opts.token;
}
int ViewServer::live_clients() const {
  std::lock_guard<std::mutex> lock(impl_->clients_mutex);
  return static_cast<int>(impl_->clients.size());
}

}  // namespace tentacle::view
