// The vector-math paths (math/simd.hpp): on every path the CPU supports, W lanes give
// each value the bits of one lane (whatever its neighbours hold), the functions are
// accurate against glibc, the FMA paths agree with each other, and atan2 has std::atan2's
// quadrants.
#include "quadmc/math/simd.hpp"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "quadmc/math/scalar.hpp"

namespace quadmc::simd {
namespace {

using Fn = Function;
const Fn kAll[] = {Fn::kSin,  Fn::kCos,  Fn::kTanh, Fn::kExp, Fn::kExpm1,
                   Fn::kAtan2, Fn::kAcos, Fn::kAsin, Fn::kLog};

std::vector<Path> supported_paths() {
  std::vector<Path> ps;
  for (Path p : {Path::kBaseline, Path::kAvx2, Path::kAvx512})
    if (supported(p)) ps.push_back(p);
  return ps;
}

double one_lane(const MathTable& t, Fn f, double x, double x2) {
  switch (f) {
    case Fn::kSin:
      return t.sin(x);
    case Fn::kCos:
      return t.cos(x);
    case Fn::kTanh:
      return t.tanh(x);
    case Fn::kExp:
      return t.exp(x);
    case Fn::kExpm1:
      return t.expm1(x);
    case Fn::kAcos:
      return t.acos(x);
    case Fn::kAsin:
      return t.asin(x);
    case Fn::kLog:
      return t.log(x);
    case Fn::kAtan2:
    default:
      return t.atan2(x, x2);
  }
}

// Realistic arguments mixed with extreme neighbours (huge, NaN, inf, signed zeros,
// subnormals): a lane's result must not depend on the other lanes.
std::vector<double> arguments(Fn f, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double range = f == Fn::kSin || f == Fn::kCos     ? 60.0
                       : f == Fn::kTanh                   ? 25.0
                       : f == Fn::kAcos || f == Fn::kAsin ? 1.0
                                                          : 8.0;
  std::uniform_real_distribution<double> u(-range, range);
  const double special[] = {0.0,    -0.0,      1e-310,   -1e-310,  1e-17,     5e4,
                            -1e8,   1e15,      NAN,      INFINITY, -INFINITY, 700.0,
                            -745.0, 3.9e4,     39001.0,  1.0,      -1.0,      0.5,
                            -0.5,   0.4999999, 0.9999999};
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = rng() % 16 == 0 ? special[rng() % std::size(special)]
           : f == Fn::kLog ? std::fabs(u(rng))  // its domain (the specials: the rest)
                           : u(rng);
  return x;
}

// quadmc's own CPU check (src/simd/simd.cpp, CPUID and XGETBV) gives Highway's answer for
// the targets of its paths on this machine, and the baseline always runs.
TEST(SimdPaths, CpuCheckAgreesWithHighway) {
  // The CPU check against Highway's; a path is supported where it is also built (the
  // sanitizer and fuzzing builds have the baseline only).
  const std::int64_t t = hwy::SupportedTargets();
  EXPECT_EQ(cpu_supports(Path::kAvx2), (t & HWY_AVX2) != 0);
  EXPECT_EQ(cpu_supports(Path::kAvx512), (t & HWY_AVX3) != 0);
  EXPECT_TRUE(supported(Path::kBaseline));
  for (Path p : {Path::kBaseline, Path::kAvx2, Path::kAvx512})
    EXPECT_EQ(supported(p), built(p) && cpu_supports(p)) << path_name(p);
  if (cpu_supports(Path::kAvx512)) EXPECT_TRUE(cpu_supports(Path::kAvx2));
}

TEST(SimdPaths, BatchedLanesEqualOneLaneBitForBit) {
  for (Path p : supported_paths()) {
    const MathTable& t = math_table(p);
    for (Fn f : kAll) {
      const std::size_t n = 200003;  // not a multiple of the lane count: the tail too
      const std::vector<double> x = arguments(f, n, 7 + static_cast<int>(f));
      const std::vector<double> x2 = arguments(f, n, 99 + static_cast<int>(f));
      std::vector<double> out(n);
      apply_lanes(p, f, x.data(), x2.data(), out.data(), n);
      std::size_t bad = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ref = one_lane(t, f, x[i], x2[i]);
        if (std::bit_cast<std::uint64_t>(ref) != std::bit_cast<std::uint64_t>(out[i]) &&
            !(std::isnan(ref) && std::isnan(out[i])))
          ++bad;
      }
      EXPECT_EQ(bad, 0u) << path_name(p) << " function " << static_cast<int>(f);
    }
  }
}

// Distance in units in the last place between two finite doubles.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double scale = std::max(std::fabs(b), std::numeric_limits<double>::min());
  return std::fabs(a - b) / (std::nextafter(scale, INFINITY) - scale);
}

