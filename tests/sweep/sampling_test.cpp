// The sweep's random draws (sweep/sampling.hpp): the normal quantile against published values, the
// distributions' quantiles, the designs' defining properties (Latin hypercube strata, the published Sobol
// points), seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "tentacle/sweep/sampling.hpp"

namespace tentacle::sweep {
namespace {

TEST(NormalQuantile, MatchesPublishedValues) {
  // Wichura AS241 (Python statistics.NormalDist.inv_cdf), to 15-16 digits
  const std::pair<double, double> table[] = {{0.5, 0.0},
                                             {0.975, 1.959963984540054},
                                             {0.025, -1.959963984540054},
                                             {0.999, 3.090232306167813},
                                             {0.8413447460685429, 1.0},
                                             {1e-10, -6.361340902404056},
                                             {1e-300, -37.0470962993612}};
  for (const auto& [u, x] : table) EXPECT_NEAR(normal_quantile(u), x, 1e-13 * std::max(1.0, std::abs(x))) << u;
}

TEST(NormalQuantile, InvertsTheCdfEverywhere) {
  for (double u = 1e-12; u < 1.0; u = u < 0.01 ? u * 3.0 : u + 0.0137) {
    const double x = normal_quantile(u);
    const double back = x <= 0 ? normal_cdf(x) : 1.0 - normal_cdf(-x);
    EXPECT_NEAR(back, u, 1e-14 * std::max(u, 1e-3)) << u;
  }
  EXPECT_THROW(normal_quantile(0.0), std::invalid_argument);
  EXPECT_THROW(normal_quantile(1.0), std::invalid_argument);
}

TEST(Quantile, EachDistributionMapsTheUnitIntervalAsDefined) {
  Distribution u{DistributionKind::kUniform};
  u.low = 2;
  u.high = 6;
  EXPECT_DOUBLE_EQ(quantile(u, 0.25), 3.0);
  Distribution n{DistributionKind::kNormal};
  n.mean = 0.1;
  n.std = 0.01;
  EXPECT_NEAR(quantile(n, 0.975), 0.1 + 0.01 * 1.959963984540054, 1e-15);
  Distribution ln{DistributionKind::kLognormal};
  ln.median = 0.06;
  ln.sigma = 0.2;
  EXPECT_NEAR(quantile(ln, 0.5), 0.06, 1e-16);
  EXPECT_NEAR(std::log(quantile(ln, 0.975) / 0.06), 0.2 * 1.959963984540054, 1e-13);
  Distribution lu{DistributionKind::kLogUniform};
  lu.low = 1;
  lu.high = 100;
  EXPECT_NEAR(quantile(lu, 0.5), 10.0, 1e-13);
  // truncated: inside its bounds, the symmetric one has the mean as median, and a one-sided tail far out keeps
  // its digits (the mirror of the upper tail)
  Distribution t{DistributionKind::kTruncatedNormal};
  t.mean = 1;
  t.std = 2;
  t.low = -1;
  t.high = 3;
  EXPECT_NEAR(quantile(t, 0.5), 1.0, 1e-14);
  for (double v = 1e-6; v < 1.0; v += 0.05) {
    const double x = quantile(t, v);
    EXPECT_GE(x, -1.0);
    EXPECT_LE(x, 3.0);
  }
  t.low = 21;  // 10 std above the mean
  t.high = 23;
  const double x = quantile(t, 0.5);
  EXPECT_GT(x, 21.0);
  EXPECT_LT(x, 21.2);  // the mass sits at the lower bound: the median about std^2/(low - mean) ln 2 above it
  EXPECT_NEAR(x - 21.0, 4.0 / 20.0 * std::log(2.0), 0.01);
}

TEST(Distribution, ValidationNamesEveryBadParameter) {
  Diagnostics d;
  Distribution n{DistributionKind::kNormal};
  n.std = -1;
  validate_distribution(n, "random.draws[0]", d);
  Distribution u{DistributionKind::kUniform};
  u.low = 1;
  u.high = 1;
  validate_distribution(u, "random.draws[1]", d);
  Distribution l{DistributionKind::kLognormal};
  validate_distribution(l, "x", d);
  EXPECT_EQ(d.to_string(),
            "random.draws[0].std = -1: must be > 0\n"
            "random.draws[1].high = 1: must be > low (1)\n"
            "x.median = 0: must be > 0\n"
            "x.sigma = 0: must be > 0\n");
}

TEST(Designs, LatinHypercubePutsOneSampleInEveryStratumOfEveryDimension) {
  const std::size_t n = 37, dims = 4;
  const auto u = design_points(Design::kLatinHypercube, n, dims, 11);
  ASSERT_EQ(u.size(), n);
  for (std::size_t k = 0; k < dims; ++k) {
    std::set<std::size_t> strata;
    for (const auto& row : u) {
      ASSERT_GT(row[k], 0.0);
      ASSERT_LT(row[k], 1.0);
      strata.insert(static_cast<std::size_t>(std::floor(row[k] * n)));
    }
    EXPECT_EQ(strata.size(), n) << "dimension " << k;
  }
  // the dimensions are permuted independently (not the same order in two dimensions)
  std::size_t same = 0;
  for (const auto& row : u) same += std::floor(row[0] * n) == std::floor(row[1] * n);
  EXPECT_LT(same, n / 2);
  EXPECT_EQ(design_points(Design::kLatinHypercube, n, dims, 11), u);  // a function of the seed
  EXPECT_NE(design_points(Design::kLatinHypercube, n, dims, 12), u);
}

TEST(Designs, SobolGivesThePublishedPointsFromPointOne) {
  // Joe and Kuo's direction numbers, dimensions 1 and 2: points 1..5 of the sequence (point 0 is the origin)
  const double expect[5][2] = {{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}, {0.875, 0.875}};
  const auto u = design_points(Design::kSobol, 5, 2, 99);
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 2; ++k) EXPECT_DOUBLE_EQ(u[j][k], expect[j][k] + 0.5 * 0x1.0p-32) << j << "," << k;
  EXPECT_EQ(design_points(Design::kSobol, 5, 2, 1), u);  // unscrambled: the seed does not enter
  // balance: 2^m points put 2^(m-b) points in each dyadic interval of length 2^-b, per dimension
  const auto v = design_points(Design::kSobol, 1023, 6, 0);  // points 1..1023, plus the origin: 1024
  for (std::size_t k = 0; k < 6; ++k) {
    std::vector<int> bins(16, 0);
    ++bins[0];  // the origin
    for (const auto& row : v) ++bins[static_cast<std::size_t>(row[k] * 16)];
    for (int b : bins) EXPECT_EQ(b, 64) << "dimension " << k;
  }
  EXPECT_THROW(design_points(Design::kSobol, 2, 3668, 0), std::invalid_argument);
}

TEST(Designs, RandomIsUniformAndIndependentOfTheOrderAsked) {
  const auto u = design_points(Design::kRandom, 20000, 2, 5);
  double mean = 0, cross = 0;
  for (const auto& r : u) {
    mean += r[0];
    cross += (r[0] - 0.5) * (r[1] - 0.5);
  }
  mean /= 20000;
  cross /= 20000;
  EXPECT_NEAR(mean, 0.5, 0.01);       // std of the mean: 0.002
  EXPECT_NEAR(cross, 0.0, 0.003);     // std: 0.0006
  // sample j is the same whether 10 or 20000 are drawn
  const auto w = design_points(Design::kRandom, 10, 2, 5);
  for (std::size_t j = 0; j < 10; ++j) EXPECT_EQ(w[j], u[j]);
}

TEST(Seeds, TaskSeedsAreDistinctInRangeAndAFunctionOfMasterAndIndex) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const std::uint64_t s = task_seed(7, i);
    ASSERT_GE(s, 1u);
    ASSERT_LE(s, std::uint64_t{1} << 52);
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 100000u);
  EXPECT_EQ(task_seed(7, 3), task_seed(7, 3));
  EXPECT_NE(task_seed(7, 3), task_seed(8, 3));
  EXPECT_EQ(static_cast<double>(task_seed(7, 3)), std::floor(static_cast<double>(task_seed(7, 3))));
}

TEST(Names, RoundTrip) {
  for (Design d : {Design::kRandom, Design::kLatinHypercube, Design::kSobol}) {
    Design back{};
    ASSERT_TRUE(parse_design(to_string(d), back));
    EXPECT_EQ(back, d);
  }
  DistributionKind k{};
  EXPECT_FALSE(parse_distribution("gamma", k));
  EXPECT_TRUE(parse_distribution("truncated_normal", k));
  EXPECT_EQ(k, DistributionKind::kTruncatedNormal);
}

}  // namespace
}  // namespace tentacle::sweep
