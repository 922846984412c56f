#include "quadmc/control/nested_saturation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>

#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "sim/rk4.hpp"

namespace quadmc {
namespace {

NestedSaturationParams section53_gains() {
  NestedSaturationParams p;
  const double M[3] = {0.5, 1.4, 4.0}, L[3] = {0.4, 1.2, 3.0}, k[3] = {0.05, 0.03, 0.15};
  for (auto& ax : p.axis) {
    for (int i = 0; i < 3; ++i) {
      ax.level[i] = {L[i], M[i]};
      ax.k[i] = k[i];
    }
  }
  return p;
}

TEST(Saturation, ExpFormIsLinearThenBoundedAndC1) {
  const SaturationLevel lv{1.0, 2.0};
  EXPECT_DOUBLE_EQ(saturate(0.7, lv, SaturationKind::kExp), 0.7);
  EXPECT_DOUBLE_EQ(saturate(-1.0, lv, SaturationKind::kExp), -1.0);
  EXPECT_NEAR(saturate(5.0, lv, SaturationKind::kExp), 1.0 + (1.0 - std::exp(-4.0)),
              1e-15);
  EXPECT_LE(saturate(1e6, lv, SaturationKind::kExp), 2.0);
  EXPECT_DOUBLE_EQ(saturate(-5.0, lv, SaturationKind::kExp),
                   -saturate(5.0, lv, SaturationKind::kExp));
  const double h = 1e-7;  // slope 1 on both sides of L (C^1)
  EXPECT_NEAR((saturate(1.0 + h, lv, SaturationKind::kExp) - 1.0) / h, 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(saturate(3.0, lv, SaturationKind::kHard), 2.0);
  EXPECT_DOUBLE_EQ(saturate(-1.5, lv, SaturationKind::kHard), -1.5);
}

TEST(NestedSaturation, TeelLinearRegionReproducesTripleRootClosedForm) {
  // In the linear region the chain y' = A y + B nu closes to (s+1)^3:
  // y1 = a e^-t, y2 = (b - a t) e^-t, y3 = (c - (a+b) t + a t^2/2) e^-t.
  const NestedSaturationParams p = section53_gains();
  using V3 = Eigen::Vector3d;
  const auto f = [&](double, const V3& x) {
    const double nu =
        nested_saturation_x<translational::Teel>(x[0], x[1], x[2], p.axis[0], p).nu;
    return V3(x[1], x[2], nu);
  };
  const double a = 0.1, b = 0.08, c = -0.05;  // y(0), well inside every linear region
  const double x3 = c, x2 = b - c, x1 = a - 2 * x2 - x3;
  V3 x(x1, x2, x3);
  const double h = 1e-3;
  for (int k = 0; k < 8000; ++k) x = rk4_step(f, k * h, x, h);
  const double t = 8.0, e = std::exp(-t);
  const double y1 = a * e, y2 = (b - a * t) * e,
               y3 = (c - (a + b) * t + 0.5 * a * t * t) * e;
  EXPECT_NEAR(x[2], y3, 1e-11);
  EXPECT_NEAR(x[1], y2 - y3, 1e-11);
  EXPECT_NEAR(x[0], y1 - 2 * (y2 - y3) - y3, 1e-11);
}

TEST(NestedSaturation, TeelIsRobustLawWithZeroSlidingGains) {
  NestedSaturationParams p = section53_gains();
  for (auto& ax : p.axis) ax.k = {0.0, 0.0, 0.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int i = 0; i < 100; ++i) {
    const double y1 = u(rng), y2 = u(rng), y3 = u(rng);
    EXPECT_DOUBLE_EQ(
        nested_saturation<translational::Teel>(y1, y2, y3, p.axis[0], p).nu,
        nested_saturation<translational::RobustTeel>(y1, y2, y3, p.axis[0], p).nu);
  }
}

TEST(NestedSaturation, ValidateRefusesInvertedPairAndNegativeGain) {
  NestedSaturationParams p;
  EXPECT_NO_THROW(p.validate());
  p.axis[1].level[2] = {5.0, 3.0};  // L > M
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = NestedSaturationParams{};
  p.axis[0].k[1] = -0.1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc
