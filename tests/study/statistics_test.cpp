#include "quadmc/study/statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace quadmc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kZ95 = 1.959963984540054;

// Test data: the raw output of std::mt19937_64 is fixed by the standard (distributions
// are not), so these helpers give the same data everywhere.
double uniform01(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

std::vector<double> normal_sample(std::mt19937_64& g, std::size_t n, double mean,
                                  double sd) {
  std::vector<double> v(n);
  for (double& x : v) {
    // Box-Muller; 1 - u avoids log(0).
    const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);
    x = mean +
        sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  return v;
}

void expect_same_bits(const PairedComparison& x, const PairedComparison& y) {
  EXPECT_EQ(x.n, y.n);
  EXPECT_EQ(x.median_diff, y.median_diff);
  EXPECT_EQ(x.ci_lo, y.ci_lo);
  EXPECT_EQ(x.ci_hi, y.ci_hi);
  EXPECT_EQ(x.win_rate, y.win_rate);
  EXPECT_EQ(x.wilcoxon_p, y.wilcoxon_p);
}

// Independent oracle of the exact two-sided Wilcoxon signed-rank p-value: drops zeros,
// ranks |d| by counting (valid without ties), enumerates all 2^m sign patterns.
double brute_force_wilcoxon_p(const std::vector<double>& d) {
  std::vector<double> nz;
  for (double x : d) {
    if (x != 0.0) nz.push_back(x);
  }
  const std::size_t m = nz.size();
  if (m == 0) return 1.0;
  std::vector<int> rank(m);
  int w_obs = 0;
  for (std::size_t i = 0; i < m; ++i) {
    rank[i] = 1;
    for (std::size_t j = 0; j < m; ++j) {
      if (std::fabs(nz[j]) < std::fabs(nz[i])) ++rank[i];
    }
    if (nz[i] > 0) w_obs += rank[i];
  }
  std::uint64_t le = 0, ge = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << m); ++mask) {
    int w = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (mask & (std::uint64_t{1} << i)) w += rank[i];
    }
    if (w <= w_obs) ++le;
    if (w >= w_obs) ++ge;
  }
  const double total = std::ldexp(1.0, static_cast<int>(m));
  return std::min(1.0, 2.0 * static_cast<double>(std::min(le, ge)) / total);
}

// p-value of a one-sample Wilcoxon test on d against zero (ref = 0).
double wilcoxon_of(const std::vector<double>& d) {
  return compare_paired(d, std::vector<double>(d.size(), 0.0), 1, 1).wilcoxon_p;
}

// ---------------------------------------------------------------- quantile_sorted

TEST(QuantileSorted, MatchesNumpyLinearOnSmallInputs) {
  const std::vector<double> x{1, 2, 3, 4};
  // numpy.quantile([1, 2, 3, 4], p): h = 3p.
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.75), 3.25);
  EXPECT_EQ(quantile_sorted(x, 0.0), 1.0);
  EXPECT_EQ(quantile_sorted(x, 1.0), 4.0);
  // h = 3 * 0.9 = 2.7: 2.3 + 0.7 * (10 - 2.3) = 7.69.
  EXPECT_DOUBLE_EQ(quantile_sorted({0.1, 0.7, 2.3, 10.0}, 0.9), 7.69);
}

TEST(QuantileSorted, BitIdenticalToNumpyLerp) {
  // numpy 1.24 evaluates a + t (b - a) from the lower end for t < 0.5 and as
  // b - (1 - t)(b - a) for t >= 0.5; these values were printed by numpy.quantile and
  // differ in the last bit from the one-sided formula.
  const std::vector<double> x{0.1, 0.7, 2.3, 10.0};
  EXPECT_EQ(quantile_sorted(x, 0.55), 1.7400000000000002);
  EXPECT_EQ(quantile_sorted(x, 0.25), 0.5499999999999999);
  EXPECT_EQ(quantile_sorted(x, 0.9), 7.690000000000001);
}

TEST(QuantileSorted, SingleElementIsEveryQuantile) {
  for (double p : {0.0, 0.01, 0.5, 0.99, 1.0}) {
    EXPECT_EQ(quantile_sorted({7.5}, p), 7.5) << p;
  }
}

