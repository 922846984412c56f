// Subset simulation against exact probabilities (issue 39): linear limit states in 2 and
// 10 dimensions, P = Phi(-beta) for beta = 3.5 (2.33e-4) and 4.5 (3.40e-6); a series
// system (max of two components); the outside of a hypersphere in 10 dimensions (a
// chi-square tail). Over 50 seeds the exact value lies inside the estimate's own 95 %
// interval in at least 90 % of them, the estimates' spread lies between Au & Beck's two
// bounds of the coefficient of variation, and 3.4e-6 costs fewer than 20 000 evaluations.

#include "quadmc/study/subset_simulation.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <vector>

namespace quadmc {
namespace {

using Severity = std::function<double(const double*)>;

SubsetResult estimate(int dim, double b, std::uint64_t seed, const Severity& s,
                      SubsetParams p = {}) {
  p.seed = seed;
  return subset_simulation(dim, b, p, [&](const double* u, std::size_t n, double* y) {
    for (std::size_t k = 0; k < n; ++k) y[k] = s(u + k * static_cast<std::size_t>(dim));
  });
}

// The linear severity a . u with |a| = 1 along the diagonal: P(a . U >= beta) = Phi(-beta).
Severity linear(int dim) {
  return [dim](const double* u) {
    double s = 0.0;
    for (int i = 0; i < dim; ++i) s += u[i];
    return s / std::sqrt(static_cast<double>(dim));
  };
}

double phi_upper(double beta) {
  return boost::math::cdf(boost::math::complement(boost::math::normal(), beta));
}

struct Coverage {
  int covered{0}, runs{0};
  double mean_cov{0.0}, mean_cov_max{0.0}, spread{0.0}, mean_p{0.0};
  std::uint64_t max_evals{0};
};

Coverage over_seeds(int dim, double b, double exact, const Severity& s, int seeds = 50) {
  Coverage c;
  std::vector<double> ps;
  for (int k = 0; k < seeds; ++k) {
    const SubsetResult r = estimate(dim, b, 1000 + k, s);
    EXPECT_TRUE(r.converged) << r.note;
    c.covered += r.ci_lo <= exact && exact <= r.ci_hi;
    c.mean_cov += r.cov / seeds;
    c.mean_cov_max += r.cov_max / seeds;
    c.max_evals = std::max(c.max_evals, r.evaluations);
    ps.push_back(r.probability);
  }
  c.runs = seeds;
  c.mean_p = std::accumulate(ps.begin(), ps.end(), 0.0) / seeds;
  double v = 0.0;
  for (double p : ps) v += (p - c.mean_p) * (p - c.mean_p);
  c.spread = std::sqrt(v / (seeds - 1)) / c.mean_p;  // the estimates' empirical CoV
  return c;
}

void expect_calibrated(const Coverage& c, double exact, const char* what) {
  EXPECT_GE(c.covered, 45) << what << ": exact value inside the 95 % interval in "
                           << c.covered << " of " << c.runs << " seeds";
  // Au & Beck's bounds hold: the estimates' spread lies between delta (levels taken
  // uncorrelated) and the fully correlated sum of the levels' delta_j.
  EXPECT_LT(c.mean_cov, c.spread) << what;
  EXPECT_GT(c.mean_cov_max, c.spread) << what;
  std::printf("%s: %d of %d covered; CoV delta %.3f, spread %.3f, bound %.3f; %llu evaluations\n",
              what, c.covered, c.runs, c.mean_cov, c.spread, c.mean_cov_max,
              static_cast<unsigned long long>(c.max_evals));
  // The mean of 50 estimates is within 3 of its own standard errors of the exact value.
  EXPECT_NEAR(c.mean_p, exact, 3.0 * c.spread * c.mean_p / std::sqrt(c.runs)) << what;
}

TEST(SubsetSimulation, LinearLimitStateInTwoAndTenDimensions) {
  for (int dim : {2, 10}) {
    const double exact = phi_upper(3.5);
    const Coverage c = over_seeds(dim, 3.5, exact, linear(dim));
    expect_calibrated(c, exact, dim == 2 ? "linear, 2-d, beta 3.5" : "linear, 10-d, beta 3.5");
  }
}

TEST(SubsetSimulation, ThreePointFourInAMillionWithFewerThanTwentyThousandEvaluations) {
  const double exact = phi_upper(4.5);  // 3.40e-6
  const Coverage c = over_seeds(10, 4.5, exact, linear(10));
  expect_calibrated(c, exact, "linear, 10-d, beta 4.5");
  EXPECT_LE(c.max_evals, 20000u);
}

TEST(SubsetSimulation, NonLinearLimitStates) {
  // Series system: the event when either of two components exceeds beta,
  // P = 1 - Phi(beta)^2.
  const double beta = 3.0, series = 1.0 - std::pow(1.0 - phi_upper(beta), 2.0);
  const Coverage a = over_seeds(2, beta, series, [](const double* u) {
    return std::max(u[0], u[1]);
  });
  expect_calibrated(a, series, "series system, 2-d");
  // Outside the sphere of radius sqrt(c) in 10 dimensions: P = P(chi2_10 >= c).
  const double c2 = 40.0;
  const double sphere =
      boost::math::cdf(boost::math::complement(boost::math::chi_squared(10), c2));
  const Coverage s = over_seeds(10, c2, sphere, [](const double* u) {
    double r = 0.0;
    for (int i = 0; i < 10; ++i) r += u[i] * u[i];
    return r;
  });
  expect_calibrated(s, sphere, "hypersphere, 10-d");
}

// A severity with an atom at its lowest value holding more than 1 - p0 of the mass (a
// metric exactly 0 in most runs, or runs that never reach the event's side, NaN): the
// quantile falls inside the tie, so the first level is the smallest value above it.
// s = max(0, u0 - 1.5) is 0 with probability Phi(1.5) = 0.933; P(s >= 2) = Phi(-3.5).
// Before, such a tie ended the estimate with P = 0 and a tight interval.
TEST(SubsetSimulation, ASeverityWithAnAtomAtItsLowestValueIsEstimatedNotZeroed) {
  const double exact = phi_upper(3.5);
  for (const bool nan_atom : {false, true}) {
    const Coverage c = over_seeds(3, 2.0, exact, [nan_atom](const double* u) {
      return u[0] > 1.5 ? u[0] - 1.5 : (nan_atom ? NAN : 0.0);
    });
    expect_calibrated(c, exact, nan_atom ? "atom at NaN, 3-d" : "atom at 0, 3-d");
  }
}

TEST(SubsetSimulation, TheResultIsAPureFunctionOfTheSeedNotOfTheBatching) {
  const Severity s = linear(4);
  const SubsetResult a = estimate(4, 3.0, 7, s), b = estimate(4, 3.0, 7, s),
                     c = estimate(4, 3.0, 8, s);
  EXPECT_EQ(a.probability, b.probability);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_NE(a.probability, c.probability);
  // Evaluating each batch in reverse order (as threads might) changes nothing.
  SubsetParams p;
  p.seed = 7;
  const SubsetResult r = subset_simulation(4, 3.0, p, [&](const double* u, std::size_t n,
                                                          double* y) {
    for (std::size_t k = n; k-- > 0;) y[k] = s(u + 4 * k);
  });
  EXPECT_EQ(r.probability, a.probability);
  ASSERT_EQ(r.levels.size(), a.levels.size());
  for (std::size_t j = 0; j < r.levels.size(); ++j)
    EXPECT_EQ(r.levels[j].threshold, a.levels[j].threshold);
}

TEST(SubsetSimulation, LevelsRiseToTheThresholdAndCountTheirEvaluations) {
  const SubsetResult r = estimate(10, 4.5, 3, linear(10));
  ASSERT_TRUE(r.converged);
  ASSERT_GE(r.levels.size(), 5u);
  std::uint64_t evals = 0;
  for (std::size_t j = 0; j < r.levels.size(); ++j) {
    evals += r.levels[j].evaluations;
    if (j + 1 < r.levels.size()) {
      // p0, or a little more when a repeated value straddles the quantile
      EXPECT_GE(r.levels[j].conditional_probability, 0.1);
      EXPECT_LT(r.levels[j].conditional_probability, 0.11);
      EXPECT_LT(r.levels[j].threshold, r.levels[j + 1].threshold);
    }
    if (j > 0) {
      // N minus the seeds, which are not evaluated again
      const double seeds = r.levels[j - 1].conditional_probability * 1000;
      EXPECT_EQ(r.levels[j].evaluations, 1000u - static_cast<std::uint64_t>(std::llround(seeds)));
      EXPECT_GT(r.levels[j].acceptance, 0.05);
      EXPECT_LT(r.levels[j].acceptance, 0.95);
    }
  }
  EXPECT_EQ(r.levels.back().threshold, 4.5);
  EXPECT_EQ(evals, r.evaluations);
}

TEST(SubsetSimulation, ASeverityThatCannotSeparateIsReportedNotGuessed) {
  // A constant severity below the threshold: no intermediate level exists; the level
  // is crude Monte Carlo with no hit in N, its interval the one-sided bound of 0 in N.
  const SubsetResult r = estimate(3, 1.0, 1, [](const double*) { return 0.0; });
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.note.find("do not separate"), std::string::npos) << r.note;
  EXPECT_EQ(r.probability, 0.0);
  EXPECT_NEAR(r.ci_hi, 1.0 - std::pow(0.05, 1.0 / 1000), 1e-15);
  // And an event on the first level is crude Monte Carlo: P(U_1 >= 0) = 1/2.
  const SubsetResult h = estimate(1, 0.0, 1, [](const double* u) { return u[0]; });
  EXPECT_TRUE(h.converged);
  EXPECT_EQ(h.levels.size(), 1u);
  EXPECT_NEAR(h.probability, 0.5, 0.05);
  // crude Monte Carlo's coefficient of variation sqrt((1 - p) / (N p))
  EXPECT_NEAR(h.cov, std::sqrt((1 - h.probability) / (1000 * h.probability)), 1e-12);
  EXPECT_EQ(h.cov_max, h.cov);
}

TEST(SubsetSimulation, ChainCorrelationFactorOfAuAndBeck) {
  // Chains that never change state: rho(k) = 1 for every lag, gamma = Ns - 1 (here 9).
  std::vector<std::vector<std::uint8_t>> stuck(10, std::vector<std::uint8_t>(10, 0));
  stuck[3].assign(10, 1);
  EXPECT_NEAR(subset_detail::chain_gamma(stuck, 0.1), 9.0, 1e-12);
  // Indicators independent along the chains (a fresh state every step, as the first
  // level's points): gamma near 0.
  std::vector<std::vector<std::uint8_t>> fresh(100, std::vector<std::uint8_t>(10, 0));
  std::uint64_t ones = 0;
  for (std::uint64_t c = 0; c < 100; ++c)
    for (std::uint64_t t2 = 0; t2 < 10; ++t2) {
      fresh[c][t2] = counter_unit(counter_word(5, c * 10 + t2)) < 0.1;
      ones += fresh[c][t2];
    }
  EXPECT_NEAR(subset_detail::chain_gamma(fresh, ones / 1000.0), 0.0, 0.3);
}

TEST(SubsetSimulation, BadParametersNameTheField) {
  SubsetParams p;
  p.level_probability = 0.7;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.samples_per_level = 1005;  // 100.5 seeds
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples_per_level = 1005"), std::string::npos);
  }
}

}  // namespace
}  // namespace quadmc
