#include "quadmc/study/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/policies/policy.hpp>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "study/bootstrap.hpp"

namespace quadmc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Evaluate Boost.Math in double precision only, so the results do not depend on the width
// of long double on the platform.
using DoublePolicy =
    boost::math::policies::policy<boost::math::policies::promote_double<false>>;

// numpy's `_lerp`: a + t (b - a), evaluated from the nearer end so that it is monotone
// and exact at t = 0 and t = 1. The early returns keep infinite but equal or zero-weight
// neighbours from producing inf * 0 = NaN, and a strictly interior t with one infinite
// end from producing inf - inf = NaN: the value is that end (failed samples ranked
// worst as +-inf give an infinite quantile, not NaN).
double lerp(double a, double b, double t) {
  if (t == 0.0 || a == b) return a;
  if (t == 1.0) return b;
  if (std::isinf(a) && std::isinf(b)) return NAN;  // -inf .. +inf: no value
  if (std::isinf(a)) return a;
  if (std::isinf(b)) return b;
  const double diff = b - a;
  return t >= 0.5 ? b - diff * (1.0 - t) : a + diff * t;
}

// Median of `buf` (reorders it); equal to quantile_sorted(sorted(buf), 0.5) bit for bit.
double median_inplace(std::vector<double>& buf) {
  const std::size_t n = buf.size();
  const std::size_t upper = n / 2;
  std::nth_element(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(upper),
                   buf.end());
  const double hi = buf[upper];
  if (n % 2 == 1) return hi;
  const double lo =
      *std::max_element(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(upper));
  return lerp(lo, hi, 0.5);
}

// Neumaier's compensated sum.
double compensated_sum(const std::vector<double>& v) {
  double sum = 0.0, c = 0.0;
  for (double x : v) {
    const double t = sum + x;
    if (std::fabs(sum) >= std::fabs(x)) {
      c += (sum - t) + x;
    } else {
      c += (x - t) + sum;
    }
    sum = t;
  }
  return sum + c;
}

// Average ranks (1-based) of `v` (no NaN); `tie_sizes` receives the size of every group
// of equal values that has more than one member.
std::vector<double> average_ranks(const std::vector<double>& v,
                                  std::vector<std::size_t>* tie_sizes = nullptr) {
  const std::size_t n = v.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&v](std::size_t i, std::size_t j) { return v[i] < v[j]; });
  std::vector<double> ranks(n);
  std::size_t i = 0;
  while (i < n) {
    std::size_t j = i + 1;
    while (j < n && v[order[j]] == v[order[i]]) ++j;
    // Positions i+1 .. j (1-based) share their average rank.
    const double r = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = r;
    if (tie_sizes != nullptr && j - i > 1) tie_sizes->push_back(j - i);
    i = j;
  }
  return ranks;
}

using bootstrap::Xoshiro256StarStar;

