// The loop's normal deviates (math/lane_normal.hpp): a lane of a batch of any width has
// the bits of the one-lane (scalar engine) deviate of its own seed, whatever its
// neighbours' seeds; the deviates are counter_normal's (glibc) to a few ULP; and they are
// standard normal (mean, variance, and the tail mass beyond 3 sigma).

#include "quadmc/math/lane_normal.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "quadmc/math/batch.hpp"

namespace quadmc::qm {
namespace {

template <int W>
void expect_lanes_are_the_scalar_deviates() {
  std::array<std::uint64_t, W> seed;
  for (int l = 0; l < W; ++l) seed[l] = splitmix_mix(1000 + 7 * l);
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const Batch<W> z = lane_normal<Batch<W>>(seed.data(), i);
    for (int l = 0; l < W; ++l)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(z[l]),
                std::bit_cast<std::uint64_t>(lane_normal<double>(&seed[l], i)))
          << "width " << W << " lane " << l << " deviate " << i;
  }
}

TEST(LaneNormal, EveryLaneOfEveryWidthIsTheScalarDeviate) {
  expect_lanes_are_the_scalar_deviates<1>();
  expect_lanes_are_the_scalar_deviates<2>();
  expect_lanes_are_the_scalar_deviates<4>();
  expect_lanes_are_the_scalar_deviates<8>();
  expect_lanes_are_the_scalar_deviates<16>();
}

TEST(LaneNormal, IsCounterNormalToAFewUlp) {
  const std::uint64_t seed = 0x5eed;
  double worst = 0.0;
  for (std::uint64_t i = 0; i < 200000; ++i) {
    const double a = lane_normal<double>(&seed, i), b = counter_normal(seed, i);
    worst = std::max(worst, std::fabs(a - b) / std::max(std::fabs(b), 1e-3));
  }
  // log 1 ULP and cos 3 ULP of Highway against glibc's < 1 ULP each; the relative error
  // of r cos(theta) stays below ~1e-15 but where cos is near 0 (the 1e-3 floor).
  EXPECT_LT(worst, 2e-15);
  EXPECT_GT(worst, 0.0);  // not glibc's own functions (the point of the change)
}

TEST(LaneNormal, IsStandardNormal) {
  const std::uint64_t seed = 42;
  const std::uint64_t n = 400000;
  double m = 0.0, q = 0.0;
  std::uint64_t beyond3 = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const double z = lane_normal<double>(&seed, i);
    m += z;
    q += z * z;
    beyond3 += std::fabs(z) > 3.0;
  }
  m /= static_cast<double>(n);
  q /= static_cast<double>(n);
  EXPECT_LT(std::fabs(m), 4.0 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(q, 1.0, 4.0 * std::sqrt(2.0 / static_cast<double>(n)));
  // P(|Z| > 3) = 0.0026998; binomial standard error ~ 8.2e-5 at n = 4e5.
  EXPECT_NEAR(static_cast<double>(beyond3) / static_cast<double>(n), 0.0026998, 4 * 8.2e-5);
}

}  // namespace
}  // namespace quadmc::qm
