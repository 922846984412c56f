#include "quadmc/study/sampler.hpp"

#include <boost/random/sobol.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "quadmc/study/parameters.hpp"

namespace quadmc {

namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // 2^64 / golden ratio (odd)

// Domain-separation tags, so that the streams below are unrelated to each other.
constexpr std::uint64_t kSampleTag = 0x5851f42d4c957f2dULL;
constexpr std::uint64_t kRandomTag = 0xd1b54a32d192ed03ULL;
constexpr std::uint64_t kJitterTag = 0x8cb92ba72f3d8dd7ULL;
constexpr std::uint64_t kPermTag = 0xaef17502108ef2d9ULL;
constexpr std::uint64_t kShiftTag = 0xf1357aea2e62a9c5ULL;

// splitmix64 finalizer (Steele, Lea, Flood 2014): a bijection of 64-bit words.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Word j of the counter-based stream keyed by (key, tag). For fixed (key, tag) it is a
// bijection of j.
constexpr std::uint64_t stream_word(std::uint64_t key, std::uint64_t tag,
                                    std::uint64_t j) {
  return mix64(mix64(key ^ tag) + (j + 1) * kGolden);
}

// 53 random bits to a double in (0,1): k 2^-53 for k = word >> 11 in [1, 2^53), and
// 2^-54 for k = 0, so the result is never exactly 0 or 1.
constexpr double to_unit(std::uint64_t word) {
  const std::uint64_t k = word >> 11;
  return k == 0 ? 0x1p-54 : static_cast<double>(k) * 0x1p-53;
}

// Sequential splitmix64 generator.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next() {
    state_ += kGolden;
    return mix64(state_);
  }

 private:
  std::uint64_t state_;
};

// Full 128-bit product of two 64-bit words, in portable 32-bit limbs.
void mul128(std::uint64_t a, std::uint64_t b, std::uint64_t& hi, std::uint64_t& lo) {
  const std::uint64_t a0 = a & 0xffffffffULL, a1 = a >> 32;
  const std::uint64_t b0 = b & 0xffffffffULL, b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffULL) + (p10 & 0xffffffffULL);
  hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  lo = (mid << 32) | (p00 & 0xffffffffULL);
}

// Unbiased integer in [0, bound), bound >= 1 (Lemire, "Fast random integer generation
// in an interval", ACM TOMACS 2019).
std::uint64_t bounded(SplitMix64& rng, std::uint64_t bound) {
  std::uint64_t hi = 0, lo = 0;
  mul128(rng.next(), bound, hi, lo);
  if (lo < bound) {
    const std::uint64_t threshold = (0 - bound) % bound;  // 2^64 mod bound
    while (lo < threshold) mul128(rng.next(), bound, hi, lo);
  }
  return hi;
}

}  // namespace

SamplerKind parse_sampler(const std::string& name) {
  const std::string t = trim(name);
  const auto& names = sampler_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (t == names[i]) return static_cast<SamplerKind>(i);
  throw ConfigError("config key 'study.sampler': '" + t +
                    "' is not a sampler (expected random, lhs, sobol or saltelli)" +
                    did_you_mean(nearest_all(t, sampler_names())));
}

const std::vector<std::string>& sampler_names() {
  static const std::vector<std::string> n{
      sampler_name(SamplerKind::kRandom), sampler_name(SamplerKind::kLhs),
      sampler_name(SamplerKind::kSobol), sampler_name(SamplerKind::kSaltelli)};
  return n;
}

const char* sampler_name(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::kRandom:
      return "random";
    case SamplerKind::kLhs:
      return "lhs";
    case SamplerKind::kSobol:
      return "sobol";
    case SamplerKind::kSaltelli:
      return "saltelli";
  }
  return "random";
}

int sobol_max_dims() {
  return static_cast<int>(boost::random::default_sobol_table::max_dimension);
}

std::uint64_t sample_seed(std::uint64_t master_seed, std::uint64_t index) {
  return stream_word(master_seed, kSampleTag, index);
}