// Two-sided Wilcoxon signed-rank p-value of the differences `d` (no NaN).
double wilcoxon_signed_rank_p(const std::vector<double>& d) {
  std::vector<double> mag;
  std::vector<bool> positive;
  for (double x : d) {
    if (x == 0.0) continue;  // Wilcoxon's method: zero differences are dropped
    mag.push_back(std::fabs(x));
    positive.push_back(x > 0.0);
  }
  const std::size_t m = mag.size();
  if (m == 0) return 1.0;

  std::vector<std::size_t> ties;
  const std::vector<double> ranks = average_ranks(mag, &ties);
  double w_plus = 0.0;  // ranks are multiples of 1/2: this sum is exact
  for (std::size_t i = 0; i < m; ++i) {
    if (positive[i]) w_plus += ranks[i];
  }

  if (m <= 50 && ties.empty()) {
    // Exact null distribution: count[s] = number of subsets of {1..m} with rank sum s.
    // The counts are at most 2^50, exact in uint64.
    const std::size_t total = m * (m + 1) / 2;
    std::vector<std::uint64_t> count(total + 1, 0);
    count[0] = 1;
    for (std::size_t k = 1; k <= m; ++k) {
      for (std::size_t s = k * (k + 1) / 2; s >= k; --s) count[s] += count[s - k];
    }
    const auto w = static_cast<std::size_t>(w_plus);  // an integer without ties
    std::uint64_t le = 0, ge = 0;
    for (std::size_t s = 0; s <= total; ++s) {
      if (s <= w) le += count[s];
      if (s >= w) ge += count[s];
    }
    // 2 min(le, ge) <= 2^51 converts exactly; the scaling by 2^-m is exact too.
    const double p =
        std::ldexp(2.0 * static_cast<double>(std::min(le, ge)), -static_cast<int>(m));
    return std::min(1.0, p);
  }

  const double md = static_cast<double>(m);
  double tie_term = 0.0;
  for (std::size_t t : ties) {
    const double td = static_cast<double>(t);
    tie_term += td * td * td - td;
  }
  const double mean = md * (md + 1.0) / 4.0;
  const double var = md * (md + 1.0) * (2.0 * md + 1.0) / 24.0 - tie_term / 48.0;
  const double z = std::max(0.0, std::fabs(w_plus - mean) - 0.5) / std::sqrt(var);
  const boost::math::normal_distribution<double, DoublePolicy> normal(0.0, 1.0);
  const double p = 2.0 * boost::math::cdf(boost::math::complement(normal, z));
  return std::min(1.0, p);
}

// Walsh average of two differences; (+inf + -inf) / 2 = 0 (docs/design.md, "Study
// statistics"). Monotone non-decreasing in each argument, so the Walsh averages of a
// sorted row are sorted.
double walsh(double x, double y) {
  if (std::isinf(x) && std::isinf(y) && (x > 0) != (y > 0)) return 0.0;
  return 0.5 * x + 0.5 * y;
}

// Number of Walsh averages (i <= j) of sorted d that are <= t: two pointers, O(n).
std::uint64_t walsh_count_le(const std::vector<double>& d, double t) {
  const std::size_t n = d.size();
  std::uint64_t count = 0;
  std::size_t j = n;  // one past the last j with walsh(d_i, d_j) <= t
  for (std::size_t i = 0; i < n; ++i) {
    while (j > i && walsh(d[i], d[j - 1]) > t) --j;
    if (j <= i) break;
    count += j - i;
  }
  return count;
}

// Total order of doubles (no NaN) as unsigned integers.
std::uint64_t ordered_key(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return (b >> 63) ? ~b : (b | (std::uint64_t{1} << 63));
}

double from_ordered_key(std::uint64_t k) {
  const std::uint64_t b = (k >> 63) ? (k & ~(std::uint64_t{1} << 63)) : ~k;
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// C of the Walsh-average CI of n pairs (docs: compare_worst_rank); 0 when none exists.
std::uint64_t walsh_ci_rank(std::size_t n) {
  const double md = static_cast<double>(n);
  if (n <= 50) {
    const std::size_t total = n * (n + 1) / 2;
    std::vector<std::uint64_t> count(total + 1, 0);
    count[0] = 1;
    for (std::size_t k = 1; k <= n; ++k)
      for (std::size_t s = k * (k + 1) / 2; s >= k; --s) count[s] += count[s - k];
    const double limit = std::ldexp(0.025, static_cast<int>(n));  // 0.025 * 2^n
    std::uint64_t cum = 0, c = 0;                                 // cum = #{T+ <= c - 1}
    while (c <= total && static_cast<double>(cum + count[c]) <= limit) cum += count[c++];
    return c;  // the largest C with P(T+ <= C - 1) <= 0.025
  }
  const double sd = std::sqrt(md * (md + 1.0) * (2.0 * md + 1.0) / 24.0);
  const double c = std::floor(md * (md + 1.0) / 4.0 + 0.5 - 1.959963984540054 * sd);
  return c < 1.0 ? 0 : static_cast<std::uint64_t>(c);
}

}  // namespace