TEST(QuantileSorted, HitsOrderStatisticsExactlyAndIsMonotone) {
  std::mt19937_64 g(11);
  std::vector<double> x(11);
  for (double& v : x) v = uniform01(g) * 10.0 - 5.0;
  std::sort(x.begin(), x.end());
  for (std::size_t i = 0; i < x.size(); ++i) {
    // h = 10 * (i / 10) is exactly i for these p.
    EXPECT_EQ(quantile_sorted(x, static_cast<double>(i) / 10.0), x[i]) << i;
  }
  double prev = -kInf;
  for (int k = 0; k <= 1000; ++k) {
    const double q = quantile_sorted(x, k / 1000.0);
    EXPECT_GE(q, prev) << k;
    EXPECT_GE(q, x.front());
    EXPECT_LE(q, x.back());
    prev = q;
  }
}

TEST(QuantileSorted, InfiniteNeighbourWithZeroWeightIsNotNaN) {
  EXPECT_EQ(quantile_sorted({1.0, kInf}, 0.0), 1.0);
  EXPECT_EQ(quantile_sorted({1.0, kInf}, 1.0), kInf);
  EXPECT_EQ(quantile_sorted({kInf, kInf}, 0.5), kInf);
}

TEST(QuantileSorted, RejectsEmptyInputAndInvalidProbability) {
  EXPECT_THROW(quantile_sorted({}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile_sorted({1, 2}, -0.01), std::invalid_argument);
  EXPECT_THROW(quantile_sorted({1, 2}, 1.01), std::invalid_argument);
  EXPECT_THROW(quantile_sorted({1, 2}, kNaN), std::invalid_argument);
}

// ---------------------------------------------------------------- summarize

TEST(Summarize, KnownSmallVector) {
  const Summary s = summarize({3, 1, 5, 2, 4});
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  // Squared deviations 4 + 1 + 0 + 1 + 4 = 10, divided by n - 1 = 4.
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.5));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 5.0);
  // Type 7 with h = 4p on {1, 2, 3, 4, 5}: value = 1 + h.
  EXPECT_DOUBLE_EQ(s.p05, 1.2);
  EXPECT_DOUBLE_EQ(s.p25, 2.0);
  EXPECT_DOUBLE_EQ(s.p50, 3.0);
  EXPECT_DOUBLE_EQ(s.p75, 4.0);
  EXPECT_DOUBLE_EQ(s.p95, 4.8);
  EXPECT_DOUBLE_EQ(s.p99, 4.96);
  // t_{0.975, 4} = 2.7764451051977987.
  const double half = 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(s.mean_ci_lo, 3.0 - half, 1e-12);
  EXPECT_NEAR(s.mean_ci_hi, 3.0 + half, 1e-12);
}

TEST(Summarize, TwoValuesUseOneDegreeOfFreedom) {
  // {0, 2}: mean 1, std sqrt(2), half width t_{0.975,1} sqrt(2)/sqrt(2), where
  // t_{0.975,1} = tan(0.475 pi) = 12.70620473617470465 (Cauchy quantile).
  const Summary s = summarize({2, 0});
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0));
  EXPECT_NEAR(s.mean_ci_lo, 1.0 - 12.706204736174704, 1e-10);
  EXPECT_NEAR(s.mean_ci_hi, 1.0 + 12.706204736174704, 1e-10);
  EXPECT_DOUBLE_EQ(s.p50, 1.0);
}

TEST(Summarize, StudentQuantileIsAccurateForLargerN) {
  // {-20, ..., 20}: mean 0, std^2 = 2 (20*21*41/6) / 40 = 143.5;
  // t_{0.975,40} = 2.02107539030627342 (40-digit root of the t CDF).
  std::vector<double> v;
  for (int i = -20; i <= 20; ++i) v.push_back(i);
  const Summary s = summarize(v);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(143.5));
  const double half = 2.02107539030627342 * std::sqrt(143.5) / std::sqrt(41.0);
  EXPECT_NEAR(s.mean_ci_hi, half, 1e-14);
  EXPECT_NEAR(s.mean_ci_lo, -half, 1e-14);
}

TEST(Summarize, EmptyGivesAllNaN) {
  const Summary s = summarize({});
  EXPECT_EQ(s.n, 0u);
  for (double v : {s.mean, s.std, s.min, s.p05, s.p25, s.p50, s.p75, s.p95, s.p99, s.max,
                   s.mean_ci_lo, s.mean_ci_hi}) {
    EXPECT_TRUE(std::isnan(v));
  }
}

