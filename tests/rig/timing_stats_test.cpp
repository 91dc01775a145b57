// TimingStats: the log-linear histogram's quantiles against exact sorted quantiles, its exact max and mean, and
// the edge cases (empty, one value, negative values, huge values).
#include "tentacle/rig/timing_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace tentacle::rig {
namespace {

constexpr double kBinError = 0.011;  // timing_stats.hpp: within one bin, under 1.1 %

// The exact q-quantile of sorted values: the ceil(q n)-th smallest (at least the first).
double exact_quantile(const std::vector<std::int64_t>& sorted, double q) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(q * n)));
  return static_cast<double>(sorted[std::min(rank, sorted.size()) - 1]);
}

void expect_quantiles_match(const std::vector<std::int64_t>& values, const char* what) {
  TimingStats s;
  for (const std::int64_t v : values) s.record(v);
  std::vector<std::int64_t> sorted = values;
  for (auto& v : sorted) v = v < 0 ? -v : v;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(s.count(), values.size()) << what;
  EXPECT_EQ(s.max(), sorted.back()) << what;
  const long double sum = std::accumulate(sorted.begin(), sorted.end(), 0.0L);
  EXPECT_NEAR(s.mean(), static_cast<double>(sum / static_cast<long double>(sorted.size())), 1e-9 * s.mean()) << what;
  for (const double q : {0.0, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 0.9999, 1.0}) {
    const double exact = exact_quantile(sorted, q), got = s.quantile(q);
    // the upper edge of the exact value's bin: never below it, above by less than one bin
    EXPECT_GE(got, exact) << what << " q = " << q;
    EXPECT_LE(got, exact * (1 + kBinError)) << what << " q = " << q;
  }
  EXPECT_EQ(s.quantile(1.0), static_cast<double>(sorted.back())) << what;
}

TEST(TimingStats, QuantilesOfRandomSamplesAreWithinOneBinOfTheExactOnes) {
  std::mt19937_64 rng(20261221);
  {  // period jitter of a loop: mostly tens of microseconds, a tail of milliseconds
    std::lognormal_distribution<double> jitter(std::log(20e3), 1.0);
    std::vector<std::int64_t> v(200000);
    for (auto& x : v) x = static_cast<std::int64_t>(jitter(rng));
    expect_quantiles_match(v, "lognormal");
  }
  {  // uniform over nine decades, signed (|value| is recorded)
    std::uniform_real_distribution<double> decade(0.0, 9.0);
    std::bernoulli_distribution negative(0.5);
    std::vector<std::int64_t> v(100000);
    for (auto& x : v) {
      const auto m = static_cast<std::int64_t>(std::pow(10.0, decade(rng)));
      x = negative(rng) ? -m : m;
    }
    expect_quantiles_match(v, "log-uniform signed");
  }
  {  // small values around the linear bins (< 64 ns exact) and the first octaves
    std::uniform_int_distribution<std::int64_t> small(0, 300);
    std::vector<std::int64_t> v(50000);
    for (auto& x : v) x = small(rng);
    expect_quantiles_match(v, "0..300 ns");
  }
}

TEST(TimingStats, ValuesBelow64NsAreExact) {
  TimingStats s;
  for (int v = 0; v < 64; ++v) s.record(v);
  EXPECT_EQ(s.count(), 64u);
  for (int v = 0; v < 64; ++v) EXPECT_EQ(s.quantile((v + 1) / 64.0), static_cast<double>(v)) << v;
  EXPECT_EQ(s.quantile(0.0), 0.0);
  EXPECT_EQ(s.max(), 63);
  EXPECT_DOUBLE_EQ(s.mean(), 31.5);
}

TEST(TimingStats, EveryBinEdgeIsWithinOneBin) {
  // each value from 64 ns to 2^20 ns alone: its quantile is its bin's upper edge capped at max (= the value
  // itself); with a larger value recorded too, the median is the upper edge, less than 1.1 % above it
  for (std::int64_t v = 64; v < (1 << 20); v += 1 + v / 97) {
    TimingStats s;
    s.record(v);
    s.record(v);
    s.record(std::int64_t{1} << 40);
    const double q = s.quantile(0.5);
    ASSERT_GE(q, static_cast<double>(v)) << v;
    ASSERT_LT(q, static_cast<double>(v) * (1 + kBinError)) << v;
  }
}

TEST(TimingStats, EmptyIsZero) {
  const TimingStats s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.max(), 0);
  EXPECT_EQ(s.mean(), 0.0);
  EXPECT_EQ(s.quantile(0.0), 0.0);
  EXPECT_EQ(s.quantile(0.5), 0.0);
  EXPECT_EQ(s.quantile(1.0), 0.0);
}

TEST(TimingStats, OneValueIsEveryQuantile) {
  TimingStats s;
  s.record(123456);
  EXPECT_EQ(s.count(), 1u);
  EXPECT_EQ(s.max(), 123456);
  EXPECT_EQ(s.mean(), 123456.0);
  for (const double q : {0.0, 0.5, 0.99, 1.0}) EXPECT_EQ(s.quantile(q), 123456.0) << q;  // capped at max
  // q outside [0, 1] (and NaN) is clamped
  EXPECT_EQ(s.quantile(-1.0), 123456.0);
  EXPECT_EQ(s.quantile(2.0), 123456.0);
  EXPECT_EQ(s.quantile(std::numeric_limits<double>::quiet_NaN()), 123456.0);
}

TEST(TimingStats, NegativeValuesAreRecordedAsTheirMagnitude) {
  TimingStats a, b;
  for (const std::int64_t v : {5, 70, 1000, 250000, 3000000}) {
    a.record(-v);
    b.record(v);
  }
  EXPECT_EQ(a.count(), b.count());
  EXPECT_EQ(a.max(), 3000000);
  EXPECT_EQ(a.mean(), b.mean());
  for (const double q : {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}) EXPECT_EQ(a.quantile(q), b.quantile(q)) << q;
}

TEST(TimingStats, HugeValuesKeepAnExactMax) {
  TimingStats s;
  s.record(1000);
  s.record(std::int64_t{1} << 45);  // within the histogram: about 9.8 hours
  EXPECT_GE(s.quantile(1.0), std::ldexp(1.0, 45));
  EXPECT_LE(s.quantile(1.0), std::ldexp(1.0, 45) * (1 + kBinError));
  s.record(std::numeric_limits<std::int64_t>::max());  // beyond the last octave: its quantile is the max
  EXPECT_EQ(s.max(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(s.quantile(1.0), static_cast<double>(std::numeric_limits<std::int64_t>::max()));
  EXPECT_GE(s.quantile(0.0), 1000.0);
  EXPECT_LE(s.quantile(0.0), 1000.0 * (1 + kBinError));
  // the most negative value: its magnitude 2^63 does not fit; the max saturates
  s.record(std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(s.count(), 4u);
  EXPECT_EQ(s.max(), std::numeric_limits<std::int64_t>::max());
  const long double sum = 1000.0L + std::ldexp(1.0L, 45) + static_cast<long double>(std::numeric_limits<std::int64_t>::max()) +
                          std::ldexp(1.0L, 63);
  EXPECT_NEAR(s.mean(), static_cast<double>(sum / 4), 1e-12 * s.mean());
}

TEST(TimingStats, ResetEmpties) {
  TimingStats s;
  for (int i = 0; i < 1000; ++i) s.record(i * 1000);
  s.reset();
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.max(), 0);
  EXPECT_EQ(s.quantile(0.5), 0.0);
  s.record(77);
  EXPECT_EQ(s.quantile(0.5), 77.0);
}

}  // namespace
}  // namespace tentacle::rig