double quantile_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) {
    throw std::invalid_argument("quantile_sorted: empty input");
  }
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("quantile_sorted: p = " + std::to_string(p) +
                                " is outside [0, 1]");
  }
  const std::size_t n = sorted.size();
  const double h = static_cast<double>(n - 1) * p;
  const double j = std::floor(h);
  const auto lo = static_cast<std::size_t>(j);
  const std::size_t hi = std::min(lo + 1, n - 1);
  return lerp(sorted[lo], sorted[hi], h - j);
}

Summary summarize(std::vector<double> values) {
  Summary s;
  s.n = values.size();
  if (s.n == 0) return s;
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); })) {
    throw std::invalid_argument("summarize: input contains NaN");
  }
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(s.n);

  s.mean = compensated_sum(values) / n;
  s.min = values.front();
  s.max = values.back();
  s.p05 = quantile_sorted(values, 0.05);
  s.p25 = quantile_sorted(values, 0.25);
  s.p50 = quantile_sorted(values, 0.50);
  s.p75 = quantile_sorted(values, 0.75);
  s.p95 = quantile_sorted(values, 0.95);
  s.p99 = quantile_sorted(values, 0.99);
  if (s.n < 2) return s;

  // Two-pass variance around the (compensated) mean.
  std::vector<double> sq(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double dev = values[i] - s.mean;
    sq[i] = dev * dev;
  }
  s.std = std::sqrt(compensated_sum(sq) / (n - 1.0));

  const boost::math::students_t_distribution<double, DoublePolicy> t_dist(n - 1.0);
  const double t = boost::math::quantile(t_dist, 0.975);
  const double half = t * s.std / std::sqrt(n);
  s.mean_ci_lo = s.mean - half;
  s.mean_ci_hi = s.mean + half;
  return s;
}

Interval wilson_interval(std::size_t k, std::size_t n, double z) {
  if (k > n) {
    throw std::invalid_argument("wilson_interval: k = " + std::to_string(k) +
                                " exceeds n = " + std::to_string(n));
  }
  if (!(z >= 0.0) || !std::isfinite(z)) {
    throw std::invalid_argument("wilson_interval: z = " + std::to_string(z) +
                                " must be finite and >= 0");
  }
  if (n == 0) return {0.0, 1.0};
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  const double z2 = z * z;
  const double center = kd + 0.5 * z2;
  const double half = z * std::sqrt(kd * (nd - kd) / nd + 0.25 * z2);
  const double denom = nd + z2;
  Interval out;
  out.lo = k == 0 ? 0.0 : std::max(0.0, (center - half) / denom);
  out.hi = k == n ? 1.0 : std::min(1.0, (center + half) / denom);
  return out;
}

