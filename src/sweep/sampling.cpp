#include "tentacle/sweep/sampling.hpp"

#include <boost/random/sobol.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace tentacle::sweep {
namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

// the stream of (seed, a, b): independent 64-bit words for any two different (a, b)
std::uint64_t stream(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return splitmix64(splitmix64(splitmix64(seed) ^ (a * 0xd1b54a32d192ed03ULL)) ^ (b * 0x8cb92ba72f3d8dd7ULL));
}

__extension__ using u128 = unsigned __int128;

// a uniform integer in [0, k) from 64 bits (Lemire's multiply-shift; the bias is below 2^-40 for any k here)
std::size_t below(std::uint64_t bits, std::size_t k) { return static_cast<std::size_t>((static_cast<u128>(bits) * k) >> 64); }

}  // namespace

std::string_view to_string(Design d) {
  switch (d) {
    case Design::kRandom: return "random";
    case Design::kLatinHypercube: return "latin_hypercube";
    case Design::kSobol: return "sobol";
  }
  return "?";
}

std::string_view to_string(DistributionKind k) {
  switch (k) {
    case DistributionKind::kUniform: return "uniform";
    case DistributionKind::kNormal: return "normal";
    case DistributionKind::kLognormal: return "lognormal";
    case DistributionKind::kTruncatedNormal: return "truncated_normal";
    case DistributionKind::kLogUniform: return "log_uniform";
  }
  return "?";
}

bool parse_design(std::string_view name, Design& out) {
  for (Design d : {Design::kRandom, Design::kLatinHypercube, Design::kSobol})
    if (name == to_string(d)) {
      out = d;
      return true;
    }
  return false;
}

bool parse_distribution(std::string_view name, DistributionKind& out) {
  for (DistributionKind k : {DistributionKind::kUniform, DistributionKind::kNormal, DistributionKind::kLognormal,
                             DistributionKind::kTruncatedNormal, DistributionKind::kLogUniform})
    if (name == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

void validate_distribution(const Distribution& d, const std::string& prefix, Diagnostics& diags) {
  const auto field = [&](const char* name) { return prefix.empty() ? std::string(name) : prefix + "." + name; };
  const auto positive = [&](const char* name, double v) {
    if (!(v > 0.0)) diags.add(field(name), format_number(v), "must be > 0");
  };
  const auto low_high = [&] {
    if (!(d.high > d.low)) diags.add(field("high"), format_number(d.high), "must be > low (" + format_number(d.low) + ")");
  };
  switch (d.kind) {
    case DistributionKind::kUniform: low_high(); break;
    case DistributionKind::kNormal: positive("std", d.std); break;
    case DistributionKind::kLognormal:
      positive("median", d.median);
      positive("sigma", d.sigma);
      break;
    case DistributionKind::kTruncatedNormal:
      positive("std", d.std);
      low_high();
      break;
    case DistributionKind::kLogUniform:
      positive("low", d.low);
      low_high();
      break;
  }
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double normal_quantile(double u) {
  if (!(u > 0.0 && u < 1.0)) throw std::invalid_argument("normal_quantile: u must be in (0, 1), got " + format_number(u));
  // P. J. Acklam's rational approximation (relative error 1.15e-9), then one Halley step on erfc
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double dd[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                  3.754408661907416e+00};
  constexpr double lo = 0.02425, hi = 1.0 - lo;
  double x;
  if (u < lo) {
    const double q = std::sqrt(-2.0 * std::log(u));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((dd[0] * q + dd[1]) * q + dd[2]) * q + dd[3]) * q + 1.0);
  } else if (u <= hi) {
    const double q = u - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-u));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((dd[0] * q + dd[1]) * q + dd[2]) * q + dd[3]) * q + 1.0);
  }
  // Halley: e = Phi(x) - u, computed in the tail that keeps its digits (above the median as
  // (1 - u) - Phi(-x): 1 - u is exact there)
  const double e = x <= 0.0 ? 0.5 * std::erfc(-x / std::sqrt(2.0)) - u : (1.0 - u) - 0.5 * std::erfc(x / std::sqrt(2.0));
  const double step = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - step / (1.0 + 0.5 * x * step);
}

double quantile(const Distribution& d, double u) {
  switch (d.kind) {
    case DistributionKind::kUniform: return d.low + u * (d.high - d.low);
    case DistributionKind::kNormal: return d.mean + d.std * normal_quantile(u);
    case DistributionKind::kLognormal: return d.median * std::exp(d.sigma * normal_quantile(u));
    case DistributionKind::kLogUniform: return d.low * std::pow(d.high / d.low, u);
    case DistributionKind::kTruncatedNormal: {
      double a = (d.low - d.mean) / d.std, b = (d.high - d.mean) / d.std, v = u, sign = 1.0;
      if (a > 0.0) {  // the upper tail: mirror it into the lower one, where Phi keeps its digits
        const double t = a;
        a = -b;
        b = -t;
        v = 1.0 - u;
        sign = -1.0;
      }
      const double pa = normal_cdf(a), pb = normal_cdf(b);
      double p = pa + v * (pb - pa);
      p = std::min(std::max(p, std::numeric_limits<double>::min()), std::nextafter(1.0, 0.0));
      const double z = std::min(std::max(normal_quantile(p), a), b);
      return d.mean + sign * d.std * z;
    }
  }
  return 0.0;
}

std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + kGolden;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double uniform01(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

std::uint64_t task_seed(std::uint64_t master, std::uint64_t index) {
  return (stream(master, index, 0x5eedULL) >> 12) + 1;  // [1, 2^52]
}

std::vector<std::vector<double>> design_points(Design design, std::size_t n, std::size_t dims, std::uint64_t seed) {
  std::vector<std::vector<double>> u(n, std::vector<double>(dims, 0.0));
  switch (design) {
    case Design::kRandom:
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < dims; ++k) u[j][k] = uniform01(stream(seed, j, k + 1));
      break;
    case Design::kLatinHypercube: {
      std::vector<std::size_t> perm(n);
      for (std::size_t k = 0; k < dims; ++k) {
        std::iota(perm.begin(), perm.end(), std::size_t{0});
        for (std::size_t i = n; i > 1; --i) {  // Fisher-Yates from the stream of (seed, dimension)
          const std::size_t r = below(stream(seed, i, (k + 1) << 32), i);
          std::swap(perm[i - 1], perm[r]);
        }
        for (std::size_t j = 0; j < n; ++j)
          u[j][k] = (static_cast<double>(perm[j]) + uniform01(stream(seed, j, k + 1))) / static_cast<double>(n);
      }
      break;
    }
    case Design::kSobol: {
      if (dims == 0) break;
      if (dims > boost::random::detail::qrng_tables::sobol::max_dimension)
        throw std::invalid_argument("sobol: at most " +
                                    std::to_string(boost::random::detail::qrng_tables::sobol::max_dimension) +
                                    " dimensions, got " + std::to_string(dims));
      boost::random::sobol_engine<std::uint32_t, 32> engine(static_cast<unsigned>(dims));  // from point 1
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < dims; ++k) u[j][k] = (static_cast<double>(engine()) + 0.5) * 0x1.0p-32;
      break;
    }
  }
  return u;
}

}  // namespace tentacle::sweep