TEST(Summarize, SingleValueHasNaNSpreadAndInterval) {
  const Summary s = summarize({4.25});
  EXPECT_EQ(s.n, 1u);
  EXPECT_EQ(s.mean, 4.25);
  for (double v : {s.min, s.p05, s.p25, s.p50, s.p75, s.p95, s.p99, s.max}) {
    EXPECT_EQ(v, 4.25);
  }
  EXPECT_TRUE(std::isnan(s.std));
  EXPECT_TRUE(std::isnan(s.mean_ci_lo));
  EXPECT_TRUE(std::isnan(s.mean_ci_hi));
}

TEST(Summarize, ResultDoesNotDependOnInputOrder) {
  std::mt19937_64 g(5);
  std::vector<double> v = normal_sample(g, 257, 0.3, 1e-3);
  const Summary a = summarize(v);
  std::reverse(v.begin(), v.end());
  std::swap(v[3], v[200]);
  const Summary b = summarize(v);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.std, b.std);
  EXPECT_EQ(a.p05, b.p05);
  EXPECT_EQ(a.p99, b.p99);
  EXPECT_EQ(a.mean_ci_lo, b.mean_ci_lo);
  EXPECT_EQ(a.mean_ci_hi, b.mean_ci_hi);
}

TEST(Summarize, MeanUsesCompensatedSummation) {
  // Naively, -1e16 + 1 + 1 + 1e16 = 0 in double (each 1 is lost); the exact sum is 2.
  const Summary s = summarize({1e16, 1.0, -1e16, 1.0});
  EXPECT_EQ(s.mean, 0.5);
}

TEST(Summarize, IntervalCoversMeanAndShrinksWithN) {
  std::mt19937_64 g(9);
  const Summary small = summarize(normal_sample(g, 30, 2.0, 0.5));
  const Summary large = summarize(normal_sample(g, 3000, 2.0, 0.5));
  EXPECT_LT(small.mean_ci_lo, small.mean);
  EXPECT_GT(small.mean_ci_hi, small.mean);
  EXPECT_NEAR(large.std, 0.5, 0.05);
  EXPECT_LT(large.mean_ci_lo, 2.0);
  EXPECT_GT(large.mean_ci_hi, 2.0);
  EXPECT_LT(large.mean_ci_hi - large.mean_ci_lo,
            0.2 * (small.mean_ci_hi - small.mean_ci_lo));
}

TEST(Summarize, RejectsNaN) {
  EXPECT_THROW(summarize({1.0, kNaN, 2.0}), std::invalid_argument);
}

// ---------------------------------------------------------------- wilson_interval

TEST(WilsonInterval, ClosedFormsByHand) {
  const double z2 = kZ95 * kZ95;  // 3.841458820694124
  // k = 0: (z²/2 ± z·z/2) / (n + z²) -> lo = 0, hi = z² / (n + z²) = 0.2775328.
  const Interval i0 = wilson_interval(0, 10);
  EXPECT_EQ(i0.lo, 0.0);
  EXPECT_NEAR(i0.hi, z2 / (10.0 + z2), 1e-15);
  EXPECT_NEAR(i0.hi, 0.2775328, 1e-7);
  // k = n: lo = n / (n + z²) = 0.7224672, hi = 1.
  const Interval i10 = wilson_interval(10, 10);
  EXPECT_NEAR(i10.lo, 10.0 / (10.0 + z2), 1e-15);
  EXPECT_NEAR(i10.lo, 0.7224672, 1e-7);
  EXPECT_EQ(i10.hi, 1.0);
  // k = 5, n = 10: centre 0.5, half width z sqrt(2.5 + z²/4) / (10 + z²) = 0.2634069.
  const Interval i5 = wilson_interval(5, 10);
  EXPECT_NEAR(i5.lo, 0.2365931, 1e-7);
  EXPECT_NEAR(i5.hi, 0.7634069, 1e-7);
  EXPECT_NEAR(i5.lo + i5.hi, 1.0, 1e-15);
}

