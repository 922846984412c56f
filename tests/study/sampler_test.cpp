#include "quadmc/study/sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

constexpr std::uint64_t kSeed = 20261212;

// All points of a sampler, row-major (n x dims), computed in index order.
std::vector<double> all_points(const Sampler& s) {
  const auto d = static_cast<std::size_t>(s.dims());
  std::vector<double> out(static_cast<std::size_t>(s.n()) * d);
  for (std::uint64_t i = 0; i < s.n(); ++i) s.point(i, out.data() + i * d);
  return out;
}

void expect_open_unit(const std::vector<double>& v) {
  for (const double x : v) {
    ASSERT_GT(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
}

TEST(Sampler, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(parse_sampler("random"), SamplerKind::kRandom);
  EXPECT_EQ(parse_sampler(" lhs "), SamplerKind::kLhs);
  EXPECT_EQ(parse_sampler("sobol"), SamplerKind::kSobol);
  for (const auto k : {SamplerKind::kRandom, SamplerKind::kLhs, SamplerKind::kSobol}) {
    EXPECT_EQ(parse_sampler(sampler_name(k)), k);
  }
  for (const char* bad : {"halton", "", "Sobol", "lhs2"}) {
    try {
      parse_sampler(bad);
      ADD_FAILURE() << "no exception for '" << bad << "'";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("study.sampler"), std::string::npos) << msg;
      EXPECT_NE(msg.find("'" + std::string(bad) + "'"), std::string::npos) << msg;
    }
  }
}

TEST(Sampler, SampleSeedIsPureAndDistinct) {
  const int n = 100000;
  std::vector<std::uint64_t> seeds(n);
  for (int i = 0; i < n; ++i) seeds[i] = sample_seed(kSeed, i);
  for (int i = 0; i < n; i += 997) EXPECT_EQ(sample_seed(kSeed, i), seeds[i]);
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += sample_seed(kSeed + 1, i) == seeds[i];
  EXPECT_EQ(same, 0);
  // Consecutive master seeds must not give shifted copies of the same stream.
  EXPECT_NE(sample_seed(1, 1), sample_seed(2, 0));
}

TEST(Sampler, GoldenValuesArePinned) {
  // Studies are reproducible across builds and platforms only if these never change:
  // the streams are pure 64-bit integer arithmetic, so these values are exact.
  EXPECT_EQ(sample_seed(1, 0), 0xe217e7ac4d85e060ULL);
  const double golden[3][3] = {
      {0x1.b50d8be3e7f17p-1, 0x1.4c5196253a2f6p-2, 0x1.2f8662c4ed9ebp-1},   // random
      {0x1.92fbc0aad507fp-3, 0x1.61cd72b0f1b0cp-4, 0x1.87636df983412p-1},   // lhs
      {0x1.204f35534713bp-1, 0x1.075c4703c8b64p-1, 0x1.ffdd8886867bap-1}};  // sobol
  int row = 0;
  for (const auto k : {SamplerKind::kRandom, SamplerKind::kLhs, SamplerKind::kSobol}) {
    SCOPED_TRACE(sampler_name(k));
    const std::vector<double> p = Sampler(k, 1, 4, 3).point(3);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(p[j], golden[row][j]) << j;
    ++row;
  }
}

TEST(Sampler, RandomIsIndependentOfNAndDims) {
  const Sampler small(SamplerKind::kRandom, kSeed, 10, 6);
  const Sampler large(SamplerKind::kRandom, kSeed, 1000, 6);
  const Sampler twin(SamplerKind::kRandom, kSeed, 10, 6);
  const Sampler narrow(SamplerKind::kRandom, kSeed, 1000, 2);
  const Sampler other(SamplerKind::kRandom, kSeed + 1, 10, 6);
  for (std::uint64_t i = 0; i < 10; ++i) {
    const auto a = small.point(i);
    EXPECT_EQ(a, large.point(i)) << i;
    EXPECT_EQ(a, twin.point(i)) << i;
    const auto b = narrow.point(i);
    EXPECT_EQ(b[0], a[0]);
    EXPECT_EQ(b[1], a[1]);
    const auto c = other.point(i);
    for (int j = 0; j < 6; ++j) EXPECT_NE(c[j], a[j]);
    expect_open_unit(a);
  }
}

TEST(Sampler, RandomMomentsAreUniform) {
  const Sampler s(SamplerKind::kRandom, kSeed, 20000, 5);  // 1e5 draws
  const std::vector<double> v = all_points(s);
  expect_open_unit(v);
  double sum = 0, sum2 = 0;
  for (const double x : v) sum += x;
  const double mean = sum / v.size();
  for (const double x : v) sum2 += (x - mean) * (x - mean);
  const double var = sum2 / (v.size() - 1);
  // Standard errors: 9.1e-4 for the mean, 2.4e-4 for the variance; 5 of them allowed.
  EXPECT_NEAR(mean, 0.5, 4.6e-3);
  EXPECT_NEAR(var, 1.0 / 12, 1.2e-3);
  // Neighbouring coordinates are uncorrelated (standard error 1/sqrt(n) = 3.5e-3).
  double cov = 0;
  for (std::size_t i = 0; i < 20000; ++i) cov += (v[i * 5] - 0.5) * (v[i * 5 + 1] - 0.5);
  EXPECT_NEAR(cov / 20000 * 12, 0.0, 5 * 3.5e-3 * 2);
}

TEST(Sampler, LhsPutsExactlyOnePointInEveryStratum) {
  for (const std::uint64_t n : {1, 7, 100}) {
    SCOPED_TRACE(n);
    const int dims = 5;
    const Sampler s(SamplerKind::kLhs, kSeed, n, dims);
    const std::vector<double> v = all_points(s);
    expect_open_unit(v);
    for (int j = 0; j < dims; ++j) {
      std::vector<int> hits(n, 0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::uint64_t>(std::floor(v[i * dims + j] * n));
        ASSERT_LT(k, n);
        ++hits[k];
      }
      for (std::uint64_t k = 0; k < n; ++k) EXPECT_EQ(hits[k], 1) << "dim " << j;
    }
  }
}

TEST(Sampler, LhsDimensionsArePermutedIndependently) {
  const std::uint64_t n = 100;
  const Sampler s(SamplerKind::kLhs, kSeed, n, 3);
  const Sampler twin(SamplerKind::kLhs, kSeed, n, 3);
  const Sampler other(SamplerKind::kLhs, kSeed + 1, n, 3);
  const auto v = all_points(s);
  EXPECT_EQ(v, all_points(twin));
  EXPECT_NE(v, all_points(other));
  int same01 = 0, identity = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const auto k0 = static_cast<std::uint64_t>(v[i * 3] * n);
    const auto k1 = static_cast<std::uint64_t>(v[i * 3 + 1] * n);
    same01 += k0 == k1;
    identity += k0 == i;
  }
  // For independent random permutations both counts are ~Poisson(1).
  EXPECT_LT(same01, 10);
  EXPECT_LT(identity, 10);
}