TEST(SimdPaths, AccurateAgainstGlibc) {
  std::mt19937_64 rng(3);
  for (Path p : supported_paths()) {
    const MathTable& t = math_table(p);
    double worst[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 100000; ++i) {
      const double a = std::uniform_real_distribution<double>(-50.0, 50.0)(rng);
      const double e = std::uniform_real_distribution<double>(-30.0, 5.0)(rng);
      const double y = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
      worst[0] = std::max(worst[0], ulps(t.sin(a), std::sin(a)));
      worst[1] = std::max(worst[1], ulps(t.cos(a), std::cos(a)));
      worst[2] = std::max(worst[2], ulps(t.tanh(a / 5), std::tanh(a / 5)));
      worst[3] = std::max(worst[3], ulps(t.exp(e), std::exp(e)));
      worst[4] = std::max(worst[4], ulps(t.expm1(e / 10), std::expm1(e / 10)));
      worst[5] = std::max(worst[5], ulps(t.atan2(y, a / 25), std::atan2(y, a / 25)));
      const double c = a / 50;  // [-1, 1]
      worst[6] = std::max(worst[6], ulps(t.acos(c), std::acos(c)));
      worst[7] = std::max(worst[7], ulps(t.asin(c), std::asin(c)));
      // The sensor noise's arguments: uniform deviates in (0, 1), down to 2^-53.
      const double u = std::ldexp(0.5 + 0.5 * (c * c), -static_cast<int>(rng() % 54));
      worst[8] = std::max(worst[8], ulps(t.log(u), std::log(u)));
    }
    // Highway's stated bounds (3, 3, 4, 1, 4 ULP; atan 3 ULP plus the rounding of y/x and
    // the added pi), plus glibc's own error (< 1 ULP).
    EXPECT_LE(worst[0], 4.0) << path_name(p);
    EXPECT_LE(worst[1], 4.0) << path_name(p);
    EXPECT_LE(worst[2], 5.0) << path_name(p);
    EXPECT_LE(worst[3], 2.0) << path_name(p);
    EXPECT_LE(worst[4], 5.0) << path_name(p);
    EXPECT_LE(worst[5], 6.0) << path_name(p);
    EXPECT_LE(worst[6], 3.0) << path_name(p);  // Highway: 2 ULP
    EXPECT_LE(worst[7], 3.0) << path_name(p);
    EXPECT_LE(worst[8], 2.0) << path_name(p);  // Highway: 1 ULP
  }
}

TEST(SimdPaths, TanhIsExactlyPlusMinusOneWhereEveryLaneSaturates) {
  // Every lane beyond 18.71 (the early return without expm1), and one lane below it.
  const std::vector<double> big = {19.0,      -19.0, 25.0,  -1e300, INFINITY,
                                   -INFINITY, 18.8,  -40.0, 30.0};
  for (Path p : supported_paths()) {
    const MathTable& t = math_table(p);
    std::vector<double> out(big.size());
    apply_lanes(p, Fn::kTanh, big.data(), big.data(), out.data(), big.size());
    for (std::size_t i = 0; i < big.size(); ++i) {
      EXPECT_EQ(out[i], std::copysign(1.0, big[i])) << path_name(p) << " " << big[i];
      EXPECT_EQ(t.tanh(big[i]), out[i]) << path_name(p) << " " << big[i];
      EXPECT_LE(ulps(out[i], std::tanh(big[i])), 1.0) << path_name(p) << " " << big[i];
    }
    std::vector<double> mixed = {20.0, 0.5, -30.0, -0.25, 19.5, 2.0, -22.0, 0.125};
    apply_lanes(p, Fn::kTanh, mixed.data(), mixed.data(), out.data(), mixed.size());
    for (std::size_t i = 0; i < mixed.size(); ++i)
      EXPECT_LE(ulps(out[i], std::tanh(mixed[i])), 5.0)
          << path_name(p) << " " << mixed[i];
  }
}

