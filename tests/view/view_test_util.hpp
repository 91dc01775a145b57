#pragma once
// Helpers of the viewer tests: an independent TVF1 decoder (the header and offsets parsed by hand), a tiny
// HTTP/1.1 client and a minimal WebSocket client over POSIX sockets, a stub web directory, and a short run made by
// the CLI.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "cli/cli_util.hpp"

namespace tentacle::test {

// ---- TVF1, decoded by hand --------------------------------------------------------------------------------------
struct Tvf {
  nlohmann::json header;
  std::string bytes;
  [[nodiscard]] const nlohmann::json* array(const std::string& name) const {
    for (const auto& a : header["arrays"])
      if (a["name"] == name) return &a;
    return nullptr;
  }
  template <class T>
  [[nodiscard]] std::vector<T> values(const std::string& name) const {
    const nlohmann::json* a = array(name);
    if (a == nullptr) return {};
    std::size_t n = 1;
    for (const auto& e : (*a)["shape"]) n *= e.get<std::size_t>();
    std::vector<T> out(n);
    const std::size_t off = (*a)["offset"].get<std::size_t>();
    if (off + n * sizeof(T) <= bytes.size() && n > 0) std::memcpy(out.data(), bytes.data() + off, n * sizeof(T));
    return out;
  }
};

inline std::uint32_t le32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

/// Parses the container; a test failure (and an empty header) when it is malformed.
inline Tvf decode_tvf(const std::string& b) {
  Tvf t;
  t.bytes = b;
  EXPECT_GE(b.size(), 12u);
  if (b.size() < 12) return t;
  EXPECT_EQ(b.substr(0, 4), "TVF1");
  EXPECT_EQ(le32(b, 4), 1u);
  const std::uint32_t j = le32(b, 8);
  EXPECT_LE(12 + j, b.size());
  if (12 + j > b.size()) return t;
  t.header = nlohmann::json::parse(b.substr(12, j));
  std::size_t end = (12 + j + 7) / 8 * 8;
  for (std::size_t i = 12 + j; i < end && i < b.size(); ++i) EXPECT_EQ(b[i], '\0') << "padding byte " << i;
  for (const auto& a : t.header["arrays"]) {
    const std::size_t off = a["offset"].get<std::size_t>();
    EXPECT_EQ(off % 8, 0u) << a.dump();
    EXPECT_GE(off, end) << a.dump();
    std::size_t n = a["dtype"] == "f64" ? 8 : 4;
    for (const auto& e : a["shape"]) n *= e.get<std::size_t>();
    EXPECT_LE(off + n, b.size()) << a.dump();
    end = off + n;
  }
  return t;
}

// ---- sockets ----------------------------------------------------------------------------------------------------
inline int connect_loopback(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  timeval tv{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

inline void send_all(int fd, const std::string& s) {
  std::size_t at = 0;
  while (at < s.size()) {
    const ssize_t n = send(fd, s.data() + at, s.size() - at, MSG_NOSIGNAL);
    if (n <= 0) return;
    at += static_cast<std::size_t>(n);
  }
}

struct HttpResponse {
  int status = 0;
  std::string head;  // status line and headers
  std::string body;
};

/// One request (raw request target, sent as is) with `Connection: close`; reads to the end.
inline HttpResponse http_get(int port, const std::string& target, const std::string& extra_headers = {},
                             const std::string& host = {}) {
  HttpResponse r;
  const int fd = connect_loopback(port);
  if (fd < 0) return r;
  send_all(fd, "GET " + target + " HTTP/1.1\r\nHost: " + (host.empty() ? "127.0.0.1:" + std::to_string(port) : host) +
                   "\r\n" + extra_headers + "Connection: close\r\n\r\n");
  std::string all;
  char buf[65536];
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    all.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  const auto sep = all.find("\r\n\r\n");
  if (sep == std::string::npos) return r;
  r.head = all.substr(0, sep);
  r.body = all.substr(sep + 4);
  if (r.head.size() > 12) r.status = std::atoi(r.head.c_str() + 9);
  return r;
}

/// A WebSocket client: the handshake by hand, then frames (client frames masked).
class WsClient {
 public:
  /// Sends the upgrade request; status() is the response's status (101 when accepted).
  WsClient(int port, const std::string& target, const std::string& host, const std::string& origin) {
    fd_ = connect_loopback(port);
    if (fd_ < 0) return;
    std::string req = "GET " + target + " HTTP/1.1\r\nHost: " + host +
                      "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                      "Sec-WebSocket-Version: 13\r\n";
    if (!origin.empty()) req += "Origin: " + origin + "\r\n";
    send_all(fd_, req + "\r\n");
    // the response head
    while (buf_.find("\r\n\r\n") == std::string::npos) {
      if (!fill()) break;
    }
    const auto sep = buf_.find("\r\n\r\n");
    if (sep == std::string::npos) return;
    head_ = buf_.substr(0, sep);
    buf_.erase(0, sep + 4);
    if (head_.size() > 12) status_ = std::atoi(head_.c_str() + 9);
  }
  ~WsClient() {
    if (fd_ >= 0) close(fd_);
  }
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;
  [[nodiscard]] int status() const { return status_; }
  [[nodiscard]] const std::string& head() const { return head_; }

  struct Message {
    int opcode = -1;  // 1 text, 2 binary, 8 close; -1 none (timeout or closed)
    std::string data;
  };
  /// The next data message (pings answered, fragments joined), waiting up to `seconds`.
  Message next(double seconds = 10.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    Message m;
    for (;;) {
      if (auto f = parse_frame()) {
        const int op = f->first & 0x0f;
        if (op == 9) continue;
        if (op != 0) m.opcode = op;
        m.data += f->second;
        if (f->first & 0x80) return m;
        continue;
      }
      const double left = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
      if (left <= 0 || !fill(left)) return Message{};
    }
  }
  /// The next message of `opcode` (others skipped) whose text contains `needle` (binary: any).
  Message next_matching(int opcode, const std::string& needle = {}, double seconds = 10.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (;;) {
      const double left = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
      if (left <= 0) return Message{};
      Message m = next(left);
      if (m.opcode < 0) return m;
      if (m.opcode == opcode && (needle.empty() || m.data.find(needle) != std::string::npos)) return m;
    }
  }
  void send_text(const std::string& s) { send_frame(0x81, s); }
  /// Sends a close frame and closes the socket (the server's connection then ends at once).
  void close_now() {
    if (fd_ < 0) return;
    send_frame(0x88, std::string("\x03\xe8", 2));
    close(fd_);
    fd_ = -1;
  }
  void send_frame(int first_byte, const std::string& s) {
    std::string f;
    f += static_cast<char>(first_byte);
    if (s.size() < 126) {
      f += static_cast<char>(0x80 | s.size());
    } else {
      f += static_cast<char>(0x80 | 126);
      f += static_cast<char>((s.size() >> 8) & 0xff);
      f += static_cast<char>(s.size() & 0xff);
    }
    const unsigned char mask[4] = {0x12, 0x34, 0x56, 0x78};
    for (unsigned char c : mask) f += static_cast<char>(c);
    for (std::size_t i = 0; i < s.size(); ++i) f += static_cast<char>(s[i] ^ mask[i % 4]);
    send_all(fd_, f);
  }

 private:
  bool fill(double seconds = 10.0) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(seconds * 1000)) <= 0) return false;
    char b[65536];
    const ssize_t n = recv(fd_, b, sizeof b, 0);
    if (n <= 0) return false;
    buf_.append(b, static_cast<std::size_t>(n));
    return true;
  }
  std::optional<std::pair<int, std::string>> parse_frame() {
    if (buf_.size() < 2) return std::nullopt;
    const auto* u = reinterpret_cast<const unsigned char*>(buf_.data());
    std::size_t len = u[1] & 0x7f, at = 2;
    if (len == 126) {
      if (buf_.size() < 4) return std::nullopt;
      len = (std::size_t{u[2]} << 8) | u[3];
      at = 4;
    } else if (len == 127) {
      if (buf_.size() < 10) return std::nullopt;
      len = 0;
      for (int i = 2; i < 10; ++i) len = (len << 8) | u[i];
      at = 10;
    }
    if (buf_.size() < at + len) return std::nullopt;
    std::pair<int, std::string> f{u[0], buf_.substr(at, len)};
    buf_.erase(0, at + len);
    return f;
  }
  int fd_ = -1;
  int status_ = 0;
  std::string head_, buf_;
};