TEST(Sampler, SobolUnshiftedMatchesReferenceSequence) {
  // Joe-Kuo (new-joe-kuo-6.21201) Sobol points 0..7 of dimensions 1-3; point 0 is the
  // origin, which Boost's engine skips (its first vector is our index 1).
  const double ref[8][3] = {{0, 0, 0},
                            {0.5, 0.5, 0.5},
                            {0.75, 0.25, 0.25},
                            {0.25, 0.75, 0.75},
                            {0.375, 0.375, 0.625},
                            {0.875, 0.875, 0.125},
                            {0.625, 0.125, 0.875},
                            {0.125, 0.625, 0.375}};
  const Sampler s(SamplerKind::kSobol, kSeed, 8, 3);
  for (int i = 0; i < 8; ++i) {
    std::uint64_t w[3];
    s.sobol_unshifted(i, w);
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(static_cast<double>(w[j]) * 0x1p-64, ref[i][j]) << i << "," << j;
    }
  }
}

TEST(Sampler, SobolUnshiftedEqualsBoostEngineOutput) {
  for (const int dims : {1, 13, 300}) {
    SCOPED_TRACE(dims);
    const Sampler s(SamplerKind::kSobol, kSeed, 1, dims);
    boost::random::sobol engine(dims);
    std::vector<std::uint64_t> w(dims);
    const int count = dims == 300 ? 64 : 4096;
    for (int i = 1; i <= count; ++i) {  // the engine's sequential vectors
      s.sobol_unshifted(i, w.data());
      for (int j = 0; j < dims; ++j) ASSERT_EQ(w[j], engine()) << i << "," << j;
    }
    // Far indices through the engine's own skip-ahead.
    for (const std::uint64_t m :
         {std::uint64_t{1000000}, (std::uint64_t{1} << 40) + 12345,
          std::uint64_t{1} << 63, ~std::uint64_t{0} - 2}) {
      engine.seed(m);
      s.sobol_unshifted(m + 1, w.data());
      for (int j = 0; j < dims; ++j) ASSERT_EQ(w[j], engine()) << m << "," << j;
    }
  }
}

