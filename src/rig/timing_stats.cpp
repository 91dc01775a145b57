#include "tentacle/rig/timing_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tentacle::rig {

// Bins: 0..63 hold the values 0..63 ns exactly (one value each); from 64 ns on, bin 64 + 64 k + j (k = 0..39,
// j = 0..63) holds [2^(6 + k + j/64), 2^(6 + k + (j+1)/64)) ns: 64 geometric bins per octave, so the upper edge of
// a value's bin is above it by less than 2^(1/64) - 1 = 1.09 %. The last bin also takes everything from 2^46 ns
// on (its quantile is max()).
namespace {

constexpr int kLinear = 64;

template <std::size_t N>
const std::array<double, N>& upper_edges() noexcept {
  // upper_edges()[b] for b >= 64: the exclusive upper edge of bin b, 2^(6 + (b - 63)/64) ns; [63] = 64 (the
  // lower edge of bin 64). Built once (no allocation).
  static const std::array<double, N> e = [] {
    std::array<double, N> a{};
    for (std::size_t b = 0; b < N; ++b)
      a[b] = b < kLinear ? static_cast<double>(b + 1) : std::exp2(6.0 + static_cast<double>(b - (kLinear - 1)) / kLinear);
    a[kLinear - 1] = kLinear;
    return a;
  }();
  return e;
}

}  // namespace

void TimingStats::record(std::int64_t ns) noexcept {
  const std::uint64_t u = ns < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  constexpr std::size_t n = std::tuple_size_v<decltype(bins_)>;
  std::size_t b;
  if (u < static_cast<std::uint64_t>(kLinear)) {
    b = static_cast<std::size_t>(u);
  } else {
    const auto& edge = upper_edges<n>();
    const double x = static_cast<double>(u);
    const double guess = std::floor((std::log2(x) - 6.0) * kSub);
    b = guess >= static_cast<double>(n - kLinear) ? n - 1 : kLinear + static_cast<std::size_t>(guess);
    // the logarithm's rounding can put a value next to an edge one bin off: the edges decide
    while (b > static_cast<std::size_t>(kLinear) && x < edge[b - 1]) --b;
    while (b < n - 1 && x >= edge[b]) ++b;
  }
  ++bins_[b];
  ++count_;
  const std::int64_t m = u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                             ? std::numeric_limits<std::int64_t>::max()
                             : static_cast<std::int64_t>(u);
  max_ = std::max(max_, m);
  sum_ += static_cast<long double>(u);
}

double TimingStats::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  if (!(q > 0.0)) q = 0.0;  // NaN too
  if (q > 1.0) q = 1.0;
  // the rank of the q-quantile among the sorted values, 1-based: ceil(q count), at least 1
  const double r = std::ceil(q * static_cast<double>(count_));
  const std::uint64_t rank = r < 1.0 ? 1 : (r >= static_cast<double>(count_) ? count_ : static_cast<std::uint64_t>(r));
  constexpr std::size_t n = std::tuple_size_v<decltype(bins_)>;
  const auto top = static_cast<double>(max_);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < n; ++b) {
    seen += bins_[b];
    if (seen < rank) continue;
    if (b < static_cast<std::size_t>(kLinear)) return static_cast<double>(b);  // exact
    if (b == n - 1) return top;
    return std::min(upper_edges<n>()[b], top);
  }
  return top;
}

}  // namespace tentacle::rig
