// The reference rig link over UDP (rig/udp_link.hpp): the link URL, the runtime's side (UdpRigLink) and the rig's
// side (UdpRigServer). POSIX sockets, IPv4.
#include "tentacle/rig/udp_link.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace tentacle::rig {

namespace {

// CLOCK_MONOTONIC, ns (the same clock as rig/realtime.hpp monotonic_ns; kept local so this file stands alone)
std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr std::int64_t kHelloInterval_ns = 50'000'000;

/// Waits until fd is readable or CLOCK_MONOTONIC reaches deadline_ns; true when readable.
bool wait_readable(int fd, std::int64_t deadline_ns) noexcept {
  for (;;) {
    const std::int64_t left = deadline_ns - now_ns();
    if (left <= 0) return false;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(left % 1'000'000'000);
    pollfd p{fd, POLLIN, 0};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;
  }
}

// The next datagram (its full size, MSG_TRUNC: larger than `buf` means truncated) and its sender; -1 at the deadline.
ssize_t receive_from(int fd, std::span<std::uint8_t> buf, sockaddr_in& from, std::int64_t deadline_ns) noexcept {
  for (;;) {
    socklen_t len = sizeof from;
    const ssize_t r =
        ::recvfrom(fd, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
    if (r >= 0) return r;
    if (errno == EINTR) continue;
    if (!wait_readable(fd, deadline_ns)) return -1;
  }
}

std::string errno_text(int e) { return std::strerror(e); }

std::string endpoint_text(const LinkEndpoint& e) { return "udp://" + e.host + ":" + std::to_string(e.port); }

std::string peer_text(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return "udp://?";
  char host[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
  return "udp://" + std::string(host) + ":" + std::to_string(ntohs(a.sin_port));
}

bool host_chars_ok(std::string_view h) {
  for (const char c : h)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' ||
          c == '_'))
      return false;
  return true;
}

void count_rejected(LinkCounters& k, DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kBadCrc: ++k.corrupt; break;
    case DecodeStatus::kBadVersion: ++k.bad_version; break;
    case DecodeStatus::kTooShort:
    case DecodeStatus::kBadLength: ++k.bad_size; break;
    default: ++k.bad_other; break;
  }
}

}  // namespace

// ---- the URL ---------------------------------------------------------------------------------------------

bool parse_link_url(std::string_view url, std::string_view field, LinkEndpoint& out, Diagnostics& diags) {
  const std::string f(field), u(url);
  const std::string form = " (udp://HOST:PORT)";
  bool ok = true;
  auto fail = [&](const std::string& rule) {
    diags.add(f, u, rule);
    ok = false;
  };
  std::string_view rest = url;
  const auto sep = rest.find("://");
  if (sep == std::string_view::npos) {
    fail("must be udp://HOST:PORT");
    return false;
  }
  if (rest.substr(0, sep) != "udp") fail("scheme must be udp" + form);
  rest.remove_prefix(sep + 3);
  const auto colon = rest.find(':');
  const std::string_view host = rest.substr(0, colon);
  if (host.empty()) fail("no host" + form);
  else if (!host_chars_ok(host)) fail("host '" + std::string(host) + "' is not an IPv4 address or a name" + form);
  int port = 0;
  if (colon == std::string_view::npos) {
    fail("no port" + form);
  } else {
    const std::string_view p = rest.substr(colon + 1);
    std::size_t i = 0;
    long long v = 0;
    while (i < p.size() && p[i] >= '0' && p[i] <= '9' && i < 12) v = v * 10 + (p[i++] - '0');
    if (i == 0) {
      fail("no port" + form);
    } else {
      if (v < 1 || v > 65535) fail("port must be in 1..65535");
      else port = static_cast<int>(v);
      if (i < p.size()) fail("trailing text '" + std::string(p.substr(i)) + "' after the port");
    }
  }
  if (ok) {
    out.host = std::string(host);
    out.port = port;
  }
  return ok;
}

// ---- UdpRigLink ------------------------------------------------------------------------------------------

UdpRigLink::UdpRigLink(const LinkEndpoint& rig, const RigLayout& layout) : layout_(layout) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(rig.port);
  const int g = getaddrinfo(rig.host.c_str(), port.c_str(), &hints, &res);
  if (g != 0 || res == nullptr)
    throw std::runtime_error(endpoint_text(rig) + ": cannot resolve host '" + rig.host + "' (" + gai_strerror(g) + ")");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    const int e = errno;
    freeaddrinfo(res);
    throw std::runtime_error(endpoint_text(rig) + ": cannot make a UDP socket (" + errno_text(e) + ")");
  }
  if (::connect(fd_, res->ai_addr, res->ai_addrlen) != 0) {
    const int e = errno;
    freeaddrinfo(res);
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(endpoint_text(rig) + ": cannot connect the UDP socket (" + errno_text(e) + ")");
  }
  freeaddrinfo(res);
}

