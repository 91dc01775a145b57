#pragma once
/// \file rig_link.hpp
/// The one class a lab writes to put the control runtime on its rig: sensor frames in, command frames out.
///
///   class MyDaqLink final : public tentacle::rig::RigLink { ... };   // a DAQ board, EtherCAT, a serial bus
///   MyDaqLink link(...);
///   tentacle::rig::ControlRuntime rt(model, period_steps, link);     // rig/control_runtime.hpp
///   rt.run(out_dir);
///
/// `connect` runs once before the loop (it may allocate and block). `send` and `receive` run in the loop every
/// period: they must not allocate, lock or block past the deadline given. The reference implementation is UDP
/// (rig/udp_link.hpp, docs/rig_protocol.md).

#include <cstdint>
#include <string>

#include "tentacle/rig/frames.hpp"

namespace tentacle::rig {

/// What a link counted (monotonic counters; the runtime copies them into its timing record).
struct LinkCounters {
  std::uint64_t sent = 0;           ///< commands handed to the transport
  std::uint64_t send_failed = 0;    ///< commands the transport refused
  std::uint64_t received = 0;       ///< datagrams (or messages) received, valid or not
  std::uint64_t accepted = 0;       ///< valid sensor frames delivered by receive()
  std::uint64_t corrupt = 0;        ///< rejected: bad CRC
  std::uint64_t bad_version = 0;    ///< rejected: another protocol version
  std::uint64_t bad_size = 0;       ///< rejected: too short, or a length that disagrees with the datagram or counts
  std::uint64_t bad_other = 0;      ///< rejected: bad magic, type, layout or a non-finite value
  [[nodiscard]] std::uint64_t rejected() const noexcept { return corrupt + bad_version + bad_size + bad_other; }
};

class RigLink {
 public:
  virtual ~RigLink() = default;
  /// The handshake: announces `hello` (the layout and period the runtime runs) and waits up to timeout_s for
  /// the rig's answer in `rig`. Returns "" on success, else why (the runtime reports it; nothing was run).
  virtual std::string connect(const LinkInfo& hello, LinkInfo& rig, double timeout_s) = 0;
  /// Sends one command. No allocation, no blocking beyond the transport's own send. False: not sent.
  virtual bool send(const CommandFrame& c) noexcept = 0;
  /// Waits for the next valid sensor frame until CLOCK_MONOTONIC reaches deadline_ns (rig/realtime.hpp
  /// monotonic_ns); true with the frame in `f` (made for the link's layout), false at the deadline with `f`
  /// unchanged. Invalid packets are counted and skipped, never delivered. No allocation.
  virtual bool receive(SensorFrame& f, std::int64_t deadline_ns) noexcept = 0;
  [[nodiscard]] virtual const LinkCounters& counters() const noexcept = 0;
};

}  // namespace tentacle::rig
