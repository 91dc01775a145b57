#pragma once
/// \file faults.hpp
/// Seeded fault injection for `tentacle rig serve` (in process: no tc/netem, no root). Two layers:
/// LinkFaults acts on the datagrams the rig sends (and, during an outage, on those it receives);
/// SensorFaults acts on a sensor frame's content before it is encoded. Same spec and seed: the same faults on
/// the same packets (the stream of decisions depends on the packet count and the times given, never on the wall
/// clock).
///
/// The text form (`--faults`), comma-separated key=value, times in s (suffix ms or us allowed):
///   drop=P           each packet dropped with probability P
///   burst=P:N        with probability P per packet a burst of N consecutive packets is dropped
///   delay=D          every packet delayed by D
///   jitter=J         plus a uniform delay in [0, J]
///   dup=P            a packet sent twice with probability P
///   reorder=P        a packet held back and sent after the next one with probability P
///   corrupt=P        one byte of a packet flipped (xor 0xFF at a random offset) with probability P
///   outage=T:D       the link is down (nothing sent or received) over [T, T + D)
///   stuck=T:D        the sensor readings freeze at their values of time T over [T, T + D)
///   spike=T:A        the frame at the first sample at or after T has every angle-network reading and tip curvature
///                    offset by A (rad m, rad/m), and its film counts offset by A rad/m through the film's
///                    sensitivity (round(A * film_counts_per_unit) counts)
///   saturate=T       from T on the motor driver saturates: it drives the current limit with the command's sign
///   seed=S           the faults' own random stream (default 1)
/// Probabilities in [0, 1]; times >= 0; N >= 1.

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/rig/frames.hpp"

namespace tentacle::rig {

struct FaultSpec {
  double drop = 0.0;
  double burst = 0.0;
  int burst_length = 0;
  double delay = 0.0, jitter = 0.0;  ///< s
  double duplicate = 0.0, reorder = 0.0, corrupt = 0.0;
  double outage_at = -1.0, outage_for = 0.0;  ///< s; outage_at < 0: none
  double stuck_at = -1.0, stuck_for = 0.0;    ///< s; stuck_at < 0: none
  double spike_at = -1.0, spike = 0.0;        ///< s; spike_at < 0: none
  double saturate_at = -1.0;                  ///< s; < 0: none
  std::uint64_t seed = 1;
  /// Any fault configured.
  [[nodiscard]] bool any() const noexcept;
};

/// Parses the text form into `out`; every problem goes into `diags` as `--faults.KEY = VALUE: rule` (unknown key,
/// not a number, out of range, a missing :part). True when valid.
bool parse_faults(std::string_view text, FaultSpec& out, Diagnostics& diags);
/// The text form of a spec (keys in the order above, only those set): parse_faults(to_string(f)) == f.
std::string to_string(const FaultSpec& f);

/// What the faults did.
struct FaultCounters {
  std::uint64_t dropped = 0, burst_dropped = 0, duplicated = 0, reordered = 0, corrupted = 0, delayed = 0,
                outage_dropped = 0, outage_rx_dropped = 0, spikes = 0, stuck_frames = 0;
};

/// The datagram layer. `submit` decides the packet's fate and queues it with its release time; `due` hands
/// out the packets whose time has come, in release order. Capacity: `slots` packets of up to `max_size` bytes
/// held at once (preallocated; a packet that finds no slot is dropped and counted as dropped).
class LinkFaults {
 public:
  LinkFaults(const FaultSpec& spec, std::size_t max_size, std::size_t slots = 256);
  /// Queues a copy of `packet` sent at now_ns (possibly none, or two). No allocation.
  void submit(std::span<const std::uint8_t> packet, std::int64_t now_ns) noexcept;
  /// Calls send(bytes) for every queued packet due at now_ns, in order of release time (ties: submission order).
  template <class Send>
  void release(std::int64_t now_ns, Send&& send) noexcept {
    for (;;) {
      const int k = next_due(now_ns);
      if (k < 0) return;
      Slot& s = slots_[static_cast<std::size_t>(k)];
      send(std::span<const std::uint8_t>(s.bytes.data(), s.size));
      s.used = false;
    }
  }
  /// True when the link is down at now_ns (outage): the receiver drops incoming packets then.
  [[nodiscard]] bool down(std::int64_t now_ns) const noexcept;
  void count_rx_dropped() noexcept { ++counters_.outage_rx_dropped; }
  [[nodiscard]] const FaultCounters& counters() const noexcept { return counters_; }

 private:
  struct Slot {
    std::vector<std::uint8_t> bytes;
    std::size_t size = 0;
    std::int64_t release_ns = 0;
    std::uint64_t order = 0;
    bool used = false;
  };
  int next_due(std::int64_t now_ns) noexcept;
  bool enqueue(std::span<const std::uint8_t> packet, std::int64_t release_ns, bool corrupt) noexcept;
  FaultSpec spec_;
  std::mt19937_64 rng_;
  std::vector<Slot> slots_;
  std::uint64_t order_ = 0;
  int burst_left_ = 0;
  int held_ = -1;  // a reordered packet waiting for the next one
  FaultCounters counters_;
};

/// The frame-content layer (stuck sensor, spike). `apply` at the frame's time t (s). No allocation after the
/// constructor (it sizes its copy of a frame for `layout`). `film_counts_per_unit`: the films' sensitivity, ADC
/// counts per rad/m of film curvature (the spike's offset of the film counts).
class SensorFaults {
 public:
  SensorFaults(const FaultSpec& spec, const RigLayout& layout, double film_counts_per_unit = 100.0);
  void apply(double t, SensorFrame& f) noexcept;
  /// True when the motor driver is saturated at time t (FaultSpec::saturate_at).
  [[nodiscard]] bool motor_saturated(double t) const noexcept { return spec_.saturate_at >= 0.0 && t >= spec_.saturate_at; }
  [[nodiscard]] const FaultCounters& counters() const noexcept { return counters_; }

 private:
  FaultSpec spec_;
  double film_counts_per_unit_;
  SensorFrame frozen_;
  bool have_frozen_ = false, spiked_ = false;
  FaultCounters counters_;
};

}  // namespace tentacle::rig