UdpRigLink::~UdpRigLink() {
  if (fd_ >= 0) ::close(fd_);
}

std::string UdpRigLink::connect(const LinkInfo& hello, LinkInfo& rig, double timeout_s) {
  const std::int64_t start = now_ns();
  const std::int64_t end = start + static_cast<std::int64_t>(std::llround(std::max(0.0, timeout_s) * 1e9));
  int hellos = 0;
  std::string last_error;
  for (;;) {
    const std::int64_t t = now_ns();
    if (t >= end && hellos > 0) break;
    const std::size_t n = encode_info(PacketType::kHello, hello, hello_seq_++, t, tx_);
    if (n == 0) return "the hello's layout is not a valid layout (n_channels must be 1 or 2, counts 0..65535)";
    if (::send(fd_, tx_.data(), n, MSG_DONTWAIT) < 0) last_error = errno_text(errno);
    ++hellos;
    const std::int64_t next = std::min(end, t + kHelloInterval_ns);
    while (wait_readable(fd_, next)) {
      const ssize_t r = ::recv(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT | MSG_TRUNC);
      if (r < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) last_error = errno_text(errno);
        continue;
      }
      ++counters_.received;
      const auto size = static_cast<std::size_t>(r);
      if (size > rx_.size()) {
        ++counters_.bad_size;
        continue;
      }
      LinkInfo info;
      const DecodeStatus s = decode_info(std::span<const std::uint8_t>(rx_.data(), size), PacketType::kRigInfo, info);
      if (s == DecodeStatus::kOk) {
        rig = info;
        return "";
      }
      if (s != DecodeStatus::kBadType) count_rejected(counters_, s);  // a stray sensor frame is not an error
    }
  }
  std::string why = "no answer from the rig at " + peer_text(fd_) + ": " + std::to_string(hellos) + " hellos over " +
                    format_number(timeout_s) + " s";
  if (!last_error.empty()) why += " (last socket error: " + last_error + ")";
  return why;
}

bool UdpRigLink::send(const CommandFrame& c) noexcept {
  const std::size_t n = encode_command(c, layout_, tx_);
  if (n == 0 || ::send(fd_, tx_.data(), n, MSG_DONTWAIT) != static_cast<ssize_t>(n)) {
    ++counters_.send_failed;
    return false;
  }
  ++counters_.sent;
  return true;
}

bool UdpRigLink::receive(SensorFrame& f, std::int64_t deadline_ns) noexcept {
  for (;;) {
    const ssize_t r = ::recv(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (r < 0) {
      if (errno == EINTR) continue;
      // nothing queued (or an ICMP error of the connected socket, e.g. ECONNREFUSED): wait for more
      if (!wait_readable(fd_, deadline_ns)) return false;
      continue;
    }
    ++counters_.received;
    const auto size = static_cast<std::size_t>(r);
    if (size > rx_.size()) {
      ++counters_.bad_size;
      continue;
    }
    const std::span<const std::uint8_t> in(rx_.data(), size);
    const DecodeStatus s = decode_sensor(in, layout_, f);
    if (s == DecodeStatus::kOk) {
      ++counters_.accepted;
      return true;
    }
    if (s == DecodeStatus::kBadType) {
      // a repeated kRigInfo (the rig answered several hellos) is valid traffic, not a rejection
      PacketHeader h;
      if (decode_header(in, h) == DecodeStatus::kOk && h.type == PacketType::kRigInfo) continue;
    }
    count_rejected(counters_, s);
  }
}

// ---- UdpRigServer ----------------------------------------------------------------------------------------

UdpRigServer::UdpRigServer(int port, const RigLayout& layout, const FaultSpec& faults) : layout_(layout) {
  if (port < 0 || port > 65535)
    throw std::runtime_error("udp server: port " + std::to_string(port) + " is not in 0..65535");
  const std::size_t max_size = sensor_packet_size(layout);
  if (max_size == 0 || max_size > kMaxPacketSize)
    throw std::runtime_error("udp server: the layout is not a valid layout (n_channels must be 1 or 2)");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("udp server: cannot make a UDP socket (" + errno_text(errno) + ")");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EADDRINUSE)
      throw std::runtime_error("udp server: port " + std::to_string(port) + " in use (" + errno_text(e) + ")");
    throw std::runtime_error("udp server: cannot bind port " + std::to_string(port) + " (" + errno_text(e) + ")");
  }
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  faults_ = std::make_unique<LinkFaults>(faults, max_size);
}

