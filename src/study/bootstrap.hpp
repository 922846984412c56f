#pragma once
// Internal: the generator and the resample median of compare_paired's percentile
// bootstrap (include/quadmc/study/statistics.hpp documents the algorithm; docs/design.md,
// "Summary statistics").

#include <cmath>
#include <cstdint>
#include <vector>

namespace quadmc::bootstrap {

/// xoshiro256** (Blackman & Vigna), state filled by splitmix64 from the seed.
class Xoshiro256StarStar {
 public:
  /// Generator seeded with `seed` (its four state words: splitmix64 from it).
  explicit Xoshiro256StarStar(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& s : s_) s = splitmix64(x);
  }

  /// The next 64 random bits.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform integer in [0, range), range >= 1 (Lemire 2019, "Fast random integer
  /// generation in an interval"; unbiased, with rejection).
  std::uint64_t bounded(std::uint64_t range) {
    std::uint64_t hi, lo;
    mul128(next(), range, hi, lo);
    if (lo < range) {
      const std::uint64_t threshold = (0 - range) % range;
      while (lo < threshold) mul128(next(), range, hi, lo);
    }
    return hi;
  }

  /// Full 64 x 64 -> 128-bit product (exact: the compiler's 128-bit type where it has
  /// one, 32-bit limbs otherwise; the same bits either way).
  static void mul128(std::uint64_t a, std::uint64_t b, std::uint64_t& hi,
                     std::uint64_t& lo) {
#if defined(__SIZEOF_INT128__)
    const unsigned __int128 p = static_cast<unsigned __int128>(a) * b;
    hi = static_cast<std::uint64_t>(p >> 64);
    lo = static_cast<std::uint64_t>(p);
#else
    mul128_limbs(a, b, hi, lo);
#endif
  }
  /// The same product from 32-bit limbs (portable; the tests compare both).
  static void mul128_limbs(std::uint64_t a, std::uint64_t b, std::uint64_t& hi,
                           std::uint64_t& lo) {
    constexpr std::uint64_t kMask = 0xffffffffULL;
    const std::uint64_t a0 = a & kMask, a1 = a >> 32;
    const std::uint64_t b0 = b & kMask, b1 = b >> 32;
    const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const std::uint64_t mid = (p00 >> 32) + (p01 & kMask) + (p10 & kMask);
    hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    lo = (mid << 32) | (p00 & kMask);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t s_[4];
};

/// True when x is -0.0.
inline bool is_negative_zero(double x) { return x == 0.0 && std::signbit(x); }

/// One resample's median by selection: d.size() draws of d (sorted ascending, no NaN)
/// into `buf`, then `median(buf)` (which may reorder buf). The definition.
template <class Median>
double resample_median_select(const std::vector<double>& d, Xoshiro256StarStar& rng,
                              std::vector<double>& buf, const Median& median) {
  buf.resize(d.size());
  for (double& v : buf) v = d[rng.bounded(d.size())];
  return median(buf);
}

/// The same median from how often each index is drawn: as d is sorted, the k-th
/// smallest drawn value is d at the k-th smallest drawn index. The same draws in the same
/// order, O(n) without moving values. Bit-identical to resample_median_select when no
/// element of d is -0.0 (equal values then have equal bits, so every order statistic is
/// one bit pattern; with -0.0 and +0.0 both present a selection may return either).
/// `lerp(lo, hi)` combines the two middle values of an even count. `count` is scratch.
/// d must not be empty.
template <class Lerp>
double resample_median_count(const std::vector<double>& d, Xoshiro256StarStar& rng,
                             std::vector<std::uint32_t>& count, const Lerp& lerp) {
  const std::size_t n = d.size();
  count.assign(n, 0);
  for (std::size_t j = 0; j < n; ++j) ++count[rng.bounded(n)];
  const std::size_t upper = n / 2;  // rank of the upper middle value (0-based)
  // Walk the indices in order until the cumulative count passes rank upper - 1 (lo)
  // and rank upper (hi).
  std::size_t i = 0, seen = count[0];
  if (n % 2 == 0) {
    while (seen <= upper - 1) seen += count[++i];
    const double lo = d[i];
    while (seen <= upper) seen += count[++i];
    return lerp(lo, d[i]);
  }
  while (seen <= upper) seen += count[++i];
  return d[i];
}

}  // namespace quadmc::bootstrap
