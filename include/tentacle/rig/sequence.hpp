#pragma once
/// \file sequence.hpp
/// Sequence numbers of the rig link: 32-bit serial numbers compared as RFC 1982 says (they wrap), and the
/// receiver's account of a stream of them (lost, duplicated, reordered, late).

#include <cstdint>

namespace tentacle::rig {

/// RFC 1982 (SERIAL_BITS = 32): a is before b when 0 < (b - a) mod 2^32 < 2^31. Equal numbers are neither.
/// The pair at distance exactly 2^31 is undefined by the RFC: here neither is before the other.
constexpr bool seq_before(std::uint32_t a, std::uint32_t b) noexcept {
  const std::uint32_t d = b - a;
  return d != 0 && d < 0x80000000u;
}
/// b - a as a signed distance (positive when a is before b), for |distance| < 2^31.
constexpr std::int64_t seq_distance(std::uint32_t a, std::uint32_t b) noexcept {
  return static_cast<std::int32_t>(b - a);
}

/// What a receiver saw of a stream of sequence numbers. `accept` classifies each arriving number against the
/// newest one accepted so far:
///   newer (seq_before(newest, s)): accepted; the numbers skipped over count as `lost` (provisionally: one that
///     arrives later is moved from lost to `reordered`); returns kNew;
///   equal to the newest, or an older one already seen: `duplicated`, returns kDuplicate;
///   older, not seen, within the window of 64 behind the newest: `reordered` (it was counted lost), kLate;
///   older than the window: `late`, kLate.
/// A number older than the first one accepted was never counted lost: it counts as `late` (kLate) even within
/// the window.
/// No allocation; a 64-bit window of the numbers seen.
class SequenceTracker {
 public:
  enum class Verdict { kNew, kDuplicate, kLate };
  Verdict accept(std::uint32_t s) noexcept;
  void reset() noexcept { *this = SequenceTracker{}; }
  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  [[nodiscard]] std::uint64_t lost() const noexcept { return lost_; }
  [[nodiscard]] std::uint64_t duplicated() const noexcept { return duplicated_; }
  [[nodiscard]] std::uint64_t reordered() const noexcept { return reordered_; }
  [[nodiscard]] std::uint64_t late() const noexcept { return late_; }
  [[nodiscard]] bool started() const noexcept { return started_; }
  [[nodiscard]] std::uint32_t newest() const noexcept { return newest_; }

 private:
  bool started_ = false;
  std::uint32_t newest_ = 0;
  std::uint32_t first_ = 0;   // the first number accepted
  std::uint64_t window_ = 0;  // bit k: newest_ - k was received
  std::uint64_t received_ = 0, lost_ = 0, duplicated_ = 0, reordered_ = 0, late_ = 0;
};

}  // namespace tentacle::rig