TEST(WilsonInterval, AgreesWithTheCentreHalfWidthForm) {
  // Textbook form: (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n).
  for (auto [k, n] : {std::pair<std::size_t, std::size_t>{1, 7},
                      {3, 50},
                      {17, 40},
                      {999, 1000},
                      {123, 100000}}) {
    const double p = static_cast<double>(k) / static_cast<double>(n);
    const double nd = static_cast<double>(n), z2 = kZ95 * kZ95;
    const double centre = (p + z2 / (2 * nd)) / (1 + z2 / nd);
    const double half =
        kZ95 / (1 + z2 / nd) * std::sqrt(p * (1 - p) / nd + z2 / (4 * nd * nd));
    const Interval w = wilson_interval(k, n);
    EXPECT_NEAR(w.lo, centre - half, 1e-14) << k << "/" << n;
    EXPECT_NEAR(w.hi, centre + half, 1e-14) << k << "/" << n;
    EXPECT_LT(w.lo, p);
    EXPECT_GT(w.hi, p);
  }
}

TEST(WilsonInterval, NarrowsWithNAndWidensWithZ) {
  const Interval a = wilson_interval(50, 100), b = wilson_interval(500, 1000);
  EXPECT_LT(b.hi - b.lo, 0.5 * (a.hi - a.lo));
  const Interval c = wilson_interval(50, 100, 2.5758293035489004);  // 99 %
  EXPECT_GT(c.hi - c.lo, a.hi - a.lo);
  const Interval point = wilson_interval(3, 12, 0.0);
  EXPECT_DOUBLE_EQ(point.lo, 0.25);
  EXPECT_DOUBLE_EQ(point.hi, 0.25);
}

TEST(WilsonInterval, EmptyAndInvalidInputs) {
  const Interval e = wilson_interval(0, 0);
  EXPECT_EQ(e.lo, 0.0);
  EXPECT_EQ(e.hi, 1.0);
  EXPECT_THROW(wilson_interval(11, 10), std::invalid_argument);
  EXPECT_THROW(wilson_interval(1, 10, -1.0), std::invalid_argument);
  EXPECT_THROW(wilson_interval(1, 10, kNaN), std::invalid_argument);
}

// ---------------------------------------------------------------- Wilcoxon

TEST(Wilcoxon, AllPositiveExact) {
  // W+ = 15 is the maximum: P(W+ >= 15) = 1/32, two-sided p = 2/32.
  EXPECT_DOUBLE_EQ(wilcoxon_of({1, 2, 3, 4, 5}), 0.0625);
  EXPECT_DOUBLE_EQ(wilcoxon_of({-1, -2, -3, -4, -5}), 0.0625);
}

TEST(Wilcoxon, OneNegativeExact) {
  // d = {1,-2,3,4,5}: W+ = 1+3+4+5 = 13. Subsets of {1..5} with rank sum >= 13 are the
  // complements of those with sum <= 2: {}, {1}, {2} -> 3 of 32, so p = 2*3/32 = 0.1875
  // (not 2*5/32).
  EXPECT_DOUBLE_EQ(wilcoxon_of({1, -2, 3, 4, 5}), 0.1875);
  EXPECT_DOUBLE_EQ(brute_force_wilcoxon_p({1, -2, 3, 4, 5}), 0.1875);
}

TEST(Wilcoxon, ExactMatchesBruteForceEnumeration) {
  std::mt19937_64 g(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t m = 1 + g() % 13;  // 1..13 nonzero differences
    // Distinct magnitudes: a random permutation of 1..m scaled by an irrational-ish step.
    std::vector<int> perm(m);
    for (std::size_t i = 0; i < m; ++i) perm[i] = static_cast<int>(i + 1);
    for (std::size_t i = m - 1; i > 0; --i) std::swap(perm[i], perm[g() % (i + 1)]);
    std::vector<double> d;
    for (std::size_t i = 0; i < m; ++i) {
      if (g() % 5 == 0) d.push_back(0.0);  // zeros, to be dropped
      const double mag = 0.37 * perm[i] + 0.01;
      d.push_back(g() % 2 ? mag : -mag);
    }
    EXPECT_DOUBLE_EQ(wilcoxon_of(d), brute_force_wilcoxon_p(d)) << "trial " << trial;
  }
}

