// The sliding-mode laws of the dissertation's second-order example (ch. 7, smc2 plant)
// and the two adaptation laws they share with the attitude laws: the sign and size of
// each adaptive step, the boundary-layer band of s, the closed-form response of sbs1,
// and the identity of (7.35) with plain SMC (7.12).

#include "quadmc/control/smc2/smc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "quadmc/control/adaptive_gain.hpp"
#include "quadmc/control/smc2/asmc1.hpp"
#include "quadmc/control/smc2/asmc2.hpp"
#include "quadmc/control/smc2/sbs1.hpp"
#include "quadmc/control/smc2/sbs2.hpp"
#include "quadmc/sim/simulate.hpp"

namespace quadmc {
namespace {

TEST(AdaptiveGain, HuangStepIsGammaAbsSDtAndNeverDecreases) {
  for (double s : {-0.7, -1e-3, 0.0, 0.2, 3.0}) {
    double K = 2.0;
    huang_update(K, s, 5.0, 1e-3);
    EXPECT_DOUBLE_EQ(K, 2.0 + 5.0 * 1e-3 * std::fabs(s)) << s;
    EXPECT_GE(K, 2.0);
  }
}

TEST(AdaptiveGain, PlestanGrowsOutsideShrinksInsideAndStaysAboveMu) {
  const double gamma = 5.0, eps = 0.1, mu = 0.01, dt = 1e-3;
  double K = 2.0;
  plestan_update(K, 0.5, gamma, eps, mu, dt);  // |s| > eps: K grows by gamma |s| dt
  EXPECT_DOUBLE_EQ(K, 2.0 + gamma * 0.5 * dt);
  K = 2.0;
  plestan_update(K, -0.5, gamma, eps, mu, dt);  // the sign of s does not matter
  EXPECT_DOUBLE_EQ(K, 2.0 + gamma * 0.5 * dt);
  K = 2.0;
  plestan_update(K, 0.04, gamma, eps, mu, dt);  // |s| < eps: K shrinks by gamma |s| dt
  EXPECT_DOUBLE_EQ(K, 2.0 - gamma * 0.04 * dt);
  K = 2.0;
  plestan_update(K, eps, gamma, eps, mu, dt);  // on the boundary: K stays
  EXPECT_DOUBLE_EQ(K, 2.0);
  K = mu;  // at the floor: K' = mu
  plestan_update(K, 0.04, gamma, eps, mu, dt);
  EXPECT_DOUBLE_EQ(K, mu + mu * dt);
  K = mu + 1e-9;  // a step that would cross the floor is projected onto it
  plestan_update(K, 0.09, 1e3, eps, mu, dt);
  EXPECT_EQ(K, mu);
}

TEST(SmcLaws, CommandsAtAStateMatchTheirFormulas) {
  SmcGains g;
  g.switching = {SwitchingKind::kSign, 1.0};
  const double x1 = 0.3, x2 = -0.1, s = x2 + g.lambda * x1;  // s > 0
  ASSERT_GT(s, 0.0);
  EXPECT_DOUBLE_EQ(smc2::Smc::command(g, 0.0, x1, x2), -g.lambda * x2 - g.K);
  EXPECT_DOUBLE_EQ(smc2::Asmc1::command(g, 2.5, x1, x2), -g.lambda * x2 - 2.5);
  EXPECT_DOUBLE_EQ(smc2::Asmc2::command(g, 2.5, x1, x2), -g.lambda * x2 - 2.5);
  EXPECT_DOUBLE_EQ(smc2::Sbs1::command(g, 0.0, x1, x2),
                   -(1 + g.lambda * g.lambda2) * x1 - (g.lambda + g.lambda2) * x2 - g.K);
  EXPECT_DOUBLE_EQ(smc2::Sbs2::command(g, 0.0, x1, x2), -g.lambda * x2 - g.K);
  // The adaptive commands use K^, the fixed ones K.
  EXPECT_NE(smc2::Asmc1::command(g, 1.0, x1, x2), smc2::Asmc1::command(g, 2.0, x1, x2));
  EXPECT_EQ(smc2::Smc::command(g, 1.0, x1, x2), smc2::Smc::command(g, 2.0, x1, x2));
}

TEST(SmcLaws, SecondSlidingBacksteppingLawIsPlainSmc) {
  // (7.35) with f1 = 0: u2 = -l1 x2 - K sgn(x2 + l1 x1) = (7.12). Same command at every
  // state, and the same run bit for bit.
  SmcGains g;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 1000; ++i) {
    const double x1 = u(rng), x2 = u(rng);
    EXPECT_EQ(smc2::Sbs2::command(g, 0.0, x1, x2), smc2::Smc::command(g, 0.0, x1, x2));
  }
  Scenario sc;
  sc.plant = PlantKind::kSmc2;
  sc.sim.duration_s = 5.0;
  sc.initial.x = {1.0, 0.0, 0.0};
  sc.disturbance.force.amplitude = {1.0, 0.0, 0.0};
  Trace a, b;
  const SimulationResult ra = simulate(sc, parse_variant(sc.plant, "sbs2"), &a);
  const SimulationResult rb = simulate(sc, parse_variant(sc.plant, "smc"), &b);
  ASSERT_EQ(ra.status, Status::kOk);
  EXPECT_EQ(std::memcmp(ra.metrics.data(), rb.metrics.data(), sizeof ra.metrics), 0);
  EXPECT_EQ(a.find("x")->data, b.find("x")->data);
}

// Steady max |s| over the second half of a 20 s smc run on x'' = I sin x + sin t + u.
double steady_band(double K, double width) {
  Scenario sc;
  sc.plant = PlantKind::kSmc2;
  sc.sim.duration_s = 20.0;
  sc.sim.controller_rate_hz = 10000.0;
  sc.initial.x = {1.0, 0.0, 0.0};
  sc.disturbance.force.amplitude = {1.0, 0.0, 0.0};
  sc.smc.K = K;
  sc.smc.switching = {SwitchingKind::kTanh, width};
  Trace tr;
  const SimulationResult r = simulate(sc, parse_variant(sc.plant, "smc"), &tr);
  EXPECT_EQ(r.status, Status::kOk) << r.message;
  const auto &t = tr.find("t")->data, &s = tr.find("s")->data;
  double m = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 10.0) m = std::max(m, std::fabs(s[i]));
  return m;
}

