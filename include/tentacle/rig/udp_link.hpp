#pragma once
/// \file udp_link.hpp
/// The reference rig link over UDP (POSIX sockets; IPv4; loopback or a lab network), both ends:
/// UdpRigLink, the control runtime's side (a RigLink), and UdpRigServer, the rig's side (`tentacle rig serve`,
/// or a test's stand-in for firmware). Packets: rig/packet.hpp. Faults: rig/faults.hpp.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/rig/faults.hpp"
#include "tentacle/rig/packet.hpp"
#include "tentacle/rig/rig_link.hpp"

namespace tentacle::rig {

/// A parsed `udp://HOST:PORT` (HOST: a dotted IPv4 address or a name that resolves to one, e.g. localhost).
struct LinkEndpoint {
  std::string host;
  int port = 0;
};
/// Parses `url`; every problem is added to `diags` under `field` (e.g. "--link") as `field = url: rule`
/// (scheme not udp, no host, no port, port not in 1..65535, trailing text). True when valid.
bool parse_link_url(std::string_view url, std::string_view field, LinkEndpoint& out, Diagnostics& diags);

/// The runtime's side: a connected UDP socket to the rig.
class UdpRigLink final : public RigLink {
 public:
  /// Resolves and connects (no packet sent). Throws std::runtime_error naming the endpoint when the host does not
  /// resolve or the socket cannot be made. `layout`: the frames the runtime expects.
  UdpRigLink(const LinkEndpoint& rig, const RigLayout& layout);
  ~UdpRigLink() override;
  UdpRigLink(const UdpRigLink&) = delete;
  UdpRigLink& operator=(const UdpRigLink&) = delete;
  /// Sends kHello every 50 ms until a kRigInfo arrives or timeout_s passes.
  std::string connect(const LinkInfo& hello, LinkInfo& rig, double timeout_s) override;
  bool send(const CommandFrame& c) noexcept override;
  bool receive(SensorFrame& f, std::int64_t deadline_ns) noexcept override;
  [[nodiscard]] const LinkCounters& counters() const noexcept override { return counters_; }

 private:
  int fd_ = -1;
  RigLayout layout_;
  LinkCounters counters_;
  std::uint32_t hello_seq_ = 0;
  std::array<std::uint8_t, kMaxPacketSize> rx_{}, tx_{};
};

/// What the rig's side counted.
struct ServerCounters {
  std::uint64_t sent = 0;           ///< sensor frames handed to the fault layer
  std::uint64_t received = 0;       ///< datagrams received
  std::uint64_t commands = 0;       ///< valid command frames delivered
  std::uint64_t rejected = 0;       ///< invalid datagrams (any DecodeStatus but kOk)
  std::uint64_t hellos = 0;
};

/// The rig's side: a UDP socket bound to a port; the peer is whoever sent the last valid kHello.
/// Outgoing sensor frames go through the link faults of rig/faults.hpp (drop, burst, delay, jitter, duplicate,
/// reorder, corrupt, outage); during an outage incoming commands are dropped too.
class UdpRigServer {
 public:
  /// Binds 0.0.0.0:port (port 0: any free port, see port()). Throws std::runtime_error with the errno text
  /// ("port 5000 in use" for EADDRINUSE).
  UdpRigServer(int port, const RigLayout& layout, const FaultSpec& faults = {});
  ~UdpRigServer();
  UdpRigServer(const UdpRigServer&) = delete;
  UdpRigServer& operator=(const UdpRigServer&) = delete;
  [[nodiscard]] int port() const noexcept { return port_; }
  /// Waits until deadline_ns for a valid kHello; true with it in `hello` (the peer is then known).
  bool wait_hello(LinkInfo& hello, std::int64_t deadline_ns);
  /// Answers the handshake with kRigInfo.
  bool send_info(const LinkInfo& info);
  /// Sends a sensor frame to the peer through the fault layer; `now_ns` is the (simulated or wall) time the
  /// faults are scheduled in. No allocation.
  bool send_sensor(const SensorFrame& f, std::int64_t now_ns) noexcept;
  /// Releases packets the fault layer held back whose time has come (call every step or period).
  void poll(std::int64_t now_ns) noexcept;
  /// Waits for a valid command from the peer until CLOCK_MONOTONIC reaches deadline_ns; true with it in `c`.
  /// Datagrams from another address are rejected. A kHello that arrives meanwhile is answered with `info` when
  /// given; its sender becomes the peer only when its layout and period are info's. No allocation.
  bool receive_command(CommandFrame& c, std::int64_t deadline_ns, std::int64_t now_ns,
                       const LinkInfo* info = nullptr) noexcept;
  [[nodiscard]] const ServerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const FaultCounters& fault_counters() const noexcept;

 private:
  int fd_ = -1, port_ = 0;
  RigLayout layout_;
  bool have_peer_ = false;
  std::array<std::uint8_t, 16> peer_{};  // sockaddr_in
  ServerCounters counters_;
  std::unique_ptr<LinkFaults> faults_;
  std::array<std::uint8_t, kMaxPacketSize> rx_{}, tx_{};
};

}  // namespace tentacle::rig
