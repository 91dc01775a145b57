#pragma once
/// \file timing_stats.hpp
/// Durations of a loop (period jitter, round-trip latency) kept in a fixed log-linear histogram: recording is
/// O(1) and allocation-free; quantiles are exact to within one bin (1/64 of an octave, under 1.1 %), max exact.

#include <array>
#include <cstdint>

namespace tentacle::rig {

class TimingStats {
 public:
  /// Records one duration, ns (negative values are recorded as their magnitude: use it for |jitter|).
  void record(std::int64_t ns) noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  /// The q-quantile (q in [0, 1]), ns: the upper edge of the bin holding it, capped at max(). 0 when empty.
  [[nodiscard]] double quantile(double q) const noexcept;
  [[nodiscard]] std::int64_t max() const noexcept { return max_; }
  [[nodiscard]] double mean() const noexcept { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  void reset() noexcept { *this = TimingStats{}; }

 private:
  static constexpr int kSub = 64;        // bins per octave
  static constexpr int kOctaves = 40;    // up to 2^40 ns (about 18 min)
  std::array<std::uint64_t, kSub * kOctaves + kSub> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
  long double sum_ = 0;
};

}  // namespace tentacle::rig