TEST(Wilcoxon, ExactUpToFiftyNormalAbove) {
  // All positive: the exact p is 2 / 2^m. At m = 50 that is 2^-49 ~ 1.8e-15 (the normal
  // approximation would give ~1e-9).
  std::vector<double> d;
  for (int i = 1; i <= 50; ++i) d.push_back(i);
  EXPECT_EQ(wilcoxon_of(d), std::ldexp(1.0, -49));
  // At m = 51 the normal approximation: W+ = 1326, mean 663, var 51*52*103/24.
  d.push_back(51);
  const double z = (1326.0 - 663.0 - 0.5) / std::sqrt(51.0 * 52.0 * 103.0 / 24.0);
  const double expected = std::erfc(z / std::sqrt(2.0));  // 2 (1 - Φ(z))
  EXPECT_NEAR(wilcoxon_of(d) / expected, 1.0, 1e-9);
  EXPECT_NEAR(wilcoxon_of(d), 5.3011e-10, 1e-13);
}

TEST(Wilcoxon, NormalApproximationWithTies) {
  // d = {1,1,-2,3,3,3,-4,5,5,0}: the zero is dropped, m = 9.
  // |d| sorted 1,1,2,3,3,3,4,5,5 -> ranks 1.5,1.5,3,5,5,5,7,8.5,8.5.
  // W+ = 1.5+1.5 + 5+5+5 + 8.5+8.5 = 35 (W- = 3 + 7 = 10; sum 45 = 9*10/2).
  // mean = 9*10/4 = 22.5; var = 9*10*19/24 - ((2³-2) + (3³-3) + (2³-2))/48
  //      = 71.25 - 36/48 = 70.5; z = (|35 - 22.5| - 0.5)/sqrt(70.5) = 12/sqrt(70.5).
  const double z = 12.0 / std::sqrt(70.5);
  const double expected = std::erfc(z / std::sqrt(2.0));
  const double p = wilcoxon_of({1, 1, -2, 3, 3, 3, -4, 5, 5, 0});
  EXPECT_NEAR(p, expected, 1e-12);
  EXPECT_NEAR(p, 0.152952734, 1e-8);
}

TEST(Wilcoxon, ZerosAreDroppedNotRanked) {
  // Wilcoxon's method: same as without the zeros (Pratt's method would rank them).
  EXPECT_DOUBLE_EQ(wilcoxon_of({0, 0, 0, 1, 2, 3, 4, 5}), 0.0625);
  EXPECT_DOUBLE_EQ(wilcoxon_of({0, 1, -2, 0, 3, 4, 5}), 0.1875);
}

TEST(Wilcoxon, AllZeroGivesOneAndSmallCasesAreCapped) {
  const PairedComparison c = compare_paired({1, 2, 3}, {1, 2, 3}, 7);
  EXPECT_EQ(c.n, 3u);
  EXPECT_EQ(c.wilcoxon_p, 1.0);
  EXPECT_EQ(c.median_diff, 0.0);
  EXPECT_EQ(c.ci_lo, 0.0);
  EXPECT_EQ(c.ci_hi, 0.0);
  EXPECT_EQ(c.win_rate, 0.5);
  // m = 1: P(W+ <= 1) = 1, P(W+ >= 1) = 1/2 -> p = 1. d = {1,-2}: W+ = 1,
  // P(W+ <= 1) = 2/4 -> p = min(1, 2 * 2/4) = 1.
  EXPECT_EQ(wilcoxon_of({3.5}), 1.0);
  EXPECT_EQ(wilcoxon_of({1, -2}), 1.0);
}

// ---------------------------------------------------------------- bootstrap CI

TEST(Bootstrap, DeterministicForAGivenSeed) {
  std::mt19937_64 g(1);
  const std::vector<double> a = normal_sample(g, 300, 1.0, 1.0);
  const std::vector<double> ref = normal_sample(g, 300, 1.2, 1.0);
  expect_same_bits(compare_paired(a, ref, 99), compare_paired(a, ref, 99));
}

