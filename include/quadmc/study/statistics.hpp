#pragma once
/// @file
/// Statistics of a Monte Carlo study (docs/design.md, "File layout":
/// `/variants/<v>/summary`,
/// `/variants/<v>/failures`, `/comparison/<v>/<m>`): descriptive summaries, binomial
/// confidence intervals, paired comparisons against the reference variant and rank
/// correlation.
///
/// Every function here is pure: it reads only its arguments, keeps no state and is safe
/// to call concurrently from any number of threads. Results are deterministic; the
/// bootstrap of compare_paired() uses its own generator (not `<random>` distributions),
/// so it is bit-identical across standard libraries and platforms. Functions throw
/// `std::invalid_argument` when a stated precondition is violated.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "quadmc/sim/metric.hpp"

namespace quadmc {

/// Quantile with linear interpolation between order statistics (numpy's default
/// `linear` method, Hyndman-Fan type 7): with `h = (n - 1) p`, `j = floor(h)` and
/// `g = h - j`, the result is `x[j] + g (x[j+1] - x[j])`, evaluated like numpy's
/// monotone two-sided lerp (finite inputs give numpy's value bit for bit; `g == 0`
/// returns `x[j]` exactly).
///
/// @param sorted values sorted ascending; non-empty, no NaN (sortedness is not checked).
/// @param p probability in [0, 1] (dimensionless).
/// @return the p-quantile, in the units of `sorted`.
/// @throws std::invalid_argument if `sorted` is empty or `p` is NaN or outside [0, 1].
/// Thread safety: pure, reentrant.
double quantile_sorted(const std::vector<double>& sorted, double p);

/// Descriptive summary of one metric over the successful samples of a variant (one row
/// of the `/variants/<v>/summary` table). All fields except `n` are in the metric's
/// units. With `n == 0` every floating field is NaN; `mean_ci_*` bound the Student-t
/// 95 % confidence interval of the mean (NaN if n < 2).
struct Summary {
  std::size_t n{0};        ///< number of values summarized
  double mean{NAN};        ///< arithmetic mean (compensated sum, in sorted order)
  double std{NAN};         ///< sample standard deviation (divisor n - 1); NaN if n < 2
  double min{NAN};         ///< smallest value
  double p05{NAN};         ///< 5 % quantile (type 7, see quantile_sorted())
  double p25{NAN};         ///< 25 % quantile
  double p50{NAN};         ///< median
  double p75{NAN};         ///< 75 % quantile
  double p95{NAN};         ///< 95 % quantile
  double p99{NAN};         ///< 99 % quantile
  double max{NAN};         ///< largest value
  double mean_ci_lo{NAN};  ///< lower bound of the 95 % CI of the mean
  double mean_ci_hi{NAN};  ///< upper bound of the 95 % CI of the mean
};

/// Summarizes `values`: mean, sample standard deviation, min/max, quantiles 5, 25, 50,
/// 75, 95, 99 % (type 7) and the Student-t 95 % confidence interval of the mean,
/// `mean ± t(0.975, n-1) std / sqrt(n)` (Boost.Math `students_t` quantile).
///
/// The values are sorted first, so the result does not depend on their order, bit for
/// bit.
///
/// @param values the metric over the successful samples; the caller removes NaNs
///        (±infinity is accepted and propagates). May be empty.
/// @return the summary; `n == 0` gives all-NaN fields, `n == 1` NaN `std` and CI.
/// @throws std::invalid_argument if any value is NaN.
/// Thread safety: pure, reentrant.
Summary summarize(std::vector<double> values);

/// A closed interval `[lo, hi]`; NaN bounds when undefined.
struct Interval {
  double lo{NAN};  ///< lower bound
  double hi{NAN};  ///< upper bound
};

/// Two-sided Wilson score interval for a binomial proportion `k / n` (e.g. a failure
/// rate): `(k + z²/2 ± z sqrt(k (n - k) / n + z²/4)) / (n + z²)`, clamped to [0, 1];
/// `lo` is exactly 0 when `k == 0` and `hi` exactly 1 when `k == n`.
///
/// @param k number of successes (e.g. failed samples), `k <= n`.
/// @param n number of trials; `n == 0` gives `{0, 1}`.
/// @param z standard-normal quantile of the confidence level (finite, >= 0); the
///        default is the 97.5 % quantile, i.e. a 95 % interval.
/// @return the interval (proportions, dimensionless).
/// @throws std::invalid_argument if `k > n` or `z` is negative or not finite.
/// Thread safety: pure, reentrant.
Interval wilson_interval(std::size_t k, std::size_t n, double z = 1.959963984540054);

/// Paired comparison of a variant against the reference variant on the same samples
/// (one `/comparison/<v>/<m>` entry). Differences are `d_i = a_i - ref_i`, in the
/// metric's units, whichever way the metric is better; `win_rate` counts the pairs where
/// the variant is better in the metric's direction. `[ci_lo, ci_hi]` is the percentile
/// bootstrap 95 % CI of median(d).
struct PairedComparison {
  std::size_t n{0};         ///< number of complete pairs
  double median_diff{NAN};  ///< median of d (as quantile_sorted() at p = 0.5)
  double ci_lo{NAN};        ///< lower bound of the bootstrap CI of median(d)
  double ci_hi{NAN};        ///< upper bound of the bootstrap CI of median(d)
  double win_rate{NAN};     ///< fraction of pairs where the variant is better, ties 1/2
  double wilcoxon_p{NAN};   ///< two-sided Wilcoxon signed-rank p-value
};

/// Compares `a` (a variant's metric) with `ref` (the reference's metric) per sample.
///
/// - Pairs where `a_i`, `ref_i` or `d_i` is NaN (the last only for `inf - inf`) are
///   dropped first; `n` counts the remaining, complete pairs.
/// - `median_diff = median(d)`.
/// - `[ci_lo, ci_hi]`: percentile bootstrap: `n_boot` resamples of d with
///   replacement, the median of each, and the type-7 2.5 % and 97.5 % quantiles of
///   those medians. The generator is xoshiro256** seeded through splitmix64 from
///   `seed`, with Lemire's unbiased bounded-integer method; resampling draws from d
///   sorted ascending, so the result depends only on the multiset of pairs and `seed`
///   and is bit-identical across compilers, standard libraries and platforms.
/// - `win_rate = (#{variant better} + #{a_i == ref_i} / 2) / n`, better meaning
///   `a_i < ref_i` for a lower-is-better metric and `a_i > ref_i` for a higher one.
/// - `wilcoxon_p`: two-sided Wilcoxon signed-rank test of median(d) = 0. Zero
///   differences are dropped (Wilcoxon's method) and |d| ranked with average ranks for
///   ties. With m <= 50 nonzero differences and no ties among |d|, the exact null
///   distribution of W+ (dynamic programming over rank sums) gives
///   `p = min(1, 2 min(P(W+ <= w), P(W+ >= w)))`. Otherwise the normal approximation
///   with tie-corrected variance `m(m+1)(2m+1)/24 - Σ(t³ - t)/48` and continuity
///   correction: `z = max(0, |w - m(m+1)/4| - 0.5) / sd`, `p = min(1, 2 (1 - Φ(z)))`.
///   If every d is zero, `p = 1`.
///
/// With `n == 0` every floating field is NaN.
///
/// @param a the variant's metric per sample.
/// @param ref the reference's metric per sample; same length as `a`.
/// @param seed bootstrap seed (any value).
/// @param n_boot number of bootstrap resamples, >= 1. Cost is O(n_boot · n).
/// @param direction which way the metric is better (only `win_rate` depends on it).
/// @throws std::invalid_argument if the lengths differ or `n_boot < 1`.
/// Thread safety: pure, reentrant.
PairedComparison compare_paired(const std::vector<double>& a,
                                const std::vector<double>& ref, std::uint64_t seed,
                                int n_boot = 2000,
                                MetricDirection direction = MetricDirection::kLower);

/// The headline comparison of a variant against the reference over **all** valid pairs
/// (docs/design.md, "Study statistics"): a failed run is ranked worse than any
/// successful one, so a law cannot look better by failing on the hardest cases. The
/// caller encodes a failed run as the metric's worst value: `+infinity` for a
/// lower-is-better metric, `-infinity` for a higher-is-better one (r33_min). The
/// difference of a pair is `d = a - ref` in the metric's units (so a higher-is-better
/// metric's shift is negative when the variant is worse); both failed: `d = 0`.
struct WorstRankComparison {
  std::size_t n{0};      ///< valid pairs (both sides run and valid, failures included)
  double shift{NAN};     ///< Hodges-Lehmann shift: median of the Walsh averages of d
  double ci_lo{NAN};     ///< lower bound of its distribution-free 95 % CI
  double ci_hi{NAN};     ///< upper bound of that CI
  double win_rate{NAN};  ///< fraction of pairs the variant is better, d == 0 counting 1/2
  double wilcoxon_p{
      NAN};  ///< two-sided Wilcoxon signed-rank p of d (failures ranked worst)
};

/// Compares `a` with `ref` per sample with failures ranked worst.
///
/// For a higher-is-better metric the comparison is that of `-a` with `-ref` (failures
/// `-inf` become `+inf`), with `shift` and the interval negated back; IEEE negation is
/// exact, so that is the same arithmetic mirrored. The rules below are stated for a
/// lower-is-better metric.
///
/// - Pairs with a NaN on either side are dropped (not valid); `+inf` marks a failure.
/// - `d_i` as in WorstRankComparison. The Walsh averages are `w_ij = (d_i + d_j) / 2`
///   for i <= j (n (n + 1) / 2 of them) with `(+inf + -inf) / 2 = 0`: one pair where
///   only the variant failed and one where only the reference failed cancel.
/// - `shift`: the median of the Walsh averages (the mean of the middle two when their
///   number is even), found exactly by bisection over the ordered doubles with an O(n)
///   count per step, so O(64 n log n) for any n. It is `+inf` when more than half of
///   the Walsh averages involve a failure of the variant alone.
/// - `[ci_lo, ci_hi] = [w_(C), w_(M + 1 - C)]`, M = n (n + 1) / 2, with C the largest
///   integer such that P(T+ <= C - 1) <= 0.025 under the untied null distribution of
///   the signed-rank statistic T+ of n pairs (exact for n <= 50, else the normal
///   approximation C = floor(M / 2 + 1/2 - 1.96 sd)); NaN when C < 1 (n < 6).
///   Hollander & Wolfe, "Nonparametric statistical methods", section 3.3.
/// - `wilcoxon_p` as compare_paired() computes it on d (zeros dropped, average ranks;
///   every infinite |d| ties with the others at the top ranks).
///
/// @param a the variant's metric per sample, the worst infinity for a failed run, NaN:
///        not valid.
/// @param ref the reference's metric per sample, encoded likewise; same length.
/// @param direction which way the metric is better.
/// @throws std::invalid_argument if the lengths differ or a value is the best infinity
///         (`-inf` for lower-is-better, `+inf` for higher-is-better).
/// Thread safety: pure, reentrant.
WorstRankComparison compare_worst_rank(
    const std::vector<double>& a, const std::vector<double>& ref,
    MetricDirection direction = MetricDirection::kLower);

/// The k-th smallest (1-based, 1 <= k <= n (n + 1) / 2) Walsh average `(d_i + d_j) / 2`,
/// i <= j, of `d` sorted ascending (±inf allowed, `(+inf + -inf) / 2 = 0`): exact, in
/// O(64 n). Throws std::invalid_argument for k out of range or a NaN in d.
double walsh_order_statistic(const std::vector<double>& sorted_d, std::uint64_t k);

/// Paired difference of two failure rates on the same cases: the 2 x 2 table of
/// (variant failed, reference failed) over the valid pairs.
struct PairedRateDifference {
  std::size_t n{0};               ///< valid pairs
  std::size_t both_failed{0};     ///< both failed
  std::size_t variant_only{0};    ///< only the variant failed (discordant, worse)
  std::size_t reference_only{0};  ///< only the reference failed (discordant, better)
  double diff{
      NAN};  ///< variant rate - reference rate = (variant_only - reference_only) / n
  double ci_lo{NAN};  ///< Newcombe's hybrid-score 95 % interval of diff, lower bound
  double ci_hi{NAN};  ///< its upper bound
  double mcnemar_p{
      NAN};  ///< exact two-sided McNemar p (binomial test of the discordant pairs)
};

/// Newcombe (1998), "Improved confidence intervals for the difference between binomial
/// proportions based on paired data", Stat. Med. 17, method 10: with p1, p2 the two
/// rates, [l1, u1] and [l2, u2] their Wilson intervals (wilson_interval()) and phi =
/// phi* the corrected correlation of the 2 x 2 table, A* / sqrt((e+f)(g+h)(e+g)(f+h))
/// with A = eh - fg and A* = A - N/2 for A > N/2, 0 for 0 <= A <= N/2, A for A < 0 (0
/// when a margin is empty),
///   lo = diff - sqrt((p1 - l1)^2 - 2 phi (p1 - l1)(u2 - p2) + (u2 - p2)^2),
///   hi = diff + sqrt((u1 - p1)^2 - 2 phi (u1 - p1)(p2 - l2) + (p2 - l2)^2),
/// clamped to [-1, 1]. McNemar: p = min(1, 2 P(X <= min(b, c))), X ~ Binomial(b + c,
/// 1/2) with b, c the discordant counts; 1 when b + c = 0. n == 0: NaN fields.
/// @param both_failed, variant_only, reference_only, neither the table's cells.
/// Thread safety: pure, reentrant.
PairedRateDifference paired_rate_difference(std::size_t both_failed,
                                            std::size_t variant_only,
                                            std::size_t reference_only,
                                            std::size_t neither);

/// Spearman rank correlation of `x` and `y`: the Pearson correlation of their ranks,
/// with average ranks for ties. Pairs with a NaN on either side are dropped first.
///
/// @param x first variable (any units).
/// @param y second variable; same length as `x`.
/// @return the correlation in [-1, 1]; NaN if fewer than 3 complete pairs remain or
///         either variable is constant over them.
/// @throws std::invalid_argument if the lengths differ.
/// Thread safety: pure, reentrant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

/// Holm's step-down adjustment of m p values (family-wise error rate): with p sorted
/// ascending p_(1) <= ... <= p_(m), adjusted p_(i) = max_{j <= i} min(1, (m - j + 1)
/// p_(j)), returned in the input order. NaN entries are left NaN and not counted in m.
/// Thread safety: pure, reentrant.
std::vector<double> holm_adjust(const std::vector<double>& p);

}  // namespace quadmc