/// A listening TCP socket on loopback (a port in use for the tests).
class Occupied {
 public:
  Occupied() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = 0;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    listen(fd_, 4);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~Occupied() { close(fd_); }
  Occupied(const Occupied&) = delete;
  Occupied& operator=(const Occupied&) = delete;
  [[nodiscard]] int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

// ---- files ------------------------------------------------------------------------------------------------------
inline void write_text(const fs::path& p, const std::string& text) {
  std::ofstream o(p, std::ios::binary);
  o << text;
}

/// A stub bundle: index.html (with the link and script tags of the real one), viewer.js, viewer.css.
inline fs::path stub_web_dir(const fs::path& root) {
  const fs::path w = root / "web";
  fs::create_directories(w);
  write_text(w / "index.html",
             "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>tentacle viewer</title>\n"
             "<link rel=\"stylesheet\" href=\"viewer.css\"></head>\n<body><div id=\"app\">stub-index</div>\n"
             "<script type=\"module\" src=\"viewer.js\"></script>\n</body></html>\n");
  write_text(w / "viewer.js", "console.log('stub-viewer-js'); const s = '</script>';\n");
  write_text(w / "viewer.css", "body { margin: 0 } /* stub-viewer-css */\n");
  return w;
}

/// The tiny scenario the viewer tests share: the default (Sequence 1) cut to 0.2 s, three snapshots.
inline std::vector<std::string> tiny_run_sets() {
  return {"--set", "phases[0].duration=0.2", "--set", "output.snapshots=[0.0, 0.1, 0.2]"};
}

/// `tentacle run --quiet --out DIR` of the tiny scenario, in `cwd`; the directory's path.
inline fs::path make_tiny_run(const fs::path& cwd, const std::string& name) {
  const CliResult r = run_cli(cwd, concat({"run", "--quiet", "--out", name}, tiny_run_sets()));
  EXPECT_EQ(r.rc, 0) << r.err;
  return cwd / name;
}

/// The URL's port and token from "tentacle view: http://HOST:PORT/?token=T"; {0, ""} when absent.
inline std::pair<int, std::string> parse_url(const std::string& text) {
  std::smatch m;
  const std::regex re("tentacle view: http://[0-9.]+:([0-9]+)/\\?token=([0-9a-f]+)");
  if (!std::regex_search(text, m, re)) return {0, ""};
  return {std::stoi(m[1]), m[2]};
}

}  // namespace tentacle::test