TEST(Bootstrap, GoldenValuesFromAnIndependentImplementation) {
  // Expected values computed by a separate Python implementation of the documented
  // algorithm (splitmix64 -> xoshiro256**, Lemire bounded integers, resampling from the
  // sorted differences, type-7 quantiles). They pin bit-identical results everywhere.
  {
    const std::vector<double> a{0.31, 1.7,  -0.4, 2.2, 0.9, 1.25,
                                -1.1, 0.05, 3.3,  0.6, 1.05};
    const std::vector<double> ref{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1};
    const PairedComparison c = compare_paired(a, ref, 42, 500);
    EXPECT_EQ(c.median_diff, 0x1.ae147ae147ae1p-3);
    EXPECT_EQ(c.ci_lo, -0x1.6666666666666p-1);
    EXPECT_EQ(c.ci_hi, 0x1.8p+0);
  }
  {
    const std::vector<double> a{2.5, 0.125, 1.0 / 3.0, 4.75, -0.3, 0.7,
                                1.9, 2.05,  -0.65,     0.0,  3.1,  1.45};
    const PairedComparison c =
        compare_paired(a, std::vector<double>(12, 1.0), 0xDEADBEEF, 501);
    EXPECT_EQ(c.median_diff, 0x1.333333333333p-4);
    EXPECT_EQ(c.ci_lo, -0x1.f777777777778p-1);
    EXPECT_EQ(c.ci_hi, 0x1.4666666666666p+0);
  }
  {
    std::vector<double> a, ref;
    for (int i = 0; i < 40; ++i) {
      a.push_back(((i * 37) % 101) / 17.0 - 2.0);
      ref.push_back(((i * 53) % 29) / 7.0 - 2.0);
    }
    const PairedComparison c = compare_paired(a, ref, 7, 999);
    EXPECT_EQ(c.median_diff, 0x1.db6db6db6db7p-1);
    EXPECT_EQ(c.ci_lo, -0x1.8d8d8d8d8d8cdp-5);
    EXPECT_EQ(c.ci_hi, 0x1.8f0f0f0f0f0fp+0);
  }
  {
    // Even n with mixed signs: a resample median is (lo, hi) interpolated as
    // hi - (hi - lo) / 2, which here differs in the last bit from (lo + hi) / 2.
    const std::vector<double> a{1.257,  -1.46,  -0.462, 0.157,
                                -2.971, -2.787, -0.548, -2.333};
    const PairedComparison c = compare_paired(a, std::vector<double>(8, 0.0), 23, 200);
    EXPECT_EQ(c.median_diff, -0x1.010624dd2f1aap+0);
    EXPECT_EQ(c.ci_lo, -0x1.47ae147ae147bp+1);
    EXPECT_EQ(c.ci_hi, -0x1.3851eb851eb85p-3);
  }
}

TEST(Bootstrap, IntervalContainsTheSampleMedian) {
  std::mt19937_64 g(3);
  for (std::size_t n : {7u, 8u, 60u, 401u}) {
    const std::vector<double> a = normal_sample(g, n, 0.5, 2.0);
    const std::vector<double> ref = normal_sample(g, n, 0.0, 2.0);
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = a[i] - ref[i];
    std::sort(d.begin(), d.end());
    const PairedComparison c = compare_paired(a, ref, 12345);
    EXPECT_EQ(c.n, n);
    EXPECT_EQ(c.median_diff, quantile_sorted(d, 0.5)) << n;
    EXPECT_LT(c.ci_lo, c.median_diff) << n;
    EXPECT_GT(c.ci_hi, c.median_diff) << n;
    EXPECT_GE(c.ci_lo, d.front());
    EXPECT_LE(c.ci_hi, d.back());
  }
}

TEST(Bootstrap, NarrowsAsNGrows) {
  std::mt19937_64 g(4);
  const auto width = [&g](std::size_t n) {
    const PairedComparison c =
        compare_paired(normal_sample(g, n, 1.0, 1.0), normal_sample(g, n, 0.0, 1.0), 8);
    EXPECT_LE(c.ci_lo, 1.0 + 0.5);  // true median difference 1, loosely
    EXPECT_GE(c.ci_hi, 1.0 - 0.5);
    return c.ci_hi - c.ci_lo;
  };
  const double w50 = width(50), w2000 = width(2000);
  // Width scales like 1/sqrt(n): expect about sqrt(40) ~ 6.3 times narrower.
  EXPECT_LT(w2000, w50 / 3.0);
  EXPECT_GT(w2000, 0.0);
}

TEST(Bootstrap, DifferentSeedsGiveSlightlyDifferentIntervals) {
  std::mt19937_64 g(6);
  const std::vector<double> a = normal_sample(g, 200, 0.0, 1.0);
  const std::vector<double> ref = normal_sample(g, 200, 0.0, 1.0);
  const PairedComparison c1 = compare_paired(a, ref, 1), c2 = compare_paired(a, ref, 2);
  EXPECT_TRUE(c1.ci_lo != c2.ci_lo || c1.ci_hi != c2.ci_hi);
  EXPECT_EQ(c1.median_diff, c2.median_diff);
  EXPECT_EQ(c1.wilcoxon_p, c2.wilcoxon_p);
  const double w1 = c1.ci_hi - c1.ci_lo, w2 = c2.ci_hi - c2.ci_lo;
  EXPECT_NEAR(w1 / w2, 1.0, 0.3);
  EXPECT_NEAR(c1.ci_lo, c2.ci_lo, 0.3 * w1);
}

