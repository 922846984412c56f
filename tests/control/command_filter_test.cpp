#include "quadmc/control/command_filter.hpp"

#include <gtest/gtest.h>

namespace quadmc {
namespace {

TEST(CommandFilter, ExactStepResponseOfCriticallyDampedFilter) {
  // x(t) = 1 - (1 + wn t) e^{-wn t} for a unit step from rest (zeta = 1).
  const CommandFilterParams p;  // wn = 20, zeta = 1
  const double dt = 1e-3;
  const CommandFilter f(p, dt);
  CommandFilter::State s;
  const Eigen::Vector2d u(1.0, -2.0);
  for (int k = 0; k < 200; ++k) f.step(s, u);
  const double t = 0.2, wn = 20.0;
  const double x = 1.0 - (1.0 + wn * t) * std::exp(-wn * t);
  const double xd = wn * wn * t * std::exp(-wn * t);
  EXPECT_NEAR(s.x.x(), x, 1e-12);
  EXPECT_NEAR(s.x.y(), -2.0 * x, 1e-12);
  EXPECT_NEAR(s.xd.x(), xd, 1e-10);
  EXPECT_NEAR(f.acceleration(s, u).x(), wn * wn * (1.0 - x) - 2.0 * wn * xd, 1e-9);
}

TEST(CommandFilter, RestsOnConstantInput) {
  const CommandFilter f(CommandFilterParams{}, 1e-3);
  CommandFilter::State s;
  s.x = Eigen::Vector2d(0.3, 0.1);
  for (int k = 0; k < 100; ++k) f.step(s, s.x);
  EXPECT_NEAR(s.x.x(), 0.3, 1e-15);
  EXPECT_NEAR(s.xd.norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace quadmc