PairedComparison compare_paired(const std::vector<double>& a,
                                const std::vector<double>& ref, std::uint64_t seed,
                                int n_boot, MetricDirection direction) {
  const bool higher = direction == MetricDirection::kHigher;
  if (a.size() != ref.size()) {
    throw std::invalid_argument("compare_paired: lengths differ (" +
                                std::to_string(a.size()) + " vs " +
                                std::to_string(ref.size()) + ")");
  }
  if (n_boot < 1) {
    throw std::invalid_argument("compare_paired: n_boot = " + std::to_string(n_boot) +
                                " must be >= 1");
  }

  std::vector<double> d;
  d.reserve(a.size());
  double wins = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double di = a[i] - ref[i];  // NaN if either side is NaN, or inf - inf
    if (std::isnan(di)) continue;
    d.push_back(di);
    if (higher ? a[i] > ref[i] : a[i] < ref[i]) {
      wins += 1.0;
    } else if (a[i] == ref[i]) {
      wins += 0.5;
    }
  }

  PairedComparison out;
  out.n = d.size();
  if (out.n == 0) return out;

  std::sort(d.begin(), d.end());
  out.median_diff = quantile_sorted(d, 0.5);
  out.win_rate = wins / static_cast<double>(out.n);
  out.wilcoxon_p = wilcoxon_signed_rank_p(d);

  Xoshiro256StarStar rng(seed);
  std::vector<double> medians(static_cast<std::size_t>(n_boot));
  // Each resample's median from its index counts (O(n), the same bits), or by selection
  // when d holds a -0.0 (bootstrap.hpp).
  if (std::none_of(d.begin(), d.end(), bootstrap::is_negative_zero)) {
    std::vector<std::uint32_t> count;
    const auto mid = [](double lo, double hi) { return lerp(lo, hi, 0.5); };
    for (double& med : medians)
      med = bootstrap::resample_median_count(d, rng, count, mid);
  } else {
    std::vector<double> resample;
    for (double& med : medians)
      med = bootstrap::resample_median_select(d, rng, resample, median_inplace);
  }
  std::sort(medians.begin(), medians.end());
  out.ci_lo = quantile_sorted(medians, 0.025);
  out.ci_hi = quantile_sorted(medians, 0.975);
  return out;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("spearman: lengths differ (" + std::to_string(x.size()) +
                                " vs " + std::to_string(y.size()) + ")");
  }
  std::vector<double> xs, ys;
  xs.reserve(x.size());
  ys.reserve(y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    xs.push_back(x[i]);
    ys.push_back(y[i]);
  }
  const std::size_t n = xs.size();
  if (n < 3) return kNaN;

  const std::vector<double> rx = average_ranks(xs), ry = average_ranks(ys);
  // Average ranks always have mean (n + 1) / 2; deviations are multiples of 1/2.
  const double mean_rank = 0.5 * static_cast<double>(n + 1);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = rx[i] - mean_rank, dy = ry[i] - mean_rank;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0.0 || syy == 0.0) return kNaN;
  const double r = sxy / std::sqrt(sxx * syy);
  return std::clamp(r, -1.0, 1.0);
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size(), NAN);
  const double m = static_cast<double>(order.size());
  double running = 0.0;
  for (std::size_t j = 0; j < order.size(); ++j) {
    running =
        std::max(running, std::min(1.0, (m - static_cast<double>(j)) * p[order[j]]));
    out[order[j]] = running;
  }
  return out;
}

double walsh_order_statistic(const std::vector<double>& sorted_d, std::uint64_t k) {
  const std::uint64_t n = sorted_d.size(), m = n * (n + 1) / 2;
  if (k < 1 || k > m)
    throw std::invalid_argument("walsh_order_statistic: k = " + std::to_string(k) +
                                " is outside [1, " + std::to_string(m) + "]");
  for (double x : sorted_d)
    if (std::isnan(x)) throw std::invalid_argument("walsh_order_statistic: NaN in d");
  // The smallest t with count(<= t) >= k is the k-th Walsh average itself.
  std::uint64_t lo = ordered_key(-std::numeric_limits<double>::infinity());
  std::uint64_t hi = ordered_key(std::numeric_limits<double>::infinity());
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (walsh_count_le(sorted_d, from_ordered_key(mid)) >= k) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return from_ordered_key(lo) + 0.0;  // -0 -> +0
}