TEST(SimdPaths, AcosAndAsinAtTheEndsAndWhereTheirFormulaSwitches) {
  // The PX4 stages clamp to [-1, 1], so the ends are frequent arguments; Highway switches
  // formula at |x| = 0.5.
  for (Path p : supported_paths()) {
    const MathTable& t = math_table(p);
    EXPECT_EQ(t.acos(1.0), 0.0) << path_name(p);
    for (double x : {1.0, -1.0, 0.5, -0.5, 0.5000001, 0.4999999, -0.9999999, 0.0, -0.0}) {
      EXPECT_LE(ulps(t.acos(x), std::acos(x)), 3.0) << path_name(p) << " acos " << x;
      EXPECT_LE(ulps(t.asin(x), std::asin(x)), 3.0) << path_name(p) << " asin " << x;
    }
    EXPECT_NEAR(t.asin(1.0), std::numbers::pi / 2, 4.5e-16) << path_name(p);
    EXPECT_NEAR(t.acos(-1.0), std::numbers::pi, 9e-16) << path_name(p);
  }
}

TEST(SimdPaths, LargeTrigArgumentsAreReducedFirst) {
  // Beyond Highway's valid |x| <= 39000 the argument is reduced by fmod(x, 2 pi): the
  // only error left is that of 2 pi's rounding, |x| / (2 pi) * 2.4e-16.
  for (Path p : supported_paths()) {
    const MathTable& t = math_table(p);
    for (double x : {39000.5, -52000.25, 1.0e6 + 0.1, 3.0e7}) {
      const double tol = std::fabs(x) / 6.28 * 2.5e-16 + 1e-15;
      EXPECT_NEAR(t.sin(x), std::sin(x), tol) << path_name(p) << " " << x;
      EXPECT_NEAR(t.cos(x), std::cos(x), tol) << path_name(p) << " " << x;
    }
  }
}

TEST(SimdPaths, Atan2HasTheQuadrantsOfStd) {
  const double v[] = {0.0, -0.0, 1.0, -1.0, 1e-300, -2.5, 1e300};
  for (Path p : supported_paths()) {
    const MathTable& t = math_table(p);
    for (double y : v)
      for (double x : v) {
        const double r = t.atan2(y, x), s = std::atan2(y, x);
        EXPECT_NEAR(r, s, 4e-16 * std::fabs(s) + 1e-300) << y << " " << x;
        EXPECT_EQ(std::signbit(r), std::signbit(s)) << y << " " << x;
      }
  }
}

TEST(SimdPaths, FmaPathsAgreeBitForBit) {
  // AVX2 and AVX-512 both fuse the multiply-adds inside the math: the same bits (checked
  // where the CPU has both).
  if (!supported(Path::kAvx512) || !supported(Path::kAvx2)) GTEST_SKIP() << "no AVX-512";
  const MathTable& a = math_table(Path::kAvx2);
  const MathTable& b = math_table(Path::kAvx512);
  for (Fn f : kAll) {
    const std::vector<double> x = arguments(f, 50000, 5), x2 = arguments(f, 50000, 6);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ra = one_lane(a, f, x[i], x2[i]), rb = one_lane(b, f, x[i], x2[i]);
      if (!(std::isnan(ra) && std::isnan(rb))) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(ra), std::bit_cast<std::uint64_t>(rb));
      }
    }
  }
}

TEST(SimdPaths, TheScalarFunctionsUseTheActivePath) {
  const MathTable& t = math_table(path());
  EXPECT_EQ(qm::sin(0.7), t.sin(0.7));
  EXPECT_EQ(qm::tanh(-0.3), t.tanh(-0.3));
  EXPECT_EQ(qm::atan2(0.2, -0.9), t.atan2(0.2, -0.9));
  EXPECT_EQ(qm::acos(0.3), t.acos(0.3));
  EXPECT_EQ(qm::asin(-0.6), t.asin(-0.6));
  EXPECT_EQ(qm::log(0.37), t.log(0.37));
  EXPECT_GE(lanes(path()), 2);
  EXPECT_NE(std::string(describe()).find(path_name(path())), std::string::npos);
}

}  // namespace
}  // namespace quadmc::simd