TEST(Bootstrap, DependsOnlyOnTheSetOfPairs) {
  std::mt19937_64 g(8);
  std::vector<double> a = normal_sample(g, 101, 0.2, 1.0);
  std::vector<double> ref = normal_sample(g, 101, 0.0, 1.0);
  const PairedComparison c1 = compare_paired(a, ref, 5, 300);
  std::reverse(a.begin(), a.end());
  std::reverse(ref.begin(), ref.end());
  expect_same_bits(c1, compare_paired(a, ref, 5, 300));
}

TEST(Bootstrap, SinglePairAndEmptyInput) {
  const PairedComparison one = compare_paired({3.0}, {1.0}, 1);
  EXPECT_EQ(one.n, 1u);
  EXPECT_EQ(one.median_diff, 2.0);
  EXPECT_EQ(one.ci_lo, 2.0);
  EXPECT_EQ(one.ci_hi, 2.0);
  EXPECT_EQ(one.win_rate, 0.0);
  const PairedComparison none = compare_paired({kNaN, 1.0}, {2.0, kNaN}, 1);
  EXPECT_EQ(none.n, 0u);
  for (double v :
       {none.median_diff, none.ci_lo, none.ci_hi, none.win_rate, none.wilcoxon_p}) {
    EXPECT_TRUE(std::isnan(v));
  }
  EXPECT_EQ(compare_paired({}, {}, 1).n, 0u);
}

TEST(Bootstrap, RejectsInvalidArguments) {
  EXPECT_THROW(compare_paired({1, 2}, {1}, 1), std::invalid_argument);
  EXPECT_THROW(compare_paired({1, 2}, {1, 2}, 1, 0), std::invalid_argument);
}

// ---------------------------------------------------------------- win rate, NaN pairs

TEST(WinRate, TiesCountHalf) {
  // a < ref in pairs 0 and 3, tie in pair 1, loss in pair 2: (2 + 0.5) / 4.
  const std::vector<double> a{1, 2, 3, 4}, ref{2, 2, 2, 5};
  EXPECT_DOUBLE_EQ(compare_paired(a, ref, 1).win_rate, 0.625);
  EXPECT_DOUBLE_EQ(compare_paired(ref, a, 1).win_rate, 0.375);
}

TEST(WinRate, NaNPairsAreDroppedAndNotCounted) {
  const std::vector<double> a{1, kNaN, 3, 4, 5, 0.5};
  const std::vector<double> ref{2, 2, kNaN, 5, kNaN, 0.25};
  const PairedComparison c = compare_paired(a, ref, 3);
  EXPECT_EQ(c.n, 3u);  // pairs 0, 3, 5
  EXPECT_DOUBLE_EQ(c.win_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.median_diff, -1.0);  // d = {-1, -1, 0.25}
  expect_same_bits(c, compare_paired({1, 4, 0.5}, {2, 5, 0.25}, 3));
}

TEST(WinRate, InfinitiesCompareButInfMinusInfIsDropped) {
  // Pair 0: inf - inf is undefined -> dropped; pair 1: a = inf loses; pair 2: a wins.
  const PairedComparison c = compare_paired({kInf, kInf, 1}, {kInf, 1, 2}, 1);
  EXPECT_EQ(c.n, 2u);
  EXPECT_DOUBLE_EQ(c.win_rate, 0.5);
}

// ---------------------------------------------------------------- spearman

TEST(Spearman, MonotoneGivesPlusOrMinusOne) {
  std::vector<double> x, y, z;
  for (int i = 0; i < 20; ++i) {
    x.push_back(i * 0.1);
    y.push_back(std::exp(i * 0.3));  // nonlinear, increasing
    z.push_back(-i * i * 1.0);       // decreasing
  }
  EXPECT_DOUBLE_EQ(spearman(x, y), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, z), -1.0);
  EXPECT_DOUBLE_EQ(spearman(y, z), -1.0);
}

