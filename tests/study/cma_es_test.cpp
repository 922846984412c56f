// CMA-ES over the unit box (cma_es.hpp): convergence on known optima inside the box, on a
// corner and on Rosenbrock's valley, the stop rules (target, budget), and a history that
// is a pure function of the seed.

#include "quadmc/study/cma_es.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace quadmc {
namespace {

template <class F>
CmaResult run(int d, CmaParams p, F f) {
  return cma_maximize(d, p, [&](const double* u, std::size_t n, double* out) {
    for (std::size_t k = 0; k < n; ++k) out[k] = f(u + k * d);
  });
}

TEST(CmaEs, FindsAnInteriorOptimumToHighAccuracy) {
  const double opt[5] = {0.2, 0.7, 0.4, 0.9, 0.1};
  CmaParams p;
  p.budget = 4000;
  const CmaResult r = run(5, p, [&](const double* u) {
    double s = 0.0;
    for (int i = 0; i < 5; ++i) s += (u[i] - opt[i]) * (u[i] - opt[i]);
    return -s;
  });
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.best_point[i], opt[i], 1e-6) << i;
  EXPECT_GT(r.best_value, -1e-11);
}

TEST(CmaEs, ReachesACornerOfTheBox) {
  CmaParams p;
  p.budget = 2000;
  const CmaResult r = run(4, p, [](const double* u) { return u[0] + u[1] + u[2] + u[3]; });
  EXPECT_GT(r.best_value, 4.0 - 1e-8);
}

TEST(CmaEs, FollowsRosenbrocksValleyToItsMinimum) {
  CmaParams p;
  p.budget = 6000;
  const CmaResult r = run(2, p, [](const double* u) {
    const double x = 4.0 * u[0] - 2.0, y = 4.0 * u[1] - 2.0;  // [-2, 2]^2, minimum (1, 1)
    return -((1.0 - x) * (1.0 - x) + 100.0 * (y - x * x) * (y - x * x));
  });
  EXPECT_NEAR(r.best_point[0], 0.75, 1e-5);
  EXPECT_NEAR(r.best_point[1], 0.75, 1e-5);
}

TEST(CmaEs, StopsAtTheTargetAndCutsTheLastGenerationToTheBudget) {
  CmaParams p;
  p.target = 0.9;
  p.budget = 1000;
  const CmaResult t = run(3, p, [](const double* u) { return u[0]; });
  EXPECT_TRUE(t.reached_target);
  EXPECT_EQ(t.stop, "target");
  EXPECT_GE(t.best_value, 0.9);
  EXPECT_LT(t.evaluations, 1000u);
  EXPECT_EQ(t.values[t.best_evaluation - 1], t.best_value);
  p = CmaParams{};
  p.population = 6;
  p.budget = 10;
  const CmaResult b = run(3, p, [](const double* u) { return u[0]; });
  EXPECT_EQ(b.evaluations, 10u);  // one generation of 6, then the 4 left
  EXPECT_EQ(b.generations, 2);
  EXPECT_EQ(b.stop, "budget");
  ASSERT_EQ(b.best_so_far.size(), 10u);
  for (std::size_t k = 1; k < 10; ++k) EXPECT_GE(b.best_so_far[k], b.best_so_far[k - 1]);
  EXPECT_EQ(b.points.size(), 30u);
}

TEST(CmaEs, TheHistoryIsAPureFunctionOfTheSeedAndNanIsTheWorst) {
  CmaParams p;
  p.budget = 120;
  auto f = [](const double* u) { return u[0] > 0.8 ? NAN : std::sin(7.0 * u[0]) * u[1]; };
  const CmaResult a = run(2, p, f), b = run(2, p, f);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.points, b.points);
  for (double v : a.values) EXPECT_FALSE(std::isnan(v));
  p.seed = 2;
  EXPECT_NE(run(2, p, f).points, a.points);
  EXPECT_LE(a.best_point[0], 0.8);
}

TEST(CmaEs, RefusesBadParameters) {
  CmaParams p;
  p.population = 1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = CmaParams{};
  p.sigma0 = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = CmaParams{};
  p.budget = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(run(0, CmaParams{}, [](const double*) { return 0.0; }), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc
