// The UDP rig link (rig/udp_link.hpp) over loopback: the URL, the handshake, sensor frames and commands both
// ways, invalid datagrams counted and never delivered, the fault layer's outage, and the bind errors.
#include "tentacle/rig/udp_link.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <ctime>
#include <future>
#include <thread>
#include <vector>

namespace tentacle::rig {
namespace {

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
constexpr std::int64_t kMs = 1'000'000;

const RigLayout kLayout{2, 3, 2, 1, 4, true};  // {channels, sensors, films, segments, links, tip}

SensorFrame sensor(std::uint32_t k) {
  SensorFrame f = make_sensor_frame(kLayout);
  f.sequence = k;
  f.timestamp_ns = 1000 * static_cast<std::int64_t>(k);
  f.ack_sequence = k == 0 ? 0 : k + 99;  // the command of the previous round (0: none applied yet)
  for (std::size_t i = 0; i < f.angles.size(); ++i)
    f.angles[i] = 1.5707963267948966 + 0.01 * k - 0.001 * static_cast<double>(i);
  for (std::size_t i = 0; i < f.y.size(); ++i) f.y[i] = 0.1 * k + static_cast<double>(i);
  f.kappa_m = {1.0 * k, -1.0 * k};
  f.film_counts = {static_cast<std::int32_t>(k), -static_cast<std::int32_t>(k)};
  f.pressure[0] = 1e5;
  return f;
}
CommandFrame command(std::uint32_t k) {
  CommandFrame c = make_command_frame(kLayout);
  c.sequence = k + 100;
  c.ack_sequence = k;
  c.torque = {0.5 * k, -0.25};
  c.current = {0.1, 0.2};
  c.pressure[0] = 3e4;
  return c;
}

/// A plain UDP socket on loopback (a stand-in for a peer that misbehaves).
struct RawSocket {
  int fd = -1;
  int port = 0;
  RawSocket() {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    timeval tv{2, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~RawSocket() { ::close(fd); }
  void send_to(int to_port, const std::vector<std::uint8_t>& b) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(to_port));
    ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  /// Receives one datagram; the sender's port in `from_port`.
  std::vector<std::uint8_t> receive(int& from_port) const {
    std::vector<std::uint8_t> b(kMaxPacketSize);
    sockaddr_in a{};
    socklen_t len = sizeof a;
    const ssize_t n = ::recvfrom(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&a), &len);
    b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    from_port = ntohs(a.sin_port);
    return b;
  }
};

std::vector<std::uint8_t> bytes_of(const SensorFrame& f) {
  std::vector<std::uint8_t> b(sensor_packet_size(kLayout));
  EXPECT_EQ(encode_sensor(f, kLayout, b), b.size());
  return b;
}

// ---- the URL -------------------------------------------------------------------------------------------

TEST(LinkUrl, Valid) {
  LinkEndpoint e;
  Diagnostics d;
  ASSERT_TRUE(parse_link_url("udp://127.0.0.1:5000", "--link", e, d)) << d.to_string();
  EXPECT_EQ(e.host, "127.0.0.1");
  EXPECT_EQ(e.port, 5000);
  ASSERT_TRUE(parse_link_url("udp://localhost:65535", "--link", e, d));
  EXPECT_EQ(e.host, "localhost");
  EXPECT_EQ(e.port, 65535);
  EXPECT_TRUE(d.ok());
}

TEST(LinkUrl, EveryProblemUnderTheField) {
  struct Case {
    const char* url;
    std::vector<std::string> lines;
  };
  const std::vector<Case> cases = {
      {"tcp://host:5000", {"--link = tcp://host:5000: scheme must be udp (udp://HOST:PORT)"}},
      {"udp://:5000", {"--link = udp://:5000: no host (udp://HOST:PORT)"}},
      {"udp://host", {"--link = udp://host: no port (udp://HOST:PORT)"}},
      {"udp://host:", {"--link = udp://host:: no port (udp://HOST:PORT)"}},
      {"udp://host:0", {"--link = udp://host:0: port must be in 1..65535"}},
      {"udp://host:65536", {"--link = udp://host:65536: port must be in 1..65535"}},
      {"udp://host:5000/x", {"--link = udp://host:5000/x: trailing text '/x' after the port"}},
      {"udp://ho st:1", {"--link = udp://ho st:1: host 'ho st' is not an IPv4 address or a name (udp://HOST:PORT)"}},
      {"127.0.0.1:5000", {"--link = 127.0.0.1:5000: must be udp://HOST:PORT"}},
      {"http://:99999x",
       {"--link = http://:99999x: scheme must be udp (udp://HOST:PORT)", "--link = http://:99999x: no host (udp://HOST:PORT)",
        "--link = http://:99999x: port must be in 1..65535", "--link = http://:99999x: trailing text 'x' after the port"}},
  };
  for (const Case& c : cases) {
    LinkEndpoint e{"keep", 7};
    Diagnostics d;
    EXPECT_FALSE(parse_link_url(c.url, "--link", e, d)) << c.url;
    std::vector<std::string> got;
    for (const auto& i : d.items()) got.push_back(i.to_string());
    EXPECT_EQ(got, c.lines) << c.url;
    EXPECT_EQ(e.host, "keep");
    EXPECT_EQ(e.port, 7);
  }
}

// ---- the server's socket -----------------------------------------------------------------------------

TEST(UdpRigServer, EphemeralPortAndPortInUse) {
  UdpRigServer a(0, kLayout);
  ASSERT_GT(a.port(), 0);
  try {
    UdpRigServer b(a.port(), kLayout);
    FAIL() << "bound a port in use";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("port " + std::to_string(a.port()) + " in use"), std::string::npos)
        << e.what();
  }
}

// ---- the exchange ------------------------------------------------------------------------------------

TEST(UdpLink, HandshakeAndFramesBothWays) {
  UdpRigServer server(0, kLayout);
  const LinkInfo rig_info{kLayout, 2'000'000, 1};
  auto rig = std::async(std::launch::async, [&] {
    LinkInfo hello;
    if (!server.wait_hello(hello, mono_ns() + 5000 * kMs)) return LinkInfo{};
    server.send_info(rig_info);
    return hello;
  });
  UdpRigLink link({"localhost", server.port()}, kLayout);
  const LinkInfo hello{kLayout, 2'000'000, 0};
  LinkInfo answer;
  ASSERT_EQ(link.connect(hello, answer, 5.0), "");
  const LinkInfo got_hello = rig.get();
  EXPECT_EQ(got_hello.layout, kLayout);
  EXPECT_EQ(got_hello.period_ns, 2'000'000);
  EXPECT_EQ(answer.layout, kLayout);
  EXPECT_EQ(answer.layout.n_links, 4);  // the handshake carries the angle samples per channel
  EXPECT_EQ(answer.period_ns, 2'000'000);
  EXPECT_EQ(answer.mode, 1u);
  EXPECT_EQ(server.counters().hellos, 1u);

  for (std::uint32_t k = 0; k < 20; ++k) {
    ASSERT_TRUE(server.send_sensor(sensor(k), mono_ns()));
    SensorFrame f = make_sensor_frame(kLayout);
    ASSERT_TRUE(link.receive(f, mono_ns() + 2000 * kMs)) << k;
    EXPECT_EQ(f.sequence, k);
    EXPECT_EQ(f.y, sensor(k).y);
    EXPECT_EQ(f.angles, sensor(k).angles);
    EXPECT_EQ(f.ack_sequence, sensor(k).ack_sequence);
    EXPECT_EQ(f.film_counts, sensor(k).film_counts);
    ASSERT_TRUE(link.send(command(k)));
    CommandFrame c = make_command_frame(kLayout);
    ASSERT_TRUE(server.receive_command(c, mono_ns() + 2000 * kMs, mono_ns())) << k;
    EXPECT_EQ(c.ack_sequence, k);
    EXPECT_EQ(c.sequence, k + 100);
    EXPECT_EQ(c.torque, command(k).torque);
    EXPECT_EQ(c.pressure, command(k).pressure);
  }
  EXPECT_EQ(link.counters().accepted, 20u);
  EXPECT_EQ(link.counters().sent, 20u);
  EXPECT_EQ(link.counters().rejected(), 0u);
  EXPECT_EQ(server.counters().sent, 20u);
  EXPECT_EQ(server.counters().commands, 20u);
  EXPECT_EQ(server.counters().rejected, 0u);

  // nothing more: both sides return false at their deadline, frames unchanged
  SensorFrame f = sensor(7);
  const std::int64_t t0 = mono_ns();
  EXPECT_FALSE(link.receive(f, t0 + 30 * kMs));
  EXPECT_GE(mono_ns() - t0, 30 * kMs);
  EXPECT_EQ(f.y, sensor(7).y);
  CommandFrame c = command(3);
  EXPECT_FALSE(server.receive_command(c, mono_ns() + 30 * kMs, mono_ns()));
  EXPECT_EQ(c.ack_sequence, 3u);

  // the runtime restarts: a new hello during receive_command is answered with the info given
  auto serving = std::async(std::launch::async, [&] {
    CommandFrame got = make_command_frame(kLayout);
    const bool ok = server.receive_command(got, mono_ns() + 5000 * kMs, mono_ns(), &rig_info);
    return ok ? got.ack_sequence : 0xFFFFFFFFu;
  });
  UdpRigLink again({"127.0.0.1", server.port()}, kLayout);
  LinkInfo answer2;
  ASSERT_EQ(again.connect(hello, answer2, 5.0), "");
  EXPECT_EQ(answer2.mode, 1u);
  ASSERT_TRUE(again.send(command(55)));
  EXPECT_EQ(serving.get(), 55u);
  EXPECT_EQ(server.counters().hellos, 2u);

  // a runtime with another period gets the rig's answer but does not become the peer: its commands are refused,
  // the peer's still arrive
  auto serving2 = std::async(std::launch::async, [&] {
    CommandFrame got = make_command_frame(kLayout);
    const bool ok = server.receive_command(got, mono_ns() + 5000 * kMs, mono_ns(), &rig_info);
    return ok ? got.ack_sequence : 0xFFFFFFFFu;
  });
  UdpRigLink other({"127.0.0.1", server.port()}, kLayout);
  LinkInfo answer3;
  ASSERT_EQ(other.connect(LinkInfo{kLayout, 1'000'000, 0}, answer3, 5.0), "");
  EXPECT_EQ(answer3.period_ns, 2'000'000);  // the rig's own, to name the difference
  const std::uint64_t rejected = server.counters().rejected;
  ASSERT_TRUE(other.send(command(66)));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(again.send(command(77)));
  EXPECT_EQ(serving2.get(), 77u);
  EXPECT_EQ(server.counters().rejected, rejected + 1);
  EXPECT_EQ(server.counters().hellos, 3u);
}

TEST(UdpLink, InvalidDatagramsAreCountedNotDelivered) {
  // the rig is a raw socket here: it answers the hello, then sends garbage, a corrupted frame, a frame of
  // another version, one of another layout, and a valid frame
  RawSocket rig;
  UdpRigLink link({"127.0.0.1", rig.port}, kLayout);
  auto answer = std::async(std::launch::async, [&] {
    int from = 0;
    const auto hello = rig.receive(from);
    LinkInfo info;
    if (decode_info(hello, PacketType::kHello, info) != DecodeStatus::kOk) return 0;
    std::vector<std::uint8_t> b(info_packet_size());
    encode_info(PacketType::kRigInfo, info, 0, 0, b);
    rig.send_to(from, b);
    return from;
  });
  LinkInfo got;
  ASSERT_EQ(link.connect(LinkInfo{kLayout, 1'000'000, 0}, got, 5.0), "");
  const int client_port = answer.get();
  ASSERT_GT(client_port, 0);

  rig.send_to(client_port, {1, 2, 3, 4, 5});  // too short
  auto corrupt = bytes_of(sensor(1));
  corrupt[40] ^= 0x01;
  rig.send_to(client_port, corrupt);
  auto version = bytes_of(sensor(2));
  version[4] = 2;
  rig.send_to(client_port, version);
  const RigLayout other{1, 3, 2, 1, 4, true};
  std::vector<std::uint8_t> wrong(sensor_packet_size(other));
  ASSERT_EQ(encode_sensor(make_sensor_frame(other), other, wrong), wrong.size());
  rig.send_to(client_port, wrong);
  RigLayout links = kLayout;  // the session's layout but for the angle samples per channel
  links.n_links = 5;
  std::vector<std::uint8_t> wrong_links(sensor_packet_size(links));
  ASSERT_EQ(encode_sensor(make_sensor_frame(links), links, wrong_links), wrong_links.size());
  rig.send_to(client_port, wrong_links);
  rig.send_to(client_port, bytes_of(sensor(9)));

  SensorFrame f = make_sensor_frame(kLayout);
  ASSERT_TRUE(link.receive(f, mono_ns() + 2000 * kMs));
  EXPECT_EQ(f.sequence, 9u);
  EXPECT_EQ(f.angles, sensor(9).angles);
  EXPECT_EQ(f.ack_sequence, 108u);
  const LinkCounters& k = link.counters();
  EXPECT_EQ(k.bad_size, 1u);
  EXPECT_EQ(k.corrupt, 1u);
  EXPECT_EQ(k.bad_version, 1u);
  EXPECT_EQ(k.bad_other, 2u);  // another layout, another n_links
  EXPECT_EQ(k.rejected(), 5u);
  EXPECT_EQ(k.accepted, 1u);
  EXPECT_EQ(k.received, 7u);  // the rig info, five rejected, one valid
}

TEST(UdpRigServer, GarbageIsRejectedNotDelivered) {
  UdpRigServer server(0, kLayout);
  RawSocket peer;
  peer.send_to(server.port(), {0xde, 0xad, 0xbe, 0xef});
  CommandFrame c = command(1);
  EXPECT_FALSE(server.receive_command(c, mono_ns() + 100 * kMs, 0));
  EXPECT_EQ(server.counters().received, 1u);
  EXPECT_EQ(server.counters().rejected, 1u);
  EXPECT_EQ(server.counters().commands, 0u);
  EXPECT_EQ(c.ack_sequence, 1u);
  // no peer yet: nothing to send a sensor frame to
  EXPECT_FALSE(server.send_sensor(sensor(0), 0));
}

TEST(UdpRigServer, OutageDropsIncomingAndOutgoing) {
  FaultSpec faults;
  faults.outage_at = 1.0;
  faults.outage_for = 1.0;
  UdpRigServer server(0, kLayout, faults);
  RawSocket runtime;
  std::vector<std::uint8_t> hello(info_packet_size());
  encode_info(PacketType::kHello, LinkInfo{kLayout, 1'000'000, 0}, 0, 0, hello);
  runtime.send_to(server.port(), hello);
  LinkInfo h;
  ASSERT_TRUE(server.wait_hello(h, mono_ns() + 2000 * kMs));
  std::vector<std::uint8_t> cmd(command_packet_size(kLayout));
  encode_command(command(4), kLayout, cmd);

  const std::int64_t in_outage = 1'500'000'000;
  runtime.send_to(server.port(), cmd);
  CommandFrame c = make_command_frame(kLayout);
  EXPECT_FALSE(server.receive_command(c, mono_ns() + 100 * kMs, in_outage));
  EXPECT_EQ(server.fault_counters().outage_rx_dropped, 1u);
  EXPECT_TRUE(server.send_sensor(sensor(1), in_outage));
  EXPECT_EQ(server.fault_counters().outage_dropped, 1u);

  runtime.send_to(server.port(), cmd);
  EXPECT_TRUE(server.receive_command(c, mono_ns() + 2000 * kMs, 2'000'000'000));
  EXPECT_EQ(c.ack_sequence, 4u);
  EXPECT_TRUE(server.send_sensor(sensor(2), 2'000'000'000));
  int from = 0;
  const auto got = runtime.receive(from);
  SensorFrame f = make_sensor_frame(kLayout);
  ASSERT_EQ(decode_sensor(got, kLayout, f), DecodeStatus::kOk);
  EXPECT_EQ(f.sequence, 2u);  // the frame sent during the outage never came
  EXPECT_EQ(from, server.port());
}

TEST(UdpRigServer, DelayedFramesGoOutAtPoll) {
  FaultSpec faults;
  faults.delay = 0.010;
  UdpRigServer server(0, kLayout, faults);
  RawSocket runtime;
  std::vector<std::uint8_t> hello(info_packet_size());
  encode_info(PacketType::kHello, LinkInfo{kLayout, 1'000'000, 0}, 0, 0, hello);
  runtime.send_to(server.port(), hello);
  LinkInfo h;
  ASSERT_TRUE(server.wait_hello(h, mono_ns() + 2000 * kMs));
  ASSERT_TRUE(server.send_sensor(sensor(3), 0));
  server.poll(9 * kMs);  // not yet due
  timeval tv{0, 50'000};
  setsockopt(runtime.fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  int from = 0;
  EXPECT_TRUE(runtime.receive(from).empty());
  server.poll(10 * kMs);
  tv = {2, 0};
  setsockopt(runtime.fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const auto got = runtime.receive(from);
  SensorFrame f = make_sensor_frame(kLayout);
  ASSERT_EQ(decode_sensor(got, kLayout, f), DecodeStatus::kOk);
  EXPECT_EQ(f.sequence, 3u);
  EXPECT_EQ(server.fault_counters().delayed, 1u);
}

TEST(UdpLink, UnknownHostThrowsNamingTheEndpoint) {
  try {
    UdpRigLink link({"no-such-host.invalid", 5000}, kLayout);  // .invalid never resolves (RFC 6761)
    FAIL() << "resolved";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("udp://no-such-host.invalid:5000: cannot resolve host 'no-such-host.invalid'"),
              std::string::npos)
        << e.what();
  }
}

TEST(UdpLink, ConnectTimesOutWithAReason) {
  RawSocket silent;  // receives the hellos, never answers
  UdpRigLink link({"127.0.0.1", silent.port}, kLayout);
  LinkInfo got;
  const std::int64_t t0 = mono_ns();
  const std::string why = link.connect(LinkInfo{kLayout, 1'000'000, 0}, got, 0.2);
  const std::int64_t took = mono_ns() - t0;
  EXPECT_NE(why.find("no answer from the rig at udp://127.0.0.1:" + std::to_string(silent.port)), std::string::npos)
      << why;
  EXPECT_GE(took, 200 * kMs);
  EXPECT_LT(took, 1000 * kMs);
  // one hello every 50 ms: about 4 in 0.2 s
  int n = 0, from = 0;
  timeval tv{0, 10'000};
  setsockopt(silent.fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  while (!silent.receive(from).empty()) ++n;
  EXPECT_GE(n, 3);
  EXPECT_LE(n, 6);
}

}  // namespace
}  // namespace tentacle::rig