TEST(Spearman, HandExampleWithoutTies) {
  // Rank differences {-1, 1, -1, 1, 0}: 1 - 6*4 / (5*24) = 0.8.
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8);
}

TEST(Spearman, HandExampleWithTies) {
  // x = {1,2,2,3} -> ranks {1, 2.5, 2.5, 4}; y = {1,3,2,4} -> ranks {1,3,2,4}; mean 2.5.
  // Deviations x: {-1.5,0,0,1.5}, y: {-1.5,0.5,-0.5,1.5}. Sxy = 4.5, Sxx = 4.5, Syy = 5.
  // r = 4.5 / sqrt(4.5 * 5) = sqrt(0.9).
  EXPECT_DOUBLE_EQ(spearman({1, 2, 2, 3}, {1, 3, 2, 4}), std::sqrt(0.9));
  EXPECT_DOUBLE_EQ(spearman({1, 3, 2, 4}, {1, 2, 2, 3}), std::sqrt(0.9));
}

TEST(Spearman, NaNPairsDropped) {
  EXPECT_DOUBLE_EQ(spearman({1, kNaN, 2, 2, 7, 3}, {1, 5, 3, 2, kNaN, 4}),
                   std::sqrt(0.9));
}

TEST(Spearman, DegenerateInputsGiveNaN) {
  EXPECT_TRUE(std::isnan(spearman({1, 2}, {2, 1})));
  EXPECT_TRUE(std::isnan(spearman({1, 2, kNaN}, {2, 1, 3})));
  EXPECT_TRUE(std::isnan(spearman({4, 4, 4, 4}, {1, 2, 3, 4})));
  EXPECT_TRUE(std::isnan(spearman({1, 2, 3, 4}, {0, 0, 0, 0})));
  EXPECT_THROW(spearman({1, 2, 3}, {1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc

namespace quadmc {
namespace {

// Failed samples ranked worst are +-inf: a quantile between a finite value and an
// infinite one is that infinity (the limit of the interpolation), not inf - inf = NaN.
TEST(Statistics, QuantileNextToAnInfiniteValueIsInfinite) {
  EXPECT_EQ(quantile_sorted({1.0, INFINITY}, 0.5), INFINITY);
  EXPECT_EQ(quantile_sorted({-INFINITY, 1.0}, 0.5), -INFINITY);
  EXPECT_EQ(quantile_sorted({1.0, 2.0, INFINITY}, 0.25), 1.5);
  EXPECT_EQ(quantile_sorted({1.0, 2.0, INFINITY}, 1.0), INFINITY);
  EXPECT_TRUE(std::isnan(quantile_sorted({-INFINITY, INFINITY}, 0.5)));
}

}  // namespace
}  // namespace quadmc

namespace quadmc {
namespace {

// Holm's step-down adjustment, computed by hand: sorted 0.005, 0.01, 0.03, 0.04 (m = 4)
// -> 4(0.005) = 0.02, max(0.02, 3(0.01)) = 0.03, max(0.03, 2(0.03)) = 0.06,
// max(0.06, 1(0.04)) = 0.06; back in input order.
TEST(Holm, HandComputedExample) {
  const auto h = holm_adjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_DOUBLE_EQ(h[0], 0.03);
  EXPECT_DOUBLE_EQ(h[1], 0.06);
  EXPECT_DOUBLE_EQ(h[2], 0.06);
  EXPECT_DOUBLE_EQ(h[3], 0.02);
}

TEST(Holm, NaNsAreNotCountedAndValuesAreCappedAtOne) {
  const auto h = holm_adjust({0.2, NAN, 0.5});
  EXPECT_DOUBLE_EQ(h[0], 0.4);  // m = 2
  EXPECT_TRUE(std::isnan(h[1]));
  EXPECT_DOUBLE_EQ(h[2], 0.5);
  const auto c = holm_adjust({0.6, 0.7});
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
  EXPECT_TRUE(holm_adjust({}).empty());
  // One p value is its own adjustment; ties keep equal adjusted values.
  EXPECT_EQ(holm_adjust({0.3})[0], 0.3);
  const auto t = holm_adjust({0.01, 0.01});
  EXPECT_EQ(t[0], 0.02);
  EXPECT_EQ(t[1], 0.02);
}

}  // namespace
}  // namespace quadmc
