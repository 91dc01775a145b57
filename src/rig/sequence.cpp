// The receiver's account of a stream of RFC 1982 sequence numbers (rig/sequence.hpp).
#include "tentacle/rig/sequence.hpp"

namespace tentacle::rig {

namespace {
constexpr std::uint32_t kWindow = 64;
}

SequenceTracker::Verdict SequenceTracker::accept(std::uint32_t s) noexcept {
  ++received_;
  if (!started_) {
    started_ = true;
    newest_ = first_ = s;
    window_ = 1;
    return Verdict::kNew;
  }
  if (seq_before(newest_, s)) {
    const std::uint32_t d = s - newest_;
    lost_ += d - 1;
    window_ = d >= kWindow ? 1 : ((window_ << d) | 1);
    newest_ = s;
    // first_ only matters while it is inside the window: clamp it there, so that the distance newest_ - first_
    // stays meaningful however far the stream runs (and wraps)
    if (newest_ - first_ > kWindow) first_ = newest_ - kWindow;
    return Verdict::kNew;
  }
  if (s == newest_) {
    ++duplicated_;
    return Verdict::kDuplicate;
  }
  const std::uint32_t k = newest_ - s;  // older by k (or exactly 2^31 away: neither before the other)
  if (k >= kWindow || k > newest_ - first_) {
    ++late_;
    return Verdict::kLate;
  }
  const std::uint64_t bit = std::uint64_t{1} << k;
  if (window_ & bit) {
    ++duplicated_;
    return Verdict::kDuplicate;
  }
  window_ |= bit;
  ++reordered_;
  --lost_;  // it was counted lost when a newer one skipped over it
  return Verdict::kLate;
}

}  // namespace tentacle::rig