TEST(SmcLaws, BoundaryLayerConfinesSAndScalesWithItsWidth) {
  // s' = I sin x + delta - K tanh(s/w): once x is small the disturbance sin t (bound 1)
  // holds s at w atanh(delta/K) <= w atanh(1/6.5) = 0.155 w, inside the layer.
  const double wide = steady_band(6.5, 0.1), narrow = steady_band(6.5, 0.01);
  EXPECT_LT(wide, 0.1 * std::atanh(1.0 / 6.5) * 1.05);
  EXPECT_GT(wide, 0.1 * std::atanh(1.0 / 6.5) * 0.8);  // the bound is attained
  EXPECT_NEAR(narrow / wide, 0.1, 0.02);
  // K below the disturbance bound: s leaves the layer.
  EXPECT_GT(steady_band(0.5, 0.01), 0.1);
}

TEST(SmcLaws, Sbs1WithoutSwitchingIsTheLinearClosedForm) {
  // I = 0, no disturbance, K = 0: x'' + (l1 + l2) x' + (1 + l1 l2) x = 0 with
  // l1 = 2, l2 = 0.5: x'' + 2.5 x' + 2 x = 0, underdamped (sigma = 1.25, w = sqrt(7)/4).
  Scenario sc;
  sc.plant = PlantKind::kSmc2;
  sc.sim.duration_s = 6.0;
  sc.sim.smc2_I = 0.0;
  sc.initial.x = {1.0, 0.0, 0.0};
  sc.smc.K = 0.0;
  Trace tr;
  ASSERT_EQ(simulate(sc, parse_variant(sc.plant, "sbs1"), &tr).status, Status::kOk);
  const double sigma = 1.25, w = std::sqrt(7.0) / 4.0;
  const auto &t = tr.find("t")->data, &x = tr.find("x")->data;
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double exact =
        std::exp(-sigma * t[i]) * (std::cos(w * t[i]) + sigma / w * std::sin(w * t[i]));
    worst = std::max(worst, std::fabs(x[2 * i] - exact));
  }
  // The control is held over each 1 ms period: first-order error in dt.
  EXPECT_LT(worst, 2e-3);
  EXPECT_GT(std::fabs(x[2 * (t.size() / 2)]), 1e-3);  // not trivially zero
}

TEST(SmcLaws, AdaptiveGainsInTheLoop) {
  // Law 1 only grows; law 2 ends lower than law 1 on the same run (7.3).
  Scenario sc;
  sc.plant = PlantKind::kSmc2;
  sc.sim.duration_s = 20.0;
  sc.sim.controller_rate_hz = 10000.0;
  sc.initial.x = {1.0, 0.0, 0.0};
  sc.disturbance.force.amplitude = {1.0, 0.0, 0.0};
  sc.smc.K = 0.5;
  Trace a1, a2;
  ASSERT_EQ(simulate(sc, parse_variant(sc.plant, "asmc1"), &a1).status, Status::kOk);
  ASSERT_EQ(simulate(sc, parse_variant(sc.plant, "asmc2"), &a2).status, Status::kOk);
  const auto &g1 = a1.find("gain")->data, &g2 = a2.find("gain")->data;
  for (std::size_t k = 1; k < g1.size(); ++k) ASSERT_GE(g1[k], g1[k - 1]) << k;
  EXPECT_GT(g1.back(), sc.smc.K);
  EXPECT_LT(g2.back(), g1.back());
  for (double g : g2) EXPECT_GE(g, sc.smc.mu);
}

}  // namespace
}  // namespace quadmc