WorstRankComparison compare_worst_rank(const std::vector<double>& a,
                                       const std::vector<double>& ref,
                                       MetricDirection direction) {
  if (direction == MetricDirection::kHigher) {
    // Mirrored: -a vs -ref is a lower-is-better comparison with failures at +inf.
    std::vector<double> na(a.size()), nr(ref.size());
    for (std::size_t i = 0; i < a.size(); ++i) na[i] = -a[i];
    for (std::size_t i = 0; i < ref.size(); ++i) nr[i] = -ref[i];
    WorstRankComparison out = compare_worst_rank(na, nr, MetricDirection::kLower);
    out.shift = -out.shift + 0.0;  // + 0.0: -0 -> +0
    const double lo = out.ci_lo;
    out.ci_lo = -out.ci_hi + 0.0;
    out.ci_hi = -lo + 0.0;
    return out;
  }
  if (a.size() != ref.size())
    throw std::invalid_argument("compare_worst_rank: lengths differ (" +
                                std::to_string(a.size()) + " vs " +
                                std::to_string(ref.size()) + ")");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> d;
  d.reserve(a.size());
  double wins = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == -kInf || ref[i] == -kInf)
      throw std::invalid_argument("compare_worst_rank: -inf at pair " +
                                  std::to_string(i));
    if (std::isnan(a[i]) || std::isnan(ref[i])) continue;
    const double di = (a[i] == kInf && ref[i] == kInf) ? 0.0 : a[i] - ref[i];
    d.push_back(di);
    wins += di < 0.0 ? 1.0 : (di == 0.0 ? 0.5 : 0.0);
  }
  WorstRankComparison out;
  out.n = d.size();
  if (out.n == 0) return out;
  std::sort(d.begin(), d.end());
  out.win_rate = wins / static_cast<double>(out.n);
  out.wilcoxon_p = wilcoxon_signed_rank_p(d);
  const std::uint64_t m = out.n * (out.n + 1) / 2;
  if (m % 2 == 1) {
    out.shift = walsh_order_statistic(d, (m + 1) / 2);
  } else {
    out.shift =
        walsh(walsh_order_statistic(d, m / 2), walsh_order_statistic(d, m / 2 + 1));
  }
  const std::uint64_t c = walsh_ci_rank(out.n);
  if (c >= 1 && c <= m + 1 - c) {
    out.ci_lo = walsh_order_statistic(d, c);
    out.ci_hi = walsh_order_statistic(d, m + 1 - c);
  }
  return out;
}

PairedRateDifference paired_rate_difference(std::size_t both_failed,
                                            std::size_t variant_only,
                                            std::size_t reference_only,
                                            std::size_t neither) {
  PairedRateDifference out;
  out.both_failed = both_failed;
  out.variant_only = variant_only;
  out.reference_only = reference_only;
  out.n = both_failed + variant_only + reference_only + neither;
  if (out.n == 0) return out;
  const double n = static_cast<double>(out.n);
  const double e = static_cast<double>(both_failed),
               f = static_cast<double>(variant_only),
               g = static_cast<double>(reference_only), h = static_cast<double>(neither);
  const double p1 = (e + f) / n, p2 = (e + g) / n;
  out.diff = (f - g) / n;
  const Interval w1 = wilson_interval(both_failed + variant_only, out.n);
  const Interval w2 = wilson_interval(both_failed + reference_only, out.n);
  // Newcombe's corrected correlation phi*: A = eh - fg reduced by N/2 when A > N/2, 0
  // for 0 <= A <= N/2, A itself below 0 (as R contingencytables'
  // Newcombe_square_and_add_CI_paired_2x2 and biostatUZH's confIntPairedProportion).
  const double margins = (e + f) * (g + h) * (e + g) * (f + h);
  const double A = e * h - f * g;
  const double a_star = A > n / 2.0 ? A - n / 2.0 : (A >= 0.0 ? 0.0 : A);
  const double phi = margins > 0.0 ? a_star / std::sqrt(margins) : 0.0;
  const double dl1 = p1 - w1.lo, du1 = w1.hi - p1, dl2 = p2 - w2.lo, du2 = w2.hi - p2;
  out.ci_lo = std::max(
      -1.0,
      out.diff - std::sqrt(std::max(0.0, dl1 * dl1 - 2.0 * phi * dl1 * du2 + du2 * du2)));
  out.ci_hi = std::min(
      1.0,
      out.diff + std::sqrt(std::max(0.0, du1 * du1 - 2.0 * phi * du1 * dl2 + dl2 * dl2)));
  const std::size_t discordant = variant_only + reference_only;
  if (discordant == 0) {
    out.mcnemar_p = 1.0;
  } else {
    const boost::math::binomial_distribution<double, DoublePolicy> bin(
        static_cast<double>(discordant), 0.5);
    const double k = static_cast<double>(std::min(variant_only, reference_only));
    out.mcnemar_p = std::min(1.0, 2.0 * boost::math::cdf(bin, k));
  }
  return out;
}

}  // namespace quadmc