TEST(Sampler, SobolShiftIsDigitalAndKeepsPointsInsideAndBalanced) {
  const int dims = 20;
  const std::uint64_t n = 1024;
  for (const std::uint64_t seed : {std::uint64_t{1}, kSeed, ~std::uint64_t{0}}) {
    SCOPED_TRACE(seed);
    const Sampler s(SamplerKind::kSobol, seed, n, dims);
    const std::vector<double> v = all_points(s);
    expect_open_unit(v);
    // The first point is not the degenerate origin.
    int tiny = 0;
    for (int j = 0; j < dims; ++j) tiny += v[j] < 1e-3;
    EXPECT_LT(tiny, 3);
    std::vector<std::uint64_t> w(dims);
    for (int j = 0; j < dims; ++j) {
      double sum = 0;
      std::vector<int> hits(n, 0);
      const auto k0 = static_cast<std::uint64_t>(v[j] * n);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double x = v[i * dims + j];
        sum += x;
        const auto k = static_cast<std::uint64_t>(x * n);
        ++hits[k];
        // Digital shift: the top 10 bits of point i are those of the unshifted point
        // XORed with a constant (the first point's, as the unshifted origin is 0).
        s.sobol_unshifted(i, w.data());
        ASSERT_EQ(k ^ k0, w[j] >> 54) << i << "," << j;
      }
      EXPECT_NEAR(sum / n, 0.5, 1e-3) << j;
      // The first 2^10 points of each coordinate are one per interval of 2^-10.
      for (std::uint64_t k = 0; k < n; ++k) ASSERT_EQ(hits[k], 1) << k << "," << j;
    }
  }
  const Sampler a(SamplerKind::kSobol, 1, n, dims), b(SamplerKind::kSobol, 2, n, dims);
  EXPECT_NE(a.point(5), b.point(5));
}

TEST(Sampler, SobolRejectsTooManyDimensions) {
  EXPECT_EQ(sobol_max_dims(), 3667);
  EXPECT_NO_THROW(Sampler(SamplerKind::kSobol, kSeed, 4, sobol_max_dims()));
  const int too_many = sobol_max_dims() + 1;
  try {
    Sampler s(SamplerKind::kSobol, kSeed, 4, too_many);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("study.sampler"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(too_many)), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(Sampler(SamplerKind::kRandom, kSeed, 4, too_many));
  EXPECT_NO_THROW(Sampler(SamplerKind::kLhs, kSeed, 4, too_many));
}

TEST(Sampler, ZeroDimensionsAndIndexRange) {
  for (const auto k : {SamplerKind::kRandom, SamplerKind::kLhs, SamplerKind::kSobol}) {
    SCOPED_TRACE(sampler_name(k));
    const Sampler s(k, kSeed, 5, 0);
    double sentinel = 42;
    s.point(4, &sentinel);
    EXPECT_EQ(sentinel, 42);
    EXPECT_TRUE(s.point(0).empty());
    const Sampler t(k, kSeed, 5, 2);
    EXPECT_THROW(t.point(5), std::out_of_range);
    const Sampler empty(k, kSeed, 0, 2);
    EXPECT_THROW(empty.point(0), std::out_of_range);
    EXPECT_THROW(Sampler(k, kSeed, 5, -1), std::invalid_argument);
  }
  const Sampler r(SamplerKind::kRandom, kSeed, 5, 2);
  EXPECT_THROW(r.sobol_unshifted(0, nullptr), std::logic_error);
}

TEST(Sampler, PointsDoNotDependOnCallOrderOrThread) {
  for (const auto k : {SamplerKind::kRandom, SamplerKind::kLhs, SamplerKind::kSobol}) {
    SCOPED_TRACE(sampler_name(k));
    const std::uint64_t n = 500;
    const int dims = 7;
    const Sampler s(k, kSeed, n, dims);
    const std::vector<double> forward = all_points(s);
    std::vector<double> reversed(forward.size());
    for (std::uint64_t i = n; i-- > 0;) s.point(i, reversed.data() + i * dims);
    EXPECT_EQ(reversed, forward);
    // Interleaved by four threads on the same instance.
    std::vector<double> threaded(forward.size());
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t) {
      pool.emplace_back([&, t] {
        for (std::uint64_t i = t; i < n; i += 4) s.point(i, threaded.data() + i * dims);
      });
    }
    for (auto& th : pool) th.join();
    EXPECT_EQ(threaded, forward);
    // A fresh instance asked for one sample only.
    const Sampler fresh(k, kSeed, n, dims);
    EXPECT_EQ(fresh.point(321), std::vector<double>(forward.begin() + 321 * dims,
                                                    forward.begin() + 322 * dims));
  }
}

}  // namespace
}  // namespace quadmc
