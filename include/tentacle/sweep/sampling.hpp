#pragma once
/// \file sampling.hpp
/// The random draws of a sweep (sweep/sweep_spec.hpp `random:`): distributions given by their quantile
/// function, and three designs of points in the unit cube that the quantiles map to parameter values.
///
/// Determinism. Every number here is a function of (master seed, sample index, dimension) alone, computed with
/// fully specified integer arithmetic (SplitMix64, Sobol direction numbers) and the quantile functions below:
/// bit-identical on one machine whatever the order, the thread or the worker that asks; across machines too
/// wherever libm's exp/log/erf give the same bits (glibc on x86_64 does). std::*_distribution is not used: its
/// algorithms are implementation-defined.
///
/// Designs (n samples, dims dimensions, u in the open interval (0, 1)):
///   - kRandom: u[j][d] = uniform01(mix(seed, j, d)), independent.
///   - kLatinHypercube: each dimension is cut in n equal strata and every stratum holds exactly one sample:
///     u[j][d] = (perm_d[j] + v[j][d]) / n, perm_d a permutation of 0..n-1 drawn from (seed, d) by
///     Fisher-Yates, v uniform in (0, 1) from (seed, j, d).
///   - kSobol: the Sobol sequence (Boost.Random's sobol_engine, Joe and Kuo's direction numbers) on 32 bits,
///     points 1..n (point 0, the origin, is skipped: the first point is (1/2, 1/2, ...)), shifted to the middle
///     of their 2^-32 cell: u = (x + 0.5) / 2^32. The seed does not enter (an unscrambled low-discrepancy
///     sequence); dims <= 3667. Its balance holds for n a power of 2.
///
/// Distributions (each with its quantile x(u); parameters checked by validate_distribution):
///   uniform(low, high)                 x = low + u (high - low)                    high > low
///   normal(mean, std)                  x = mean + std Phi^-1(u)                    std > 0
///   lognormal(median, sigma)           x = median exp(sigma Phi^-1(u))             median > 0, sigma > 0
///   truncated_normal(mean, std, low, high)  x = mean + std Phi^-1(Phi(a) + u (Phi(b) - Phi(a))),
///                                      a = (low - mean)/std, b = (high - mean)/std;  std > 0, high > low
///   log_uniform(low, high)             x = low (high/low)^u                        0 < low < high
/// Phi^-1 is the standard normal quantile (Acklam's rational approximation refined by one Halley step on erfc:
/// relative error below 1e-15 over (1e-300, 1 - 1e-16)).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tentacle/core/diagnostics.hpp"

namespace tentacle::sweep {

enum class Design { kRandom, kLatinHypercube, kSobol };
enum class DistributionKind { kUniform, kNormal, kLognormal, kTruncatedNormal, kLogUniform };

/// "random", "latin_hypercube", "sobol" / "uniform", "normal", "lognormal", "truncated_normal", "log_uniform"
std::string_view to_string(Design d);
std::string_view to_string(DistributionKind k);
/// false when `name` is none of them
bool parse_design(std::string_view name, Design& out);
bool parse_distribution(std::string_view name, DistributionKind& out);

struct Distribution {
  DistributionKind kind = DistributionKind::kUniform;
  /// uniform, log_uniform, truncated_normal: low, high; normal, truncated_normal: mean, std;
  /// lognormal: median, sigma. Unused ones stay 0.
  double low = 0.0, high = 0.0, mean = 0.0, std = 0.0, median = 0.0, sigma = 0.0;
};

/// Every problem of `d` as `<prefix>.<parameter> = value: rule` (e.g. "random.draws[0].std = -1: must be > 0").
void validate_distribution(const Distribution& d, const std::string& prefix, Diagnostics& diags);

/// x(u) of a valid distribution, u in (0, 1).
double quantile(const Distribution& d, double u);

/// The standard normal quantile Phi^-1(u), u in (0, 1); the standard normal CDF Phi.
double normal_quantile(double u);
double normal_cdf(double x);

/// SplitMix64 of a 64-bit state: the mixer every stream here is built from.
std::uint64_t splitmix64(std::uint64_t x);
/// A uniform double in (0, 1) from 64 random bits (the top 53, shifted half a step off 0).
double uniform01(std::uint64_t bits);

/// The scenario seed of task `index`: mixes (master, index), in [1, 2^52] (a float64 column holds it exactly).
/// A task's result depends on it, never on which worker ran the task.
std::uint64_t task_seed(std::uint64_t master, std::uint64_t index);

/// The design's points: n rows of dims numbers in (0, 1), row j the j-th sample (see the file comment).
/// n >= 1, dims >= 0 (dims == 0: n empty rows). Throws std::invalid_argument for a Sobol design with
/// dims > 3667.
std::vector<std::vector<double>> design_points(Design design, std::size_t n, std::size_t dims, std::uint64_t seed);

}  // namespace tentacle::sweep
