#pragma once
/// \file view_server.hpp
/// The viewer's HTTP and WebSocket server (civetweb), for recorded runs and a live run (docs/viewer_protocol.md):
///
///   GET /, /viewer.js, ...        the files of the web directory (view/path_guard.hpp; no directory listing)
///   GET /api/runs?token=T         [{"id", "name", "dir_name"}] one per run, in order
///   GET /api/runs/<id>/meta       the run's meta JSON (view/run_meta.hpp)
///   GET /api/runs/<id>/frames     the run's TVF1 buffer (view/run_reader.hpp)
///   WS  /api/live?token=T         live mode: hello, frames, acks, end; commands from the page
///
/// A live run is served as run 0 too (/api/runs lists it, its meta is the live meta, its frames 404).
/// Safety: binds `host` (127.0.0.1 by default); every /api/ request needs ?token= equal to the server's token (403);
/// the WebSocket upgrade also needs a Host header of HOST:PORT for 127.0.0.1, localhost or the bound host, and an
/// Origin, when present, of http://<that host:port> (403, no upgrade). Anything else is 404.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tentacle/view/run_reader.hpp"

namespace tentacle::view {

class LiveStream;

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< IPv4 address to bind
  int port = 0;                    ///< 0: any free port (port() tells which)
  std::string token;               ///< empty: random_token()
  std::filesystem::path web_dir;   ///< the bundle (index.html, viewer.js, viewer.css)
};

/// 32 hex digits from the system's random source.
std::string random_token();

class ViewServer {
 public:
  /// `live` (not owned, may be null) must outlive the server.
  ViewServer(ServerOptions opts, std::vector<RunAssets> runs, LiveStream* live = nullptr);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  /// Starts listening and serving on civetweb's threads. False with `error` set (the port in use, a bad host, a
  /// missing web directory): nothing started.
  bool start(std::string& error);
  /// Stops serving (also done by the destructor); sends the live clients what is left (final frame, end) first.
  void stop();
  [[nodiscard]] int port() const;
  [[nodiscard]] const std::string& token() const;
  /// http://HOST:PORT/?token=TOKEN
  [[nodiscard]] std::string url() const;
  /// Live WebSocket clients connected now.
  [[nodiscard]] int live_clients() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tentacle::view