Sampler::Sampler(SamplerKind kind, std::uint64_t master_seed, std::uint64_t n, int dims)
    : kind_(kind), seed_(master_seed), n_(n), dims_(dims) {
  if (dims < 0) {
    throw std::invalid_argument("Sampler: negative dimension count " +
                                std::to_string(dims));
  }
  if (kind == SamplerKind::kSaltelli)
    throw std::invalid_argument(
        "Sampler: saltelli is a design of SampleGenerator (a sobol sampler of 2 dims)");
  const auto d = static_cast<std::size_t>(dims);
  switch (kind) {
    case SamplerKind::kRandom:
    case SamplerKind::kSaltelli:  // refused above
      break;
    case SamplerKind::kLhs: {
      if (n > std::numeric_limits<std::uint32_t>::max()) {
        throw ConfigError("config key 'study.samples': '" + std::to_string(n) +
                          "' is too many samples for the lhs sampler (at most " +
                          std::to_string(std::numeric_limits<std::uint32_t>::max()) +
                          ")");
      }
      const auto nn = static_cast<std::size_t>(n);
      perm_.resize(nn * d);
      for (std::size_t j = 0; j < d; ++j) {
        std::uint32_t* p = perm_.data() + j * nn;
        std::iota(p, p + nn, std::uint32_t{0});
        SplitMix64 rng(stream_word(master_seed, kPermTag, j));
        for (std::size_t k = nn; k > 1; --k) {  // Fisher-Yates, position k-1
          std::swap(p[k - 1], p[bounded(rng, k)]);
        }
      }
      break;
    }
    case SamplerKind::kSobol: {
      if (dims > sobol_max_dims()) {
        throw ConfigError("config key 'study.sampler': 'sobol' supports at most " +
                          std::to_string(sobol_max_dims()) +
                          " random dimensions per sample, this study has " +
                          std::to_string(dims) + " (use random or lhs)");
      }
      if (dims == 0) break;  // Boost's engine refuses zero dimensions
      // Direction numbers of Boost's engine through its documented skip-ahead: seed(m)
      // selects the engine's m-th vector, the Sobol point of Gray code g(m+1); for
      // m = 2^(r+1) - 2, g(m+1) = 2^r, so that vector is direction vector r itself.
      // Any point is then the XOR of the direction vectors of its Gray code's bits.
      boost::random::sobol engine(d);
      direction_.resize(64 * d);
      for (unsigned r = 0; r < 64; ++r) {
        const std::uint64_t m =
            r == 63 ? ~std::uint64_t{0} - 1 : (std::uint64_t{1} << (r + 1)) - 2;
        engine.seed(m);
        engine.generate(direction_.begin() + static_cast<std::ptrdiff_t>(r * d),
                        direction_.begin() + static_cast<std::ptrdiff_t>((r + 1) * d));
      }
      shift_.resize(d);
      for (std::size_t j = 0; j < d; ++j)
        shift_[j] = stream_word(master_seed, kShiftTag, j);
      break;
    }
  }
}

void Sampler::sobol_unshifted(std::uint64_t i, std::uint64_t* out) const {
  if (kind_ != SamplerKind::kSobol) {
    throw std::logic_error("Sampler::sobol_unshifted: not a sobol sampler");
  }
  const auto d = static_cast<std::size_t>(dims_);
  for (std::size_t j = 0; j < d; ++j) out[j] = 0;
  std::uint64_t gray = i ^ (i >> 1);
  for (std::size_t r = 0; gray != 0; ++r, gray >>= 1) {
    if ((gray & 1) == 0) continue;
    const std::uint64_t* v = direction_.data() + r * d;
    for (std::size_t j = 0; j < d; ++j) out[j] ^= v[j];
  }
}

void Sampler::point(std::uint64_t i, double* out) const {
  if (i >= n_) {
    throw std::out_of_range("Sampler::point: sample " + std::to_string(i) +
                            " out of range [0, " + std::to_string(n_) + ")");
  }
  const auto d = static_cast<std::size_t>(dims_);
  switch (kind_) {
    case SamplerKind::kSaltelli:  // never constructed
    case SamplerKind::kRandom: {
      const std::uint64_t s = sample_seed(seed_, i);
      for (std::size_t j = 0; j < d; ++j) out[j] = to_unit(stream_word(s, kRandomTag, j));
      break;
    }
    case SamplerKind::kLhs: {
      const std::uint64_t s = sample_seed(seed_, i);
      const auto nn = static_cast<std::size_t>(n_);
      const double nd = static_cast<double>(n_);
      for (std::size_t j = 0; j < d; ++j) {
        const double stratum = perm_[j * nn + static_cast<std::size_t>(i)];
        const double v = to_unit(stream_word(s, kJitterTag, j));
        double u = (stratum + v) / nd;
        // Rounding may push u onto a stratum boundary (or to 1): step back inside, so
        // that floor(u N) is exactly the stratum and u stays in (0,1).
        while (std::floor(u * nd) > stratum) u = std::nextafter(u, 0.0);
        while (std::floor(u * nd) < stratum) u = std::nextafter(u, 1.0);
        out[j] = u;
      }
      break;
    }
    case SamplerKind::kSobol: {
      // Same point as sobol_unshifted(i), shifted, one coordinate at a time.
      const std::uint64_t gray = i ^ (i >> 1);
      for (std::size_t j = 0; j < d; ++j) {
        std::uint64_t w = shift_[j];
        std::uint64_t g = gray;
        for (std::size_t r = 0; g != 0; ++r, g >>= 1) {
          if (g & 1) w ^= direction_[r * d + j];
        }
        out[j] = to_unit(w);
      }
      break;
    }
  }
}

std::vector<double> Sampler::point(std::uint64_t i) const {
  std::vector<double> out(static_cast<std::size_t>(dims_));
  point(i, out.data());
  return out;
}

}  // namespace quadmc
