// The comparisons that count failures (statistics.hpp): Walsh order statistics and the
// Hodges-Lehmann shift with its distribution-free CI, the worst-rank comparison of all
// pairs, and the paired failure-rate difference (Newcombe's interval, exact McNemar).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "quadmc/study/statistics.hpp"

namespace quadmc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double uniform01(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

double normal01(std::mt19937_64& g) {
  const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Every Walsh average of d by brute force, sorted ((+inf + -inf) / 2 = 0).
std::vector<double> all_walsh(const std::vector<double>& d) {
  std::vector<double> w;
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i; j < d.size(); ++j) {
      const bool cancel = std::isinf(d[i]) && std::isinf(d[j]) && d[i] != d[j];
      w.push_back(cancel ? 0.0 : 0.5 * d[i] + 0.5 * d[j]);
    }
  std::sort(w.begin(), w.end());
  return w;
}

TEST(WalshOrderStatistic, EqualsBruteForceForEveryRankWithTiesAndInfinities) {
  std::mt19937_64 g(11);
  for (int rep = 0; rep < 20; ++rep) {
    std::vector<double> d(3 + rep);
    for (double& x : d) {
      const double u = uniform01(g);
      x = u < 0.15   ? kInf
          : u < 0.25 ? -kInf
          : u < 0.35 ? 0.0
                     : std::round(8 * normal01(g)) / 4;
    }
    std::sort(d.begin(), d.end());
    const std::vector<double> w = all_walsh(d);
    for (std::uint64_t k = 1; k <= w.size(); ++k)
      ASSERT_EQ(walsh_order_statistic(d, k), w[k - 1]) << "rep " << rep << " k " << k;
  }
  EXPECT_THROW(walsh_order_statistic({1.0, 2.0}, 0), std::invalid_argument);
  EXPECT_THROW(walsh_order_statistic({1.0, 2.0}, 4), std::invalid_argument);
  EXPECT_THROW(walsh_order_statistic({1.0, kNaN}, 1), std::invalid_argument);
}

TEST(WorstRank, ShiftIsTheMedianOfTheWalshAveragesAndCiUsesTheExactRankForNine) {
  // n = 9 pairs: M = 45 Walsh averages; the median is the 23rd. Under the null, T+ of 9
  // pairs has P(T+ <= 5) = 10/512 = 0.0195 <= 0.025 < P(T+ <= 6) = 14/512, so C = 6 and
  // the 95 % interval is [w_(6), w_(40)] (Hollander & Wolfe's table: P(T+ >= 40) = .020).
  const std::vector<double> a = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> ref = {0.878, 0.647, 0.598, 2.05, 1.06,
                                   1.29,  1.06,  3.14,  1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i) d.push_back(a[i] - ref[i]);
  std::sort(d.begin(), d.end());
  const std::vector<double> w = all_walsh(d);
  ASSERT_EQ(w.size(), 45u);
  const WorstRankComparison c = compare_worst_rank(a, ref);
  EXPECT_EQ(c.n, 9u);
  EXPECT_EQ(c.shift, w[22]);
  EXPECT_EQ(c.ci_lo, w[5]);
  EXPECT_EQ(c.ci_hi, w[39]);
  // R: wilcox.test(x, y, paired = TRUE) gives V = 40, p = 0.03906 (exact, two-sided).
  EXPECT_NEAR(c.wilcoxon_p, 0.0390625, 1e-12);
  EXPECT_NEAR(c.win_rate, 2.0 / 9.0, 1e-15);
}

TEST(WorstRank, EvenNumberOfWalshAveragesAveragesTheMiddleTwo) {
  // n = 3: M = 6, the shift is the mean of w_(3) and w_(4).
  const WorstRankComparison c = compare_worst_rank({1.0, 2.0, 10.0}, {0.0, 0.0, 0.0});
  const std::vector<double> w = all_walsh({1.0, 2.0, 10.0});
  EXPECT_EQ(c.shift, 0.5 * w[2] + 0.5 * w[3]);
  EXPECT_TRUE(std::isnan(c.ci_lo));  // n < 6: no 95 % interval exists
}

TEST(WorstRank, CiCoversTheTrueShiftAtTheNominalRate) {
  // Symmetric (normal) differences around 0.3: the Walsh-average interval is exact
  // for n <= 50 (coverage >= 95 %) and asymptotic beyond.
  for (std::size_t n : {30u, 80u}) {
    std::mt19937_64 g(1234 + n);
    int covered = 0;
    const int reps = 1500;
    for (int r = 0; r < reps; ++r) {
      std::vector<double> a(n), ref(n, 0.0);
      for (double& x : a) x = 0.3 + normal01(g);
      const WorstRankComparison c = compare_worst_rank(a, ref);
      covered += (c.ci_lo <= 0.3 && 0.3 <= c.ci_hi) ? 1 : 0;
    }
    const double coverage = static_cast<double>(covered) / reps;
    EXPECT_GT(coverage, 0.93) << "n = " << n;
    EXPECT_LT(coverage, 0.97) << "n = " << n;
  }
}

TEST(WorstRank, FailuresRankWorstAndBothFailedPairsTie) {
  // Variant fails on pair 0, reference on pair 1, both on pair 2, pair 3 not valid.
  const WorstRankComparison c =
      compare_worst_rank({kInf, 1.0, kInf, kNaN, 2.0}, {1.0, kInf, kInf, 1.0, 1.0});
  EXPECT_EQ(c.n, 4u);
  // d = {+inf, -inf, 0, 1}; wins: pair 1 (1), pair 2 (1/2).
  EXPECT_DOUBLE_EQ(c.win_rate, 1.5 / 4.0);
  // Walsh averages sorted: -inf, -inf, -inf, 0, 0, 0.5, 1, inf, inf, inf -> median 1/4.
  EXPECT_DOUBLE_EQ(c.shift, 0.25);
  EXPECT_THROW(compare_worst_rank({-kInf}, {1.0}), std::invalid_argument);
  EXPECT_THROW(compare_worst_rank({1.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(compare_worst_rank({kNaN}, {1.0}).n, 0u);
}

// Synthetic pairs: the law fails on the hardest `fail_share` of the cases (difficulty
// above 1 - fail_share) and elsewhere equals the reference times `factor` with a small
// symmetric noise.
struct SyntheticPairs {
  std::vector<double> a, ref, a_ok, ref_ok;
  std::size_t failed{0};
};

SyntheticPairs synthetic_pairs(std::size_t n, double fail_share, double factor) {
  std::mt19937_64 g(2026);
  SyntheticPairs s;
  for (std::size_t i = 0; i < n; ++i) {
    const double difficulty = uniform01(g);
    const double r = (1.0 + difficulty) * std::exp(0.1 * normal01(g));
    const double x =
        difficulty > 1.0 - fail_share ? kInf : factor * r * std::exp(0.02 * normal01(g));
    s.a.push_back(x);
    s.ref.push_back(r);
    if (std::isfinite(x)) {
      s.a_ok.push_back(x);
      s.ref_ok.push_back(r);
    } else {
      ++s.failed;
    }
  }
  return s;
}

// The survivor bias the worst-rank comparison exists for: the worse law fails on the
// hardest 20 % of the cases and equals the reference on the rest.
TEST(WorstRank, DetectsALawFailingTwentyPercentThatSurvivorsOnlyCannotSee) {
  const std::size_t n = 200;
  const SyntheticPairs s = synthetic_pairs(n, 0.2, 1.0);
  ASSERT_GT(s.failed, 30u);
  ASSERT_LT(s.failed, 50u);
  const PairedComparison survivors = compare_paired(s.a_ok, s.ref_ok, 7);
  EXPECT_EQ(survivors.n, n - s.failed);
  EXPECT_GT(survivors.wilcoxon_p, 0.05);  // survivors only: no difference
  EXPECT_LT(std::fabs(survivors.median_diff), 0.01);
  const WorstRankComparison all = compare_worst_rank(s.a, s.ref);
  EXPECT_EQ(all.n, n);
  EXPECT_GT(all.shift, 0.0);  // all pairs: it is worse
  EXPECT_GT(all.ci_lo, 0.0);
  EXPECT_LT(all.wilcoxon_p, 1e-6);
  EXPECT_LT(all.win_rate, 0.45);
  // Its failure-rate difference is detected by the paired test as well.
  const PairedRateDifference f = paired_rate_difference(0, s.failed, 0, n - s.failed);
  EXPECT_DOUBLE_EQ(f.diff, static_cast<double>(s.failed) / n);
  EXPECT_GT(f.ci_lo, 0.1);
  EXPECT_LT(f.mcnemar_p, 1e-9);
}

// A trade-off: 5 % better on the 80 % it survives. Survivors only reports a strong
// improvement; with the failures ranked worst the evidence nearly vanishes (the rank
// test weighs 80 % of small gains against 20 % of failures), and the failure-rate
// difference names the cost.
TEST(WorstRank, ATradeOffIsNotReportedAsAClearImprovement) {
  const std::size_t n = 200;
  const SyntheticPairs s = synthetic_pairs(n, 0.2, 0.95);
  const PairedComparison survivors = compare_paired(s.a_ok, s.ref_ok, 7);
  EXPECT_LT(survivors.median_diff, 0.0);
  EXPECT_LT(survivors.wilcoxon_p, 1e-12);
  const WorstRankComparison all = compare_worst_rank(s.a, s.ref);
  EXPECT_GT(all.wilcoxon_p, 1e-3);
  EXPECT_GT(all.ci_hi, survivors.ci_hi);
  EXPECT_GT(paired_rate_difference(0, s.failed, 0, n - s.failed).ci_lo, 0.1);
}

TEST(PairedRateDifference, McNemarIsTheExactBinomialTestOfTheDiscordantPairs) {
  // b = 1, c = 9: p = 2 P(X <= 1), X ~ Bin(10, 1/2) = 2 * 11 / 1024.
  EXPECT_NEAR(paired_rate_difference(3, 1, 9, 87).mcnemar_p, 22.0 / 1024.0, 1e-15);
  EXPECT_NEAR(paired_rate_difference(3, 9, 1, 87).mcnemar_p, 22.0 / 1024.0, 1e-15);
  EXPECT_EQ(paired_rate_difference(3, 5, 5, 87).mcnemar_p, 1.0);
  EXPECT_EQ(paired_rate_difference(3, 0, 0, 97).mcnemar_p, 1.0);
  const PairedRateDifference none = paired_rate_difference(0, 0, 0, 0);
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.diff));
}

TEST(PairedRateDifference, IntervalIsNewcombesHybridScoreOnASmallTable) {
  // e, f, g, h = 2, 3, 1, 4 (n = 10): p1 = 0.5, p2 = 0.3; A = eh - fg = 5 <= n/2, so
  // Newcombe's corrected phi* = 0.
  const PairedRateDifference r = paired_rate_difference(2, 3, 1, 4);
  const Interval w1 = wilson_interval(5, 10), w2 = wilson_interval(3, 10);
  const double dl1 = 0.5 - w1.lo, du1 = w1.hi - 0.5, dl2 = 0.3 - w2.lo, du2 = w2.hi - 0.3;
  EXPECT_NEAR(r.diff, 0.2, 1e-15);
  EXPECT_NEAR(r.ci_lo, 0.2 - std::sqrt(dl1 * dl1 + du2 * du2), 1e-15);
  EXPECT_NEAR(r.ci_hi, 0.2 + std::sqrt(du1 * du1 + dl2 * dl2), 1e-15);
}

// Newcombe (1998) method 10 with phi* = (A - N/2) / sqrt(margins) for A > N/2, the
// published implementations' values (R contingencytables
// Newcombe_square_and_add_CI_paired_2x2, biostatUZH confIntPairedProportion); with the
// uncorrected phi the first would be [-0.1174, -0.0059], the second [-0.0173, 0.0173].
TEST(PairedRateDifference, NewcombesCorrectedPhiMatchesPublishedImplementations) {
  const PairedRateDifference a = paired_rate_difference(59, 6, 16, 80);
  EXPECT_NEAR(a.ci_lo, -0.1186, 5e-5);
  EXPECT_NEAR(a.ci_hi, -0.0046, 5e-5);
  // Two variants failing on the same 8 of 200 cases (the default study's teel+asbs2
  // against teel+sbs): no discordant pair, an interval symmetric about 0.
  const PairedRateDifference b = paired_rate_difference(8, 0, 0, 192);
  EXPECT_EQ(b.diff, 0.0);
  EXPECT_NEAR(b.ci_lo, -0.0199, 5e-5);
  EXPECT_NEAR(b.ci_hi, 0.0199, 5e-5);
  EXPECT_NEAR(b.ci_lo, -b.ci_hi, 1e-15);
  // A negative correlation is not corrected: phi* = A / sqrt(margins).
  const PairedRateDifference c = paired_rate_difference(0, 5, 5, 0);
  const Interval w = wilson_interval(5, 10);
  const double dl = 0.5 - w.lo, du = w.hi - 0.5;  // phi* = -25 / 25 = -1
  EXPECT_NEAR(c.ci_lo, -std::sqrt(dl * dl + 2 * dl * du + du * du), 1e-15);
}

TEST(PairedRateDifference, CoversTheTrueDifferenceForCorrelatedPairs) {
  // Cells (both, variant only, reference only, neither) with probabilities
  // (0.06, 0.07, 0.02, 0.85): true difference 0.05, strongly correlated failures. The
  // correlation term narrows the interval: without it (phi = 0) the coverage is 0.996.
  std::mt19937_64 g(77);
  const int reps = 3000;
  const std::size_t n = 200;
  int covered = 0;
  for (int r = 0; r < reps; ++r) {
    std::size_t c[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      const double u = uniform01(g);
      ++c[u < 0.06 ? 0 : u < 0.13 ? 1 : u < 0.15 ? 2 : 3];
    }
    const PairedRateDifference d = paired_rate_difference(c[0], c[1], c[2], c[3]);
    covered += (d.ci_lo <= 0.05 && 0.05 <= d.ci_hi) ? 1 : 0;
  }
  const double coverage = static_cast<double>(covered) / reps;
  EXPECT_GT(coverage, 0.93);
  EXPECT_LT(coverage, 0.975);
}

// A higher-is-better comparison is the lower-is-better one of the negated values,
// mirrored back exactly (IEEE negation), with failures at -inf.
TEST(WorstRank, AHigherIsBetterComparisonIsTheMirroredOne) {
  std::mt19937_64 g(5);
  std::vector<double> a, r, na, nr;
  for (int i = 0; i < 60; ++i) {
    const double x = uniform01(g), y = uniform01(g) + 0.05;
    a.push_back(i % 9 == 0 ? -INFINITY : x);
    r.push_back(i % 13 == 0 ? -INFINITY : y);
    na.push_back(-a.back());
    nr.push_back(-r.back());
  }
  const WorstRankComparison hi = compare_worst_rank(a, r, MetricDirection::kHigher);
  const WorstRankComparison lo = compare_worst_rank(na, nr, MetricDirection::kLower);
  EXPECT_EQ(hi.n, lo.n);
  EXPECT_EQ(hi.shift, -lo.shift);
  EXPECT_EQ(hi.ci_lo, -lo.ci_hi);
  EXPECT_EQ(hi.ci_hi, -lo.ci_lo);
  EXPECT_EQ(hi.win_rate, lo.win_rate);
  EXPECT_EQ(hi.wilcoxon_p, lo.wilcoxon_p);
  EXPECT_LT(hi.shift, 0.0);  // the variant is lower: worse when higher is better
  EXPECT_LT(hi.win_rate, 0.5);
  // The best infinity is refused in either direction.
  EXPECT_THROW(compare_worst_rank({INFINITY}, {1.0}, MetricDirection::kHigher),
               std::invalid_argument);
  EXPECT_THROW(compare_worst_rank({-INFINITY}, {1.0}, MetricDirection::kLower),
               std::invalid_argument);
  // compare_paired's win rate follows the direction too.
  EXPECT_EQ(compare_paired({2.0, 3.0}, {1.0, 3.0}, 1, 10, MetricDirection::kHigher).win_rate,
            0.75);
  EXPECT_EQ(compare_paired({2.0, 3.0}, {1.0, 3.0}, 1, 10, MetricDirection::kLower).win_rate,
            0.25);
}

}  // namespace
}  // namespace quadmc
