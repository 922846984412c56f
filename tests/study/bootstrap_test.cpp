// compare_paired's bootstrap internals (src/study/bootstrap.hpp): the resample median
// from index counts gives the bits of the median by selection, from the same draws, and
// the 128-bit product the generator bounds with is exact.

#include "study/bootstrap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "quadmc/study/statistics.hpp"

namespace quadmc {
namespace {

using bootstrap::Xoshiro256StarStar;

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The median as statistics.hpp defines it: type-7 quantile 0.5 of the sorted values.
double sorted_median(std::vector<double>& buf) {
  std::sort(buf.begin(), buf.end());
  return quantile_sorted(buf, 0.5);
}
double middle(double lo, double hi) { return quantile_sorted({lo, hi}, 0.5); }

// Sorted samples of several shapes: distinct values, heavy ties, infinities, zeros.
std::vector<double> shaped(std::mt19937_64& g, std::size_t n, int shape) {
  std::normal_distribution<double> z(0.0, 1.0);
  std::uniform_int_distribution<int> k(-2, 2);
  std::vector<double> d(n);
  for (double& x : d) {
    switch (shape) {
      case 0:
        x = z(g);
        break;
      case 1:  // ties, +0.0 among them
        x = 0.5 * k(g);
        break;
      default:  // failed pairs as infinities, exact zeros
        x = k(g) == 2 ? std::numeric_limits<double>::infinity()
                      : (k(g) == -2 ? -std::numeric_limits<double>::infinity()
                                    : (k(g) == 0 ? 0.0 : z(g)));
    }
  }
  std::sort(d.begin(), d.end());
  return d;
}

TEST(BootstrapMedian, CountsGiveTheBitsOfSelectionFromTheSameDraws) {
  std::mt19937_64 g(11);
  std::vector<std::size_t> sizes;
  for (std::size_t n = 1; n <= 70; ++n) sizes.push_back(n);
  for (std::size_t n : {101u, 1000u, 4097u}) sizes.push_back(n);
  std::vector<double> buf;
  std::vector<std::uint32_t> count;
  int compared = 0;
  for (std::size_t n : sizes) {
    for (int shape = 0; shape < 3; ++shape) {
      const std::vector<double> d = shaped(g, n, shape);
      Xoshiro256StarStar a(1000 * n + shape), b(1000 * n + shape);
      for (int r = 0; r < 20; ++r) {
        const double want = bootstrap::resample_median_select(d, a, buf, sorted_median);
        const double got = bootstrap::resample_median_count(d, b, count, middle);
        ASSERT_EQ(bits(got), bits(want))
            << "n " << n << " shape " << shape << " resample " << r << ": " << got
            << " vs " << want;
        ++compared;
      }
      EXPECT_EQ(a.next(), b.next()) << "the generators drew differently, n " << n;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(sizes.size()) * 3 * 20);
}

TEST(BootstrapMedian, EvenCountsInterpolateTheTwoMiddleDraws) {
  // n = 2: the median of a resample is one of d[0], d[1] or their midpoint, the midpoint
  // exactly when both indices are drawn.
  const std::vector<double> d{1.0, 4.0};
  std::vector<std::uint32_t> count;
  Xoshiro256StarStar rng(5), twin(5);
  bool saw_mid = false, saw_end = false;
  for (int r = 0; r < 200; ++r) {
    const std::uint64_t i = twin.bounded(2), j = twin.bounded(2);
    const double want = i == j ? d[i] : 2.5;
    EXPECT_EQ(bootstrap::resample_median_count(d, rng, count, middle), want) << r;
    (i == j ? saw_end : saw_mid) = true;
  }
  EXPECT_TRUE(saw_mid && saw_end);
}

// statistics.cpp's median by selection (median_inplace): nth_element for the upper
// middle value, the largest below it for the lower one.
double select_median(std::vector<double>& buf) {
  const std::size_t n = buf.size(), upper = n / 2;
  const auto mid = buf.begin() + static_cast<std::ptrdiff_t>(upper);
  std::nth_element(buf.begin(), mid, buf.end());
  if (n % 2 == 1) return *mid;
  return middle(*std::max_element(buf.begin(), mid), *mid);
}

struct Interval2 {
  double lo, hi;
};
// compare_paired's percentile interval of the median difference with the resample
// median by selection (select = true) or by counts.
Interval2 bootstrap_interval(const std::vector<double>& a, const std::vector<double>& ref,
                             std::uint64_t seed, int n_boot, bool select) {
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i) d.push_back(a[i] - ref[i]);
  std::sort(d.begin(), d.end());
  Xoshiro256StarStar rng(seed);
  std::vector<double> medians, buf;
  std::vector<std::uint32_t> count;
  for (int r = 0; r < n_boot; ++r)
    medians.push_back(select
                          ? bootstrap::resample_median_select(d, rng, buf, select_median)
                          : bootstrap::resample_median_count(d, rng, count, middle));
  std::sort(medians.begin(), medians.end());
  return {quantile_sorted(medians, 0.025), quantile_sorted(medians, 0.975)};
}

TEST(BootstrapMedian, NegativeZeroTakesSelectionBitForBit) {
  // Differences -0.0 (= -0.0 - 0.0) and +0.0 around the median: the two zeros compare
  // equal, so counts and selection may return different ones and a bound's sign differs.
  // compare_paired must then give selection's bits. Find such a case first (so that the
  // check below fails if compare_paired counted regardless).
  const std::vector<double> ref(6, 0.0);
  int differing = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    std::vector<double> a{-0.0, 0.0, -0.0, 0.0, 1.0, -1.0};
    std::rotate(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(seed % 6), a.end());
    const Interval2 sel = bootstrap_interval(a, ref, seed, 40, true);
    const Interval2 cnt = bootstrap_interval(a, ref, seed, 40, false);
    if (bits(sel.lo) == bits(cnt.lo) && bits(sel.hi) == bits(cnt.hi)) continue;
    ++differing;
    const PairedComparison c = compare_paired(a, ref, seed, 40);
    EXPECT_EQ(bits(c.ci_lo), bits(sel.lo)) << "seed " << seed;
    EXPECT_EQ(bits(c.ci_hi), bits(sel.hi)) << "seed " << seed;
  }
  EXPECT_GT(differing, 0) << "no case where counting and selection differ: not tested";
  EXPECT_TRUE(bootstrap::is_negative_zero(-0.0));
  EXPECT_FALSE(bootstrap::is_negative_zero(0.0));
}

TEST(BootstrapRng, Int128ProductEqualsTheLimbProduct) {
  std::mt19937_64 g(3);
  std::vector<std::uint64_t> v{0,
                               1,
                               2,
                               0xffffffffULL,
                               0x100000000ULL,
                               0xffffffffffffffffULL,
                               0x8000000000000000ULL};
  for (int i = 0; i < 2000; ++i) v.push_back(g());
  for (std::uint64_t x : v) {
    for (std::uint64_t y : std::vector<std::uint64_t>{v[0], v[1], v[3], v[5],
                                                      x ^ 0x5555555555555555ULL, g()}) {
      std::uint64_t h1, l1, h2, l2;
      Xoshiro256StarStar::mul128(x, y, h1, l1);
      Xoshiro256StarStar::mul128_limbs(x, y, h2, l2);
      ASSERT_EQ(h1, h2) << x << " * " << y;
      ASSERT_EQ(l1, l2) << x << " * " << y;
    }
  }
  std::uint64_t h, l;
  Xoshiro256StarStar::mul128_limbs(0xffffffffffffffffULL, 0xffffffffffffffffULL, h, l);
  EXPECT_EQ(h, 0xfffffffffffffffeULL);  // (2^64 - 1)^2 = 2^128 - 2^65 + 1
  EXPECT_EQ(l, 1u);
}

}  // namespace
}  // namespace quadmc