UdpRigServer::~UdpRigServer() {
  if (fd_ >= 0) ::close(fd_);
}

const FaultCounters& UdpRigServer::fault_counters() const noexcept { return faults_->counters(); }

bool UdpRigServer::wait_hello(LinkInfo& hello, std::int64_t deadline_ns) {
  for (;;) {
    sockaddr_in from{};
    const ssize_t r = receive_from(fd_, rx_, from, deadline_ns);
    if (r < 0) return false;
    ++counters_.received;
    const auto size = static_cast<std::size_t>(r);
    LinkInfo info;
    const DecodeStatus s = size > rx_.size() ? DecodeStatus::kBadLength
                                             : decode_info(std::span<const std::uint8_t>(rx_.data(), size),
                                                           PacketType::kHello, info);
    if (s != DecodeStatus::kOk) {
      // a command of a previous session is valid traffic, only not a hello
      PacketHeader h;
      if (!(s == DecodeStatus::kBadType && size <= rx_.size() &&
            decode_header(std::span<const std::uint8_t>(rx_.data(), size), h) == DecodeStatus::kOk))
        ++counters_.rejected;
      continue;
    }
    ++counters_.hellos;
    std::memcpy(peer_.data(), &from, sizeof from);
    have_peer_ = true;
    hello = info;
    return true;
  }
}

bool UdpRigServer::send_info(const LinkInfo& info) {
  if (!have_peer_) return false;
  const std::size_t n = encode_info(PacketType::kRigInfo, info, static_cast<std::uint32_t>(counters_.hellos),
                                    now_ns(), tx_);
  if (n == 0) return false;
  return ::sendto(fd_, tx_.data(), n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(peer_.data()),
                  sizeof(sockaddr_in)) == static_cast<ssize_t>(n);
}

bool UdpRigServer::send_sensor(const SensorFrame& f, std::int64_t now_ns) noexcept {
  if (!have_peer_) return false;
  const std::size_t n = encode_sensor(f, layout_, tx_);
  if (n == 0) return false;
  faults_->submit(std::span<const std::uint8_t>(tx_.data(), n), now_ns);
  ++counters_.sent;
  poll(now_ns);
  return true;
}

void UdpRigServer::poll(std::int64_t now_ns) noexcept {
  faults_->release(now_ns, [this](std::span<const std::uint8_t> bytes) {
    if (have_peer_)
      ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(peer_.data()),
               sizeof(sockaddr_in));
  });
}

bool UdpRigServer::receive_command(CommandFrame& c, std::int64_t deadline_ns, std::int64_t now_ns,
                                   const LinkInfo* info) noexcept {
  for (;;) {
    sockaddr_in from{};
    const ssize_t r = receive_from(fd_, rx_, from, deadline_ns);
    if (r < 0) return false;
    ++counters_.received;
    if (faults_->down(now_ns)) {
      faults_->count_rx_dropped();
      continue;
    }
    const auto size = static_cast<std::size_t>(r);
    if (size > rx_.size()) {
      ++counters_.rejected;
      continue;
    }
    const std::span<const std::uint8_t> in(rx_.data(), size);
    const bool from_peer = have_peer_ && std::memcmp(peer_.data(), &from, sizeof from) == 0;
    LinkInfo hello;
    if (decode_info(in, PacketType::kHello, hello) == DecodeStatus::kOk) {
      // a runtime (re)started: it becomes the peer only with the rig's own layout and period (it gets the rig's
      // answer either way, to name the difference)
      ++counters_.hellos;
      const bool match = info == nullptr || (hello.layout == info->layout && hello.period_ns == info->period_ns);
      if (match) {
        std::memcpy(peer_.data(), &from, sizeof from);
        have_peer_ = true;
      }
      if (info != nullptr) {
        const auto saved = peer_;
        std::memcpy(peer_.data(), &from, sizeof from);
        send_info(*info);
        if (!match) peer_ = saved;
      }
      continue;
    }
    if (!from_peer) {  // only the runtime of the handshake commands the rig
      ++counters_.rejected;
      continue;
    }
    if (decode_command(in, layout_, c) == DecodeStatus::kOk) {
      ++counters_.commands;
      return true;
    }
    ++counters_.rejected;
  }
}

}  // namespace tentacle::rig
