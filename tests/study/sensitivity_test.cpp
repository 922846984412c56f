// Saltelli design + Jansen estimators (study/sensitivity.hpp) against analytic Sobol
// indices: the Ishigami function (a = 7, b = 0.1) and a linear model; the intervals of
// independently shifted replicates against their closed form, and their coverage and
// width over seeds.

#include "quadmc/study/sensitivity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "quadmc/study/study_plan.hpp"

namespace quadmc {
namespace {

struct Evaluated {
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab;
};

// f on A, B and every AB_i, with x = lo + (hi - lo) u.
Evaluated evaluate(const SaltelliDesign& d, double lo, double hi,
                   const std::function<double(const double*)>& f) {
  const std::size_t K = static_cast<std::size_t>(d.k);
  Evaluated e;
  e.fab.assign(K, {});
  std::vector<double> x(K), u(K);
  auto at = [&](const double* unit) {
    for (std::size_t i = 0; i < K; ++i) x[i] = lo + (hi - lo) * unit[i];
    return f(x.data());
  };
  for (std::uint64_t j = 0; j < d.n; ++j) {
    e.fa.push_back(at(&d.a[j * K]));
    e.fb.push_back(at(&d.b[j * K]));
    for (int i = 0; i < d.k; ++i) {
      d.ab_point(i, j, u.data());
      e.fab[static_cast<std::size_t>(i)].push_back(at(u.data()));
    }
  }
  return e;
}

double ishigami(const double* x) {
  const double a = 7.0, b = 0.1;
  return std::sin(x[0]) + a * std::sin(x[1]) * std::sin(x[1]) +
         b * std::pow(x[2], 4) * std::sin(x[0]);
}

TEST(Sensitivity, SaltelliDesignRowsAreTheSobolPointHalves) {
  const SaltelliDesign d = saltelli_design(SamplerKind::kSobol, 9, 8, 3);
  const Sampler s(SamplerKind::kSobol, 9, 8, 6);
  double ab[3];
  for (std::uint64_t j = 0; j < 8; ++j) {
    const auto u = s.point(j);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(d.a[j * 3 + i], u[i]);
      EXPECT_EQ(d.b[j * 3 + i], u[3 + i]);
    }
    d.ab_point(1, j, ab);
    EXPECT_EQ(ab[0], u[0]);
    EXPECT_EQ(ab[1], u[4]);  // column 1 from B
    EXPECT_EQ(ab[2], u[2]);
  }
  EXPECT_THROW(saltelli_design(SamplerKind::kSobol, 1, 1, 3), std::invalid_argument);
}

TEST(Sensitivity, IshigamiIndicesWithinTwoHundredthsAtTwoToTheFourteen) {
  const double pi = std::numbers::pi;
  const SaltelliDesign d = saltelli_design(SamplerKind::kSobol, 3, 1 << 14, 3);
  const Evaluated e = evaluate(d, -pi, pi, ishigami);
  const auto idx = jansen_indices(e.fa, e.fb, e.fab, 300, 11);
  const double s1[] = {0.3139, 0.4424, 0.0}, st[] = {0.5576, 0.4424, 0.2437};
  ASSERT_EQ(idx.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(idx[i].s1, s1[i], 0.02) << "S1 of x" << i + 1;
    EXPECT_NEAR(idx[i].st, st[i], 0.02) << "ST of x" << i + 1;
    // The bootstrap intervals (this seed) cover the analytic values.
    EXPECT_LE(idx[i].s1_ci.lo, s1[i]) << i;
    EXPECT_GE(idx[i].s1_ci.hi, s1[i]) << i;
    EXPECT_LE(idx[i].st_ci.lo, st[i]) << i;
    EXPECT_GE(idx[i].st_ci.hi, st[i]) << i;
    EXPECT_LT(idx[i].st_ci.hi - idx[i].st_ci.lo, 0.1) << i;
  }
}

TEST(Sensitivity, LinearModelIndicesAreTheVarianceShares) {
  // f = x1 + 2 x2 + 3 x3, x ~ U(0, 1): V_i = c_i^2 / 12, no interactions, so
  // S1_i = ST_i = c_i^2 / 14.
  const SaltelliDesign d = saltelli_design(SamplerKind::kSobol, 5, 1 << 12, 3);
  const Evaluated e =
      evaluate(d, 0.0, 1.0, [](const double* x) { return x[0] + 2 * x[1] + 3 * x[2]; });
  const auto idx = jansen_indices(e.fa, e.fb, e.fab, 300, 2);
  for (int i = 0; i < 3; ++i) {
    const double truth = double((i + 1) * (i + 1)) / 14.0;
    EXPECT_NEAR(idx[i].s1, truth, 0.01) << i;
    EXPECT_NEAR(idx[i].st, truth, 0.01) << i;
    EXPECT_LE(idx[i].s1_ci.lo, truth) << i;
    EXPECT_GE(idx[i].s1_ci.hi, truth) << i;
    EXPECT_LE(idx[i].st_ci.lo, truth) << i;
    EXPECT_GE(idx[i].st_ci.hi, truth) << i;
  }
  // A parameter the model ignores gets ST = 0 exactly (f_A = f_ABi on every row).
  const Evaluated z = evaluate(d, 0.0, 1.0, [](const double* x) { return x[0] + x[1]; });
  EXPECT_EQ(jansen_indices(z.fa, z.fb, z.fab, 0)[2].st, 0.0);
}

TEST(Sensitivity, RowsWithANaNAreDroppedAndBadLengthsRefused) {
  const SaltelliDesign d = saltelli_design(SamplerKind::kSobol, 5, 256, 2);
  Evaluated e = evaluate(d, 0.0, 1.0, [](const double* x) { return x[0] * x[1] + x[0]; });
  Evaluated cut = e;
  for (auto* v : {&cut.fa, &cut.fb, &cut.fab[0], &cut.fab[1]}) v->erase(v->begin() + 7);
  e.fab[1][7] = NAN;  // a failed simulation on AB_2, row 7
  const auto a = jansen_indices(e.fa, e.fb, e.fab, 50, 4);
  const auto b = jansen_indices(cut.fa, cut.fb, cut.fab, 0);
  EXPECT_EQ(a[0].s1, b[0].s1);
  EXPECT_EQ(a[1].st, b[1].st);
  e.fb.pop_back();
  EXPECT_THROW(jansen_indices(e.fa, e.fb, e.fab), std::invalid_argument);
  const auto none = jansen_indices({1.0}, {2.0}, {{1.5}}, 0);
  EXPECT_TRUE(std::isnan(none[0].s1));
}

// The replicate interval is centre +- t(R-1, 0.975) sd / sqrt(R): the t quantiles are
// the printed table values (Student 1908; e.g. Abramowitz & Stegun table 26.10), not
// Boost's, so the test checks the arithmetic and the quantile both.
TEST(SensitivityReplicates, IntervalIsTheStudentTIntervalAroundTheCentre) {
  // R = 4: mean 0.25, sd = sqrt(0.05 / 3), t(3, 0.975) = 3.182446.
  const Interval a = replicate_interval(0.3, {0.1, 0.2, 0.3, 0.4});
  const double half4 = 3.182446 * std::sqrt(0.05 / 3.0) / 2.0;
  EXPECT_NEAR(a.lo, 0.3 - half4, 1e-6);
  EXPECT_NEAR(a.hi, 0.3 + half4, 1e-6);
  // R = 10: estimates 1..10 / 100, sd = sqrt(82.5 / 9) / 100, t(9, 0.975) = 2.262157.
  std::vector<double> ten;
  for (int r = 1; r <= 10; ++r) ten.push_back(r / 100.0);
  const Interval b = replicate_interval(0.05, ten);
  const double half10 = 2.262157 * std::sqrt(82.5 / 9.0) / 100.0 / std::sqrt(10.0);
  EXPECT_NEAR(b.lo, 0.05 - half10, 1e-7);
  EXPECT_NEAR(b.hi, 0.05 + half10, 1e-7);
  // Identical estimates: the point exactly (ST = 0 of a parameter that cannot act).
  const Interval z = replicate_interval(0.0, {0.0, 0.0, 0.0});
  EXPECT_EQ(z.lo, 0.0);
  EXPECT_EQ(z.hi, 0.0);
  // Undefined: one replicate, a replicate without the index, no centre.
  EXPECT_TRUE(std::isnan(replicate_interval(0.1, {0.1}).lo));
  EXPECT_TRUE(std::isnan(replicate_interval(0.1, {0.1, NAN, 0.2}).hi));
  EXPECT_TRUE(std::isnan(replicate_interval(NAN, {0.1, 0.2}).lo));
}

// R replicates of the design: replicate r has its own digital shift
// (saltelli_replicate_seed), and its rows follow those of replicate r - 1.
Evaluated replicated(std::uint64_t seed, std::uint64_t n, int k, std::uint64_t reps,
                     double lo, double hi,
                     const std::function<double(const double*)>& f) {
  Evaluated all;
  all.fab.assign(static_cast<std::size_t>(k), {});
  for (std::uint64_t r = 0; r < reps; ++r) {
    const SaltelliDesign d =
        saltelli_design(SamplerKind::kSobol, saltelli_replicate_seed(seed, r), n, k);
    const Evaluated e = evaluate(d, lo, hi, f);
    all.fa.insert(all.fa.end(), e.fa.begin(), e.fa.end());
    all.fb.insert(all.fb.end(), e.fb.begin(), e.fb.end());
    for (int i = 0; i < k; ++i)
      all.fab[i].insert(all.fab[i].end(), e.fab[i].begin(), e.fab[i].end());
  }
  return all;
}

TEST(SensitivityReplicates, PooledEstimateAndTheReplicatesOwnIndices) {
  // f = x1 + 2 x2 + 3 x3 on U(0, 1): S1_i = ST_i = c_i^2 / 14.
  const auto f = [](const double* x) { return x[0] + 2 * x[1] + 3 * x[2]; };
  const Evaluated e = replicated(7, 64, 3, 10, 0.0, 1.0, f);
  std::vector<std::vector<SobolIndex>> per;
  const auto idx = replicate_indices(e.fa, e.fb, e.fab, 10, &per);
  const auto pooled = jansen_indices(e.fa, e.fb, e.fab, 0);
  ASSERT_EQ(per.size(), 10u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(idx[i].s1, pooled[i].s1);  // the point estimate: all rows pooled
    EXPECT_EQ(idx[i].st, pooled[i].st);
    std::vector<double> s1, st;
    for (const auto& r : per) {
      s1.push_back(r[i].s1);
      st.push_back(r[i].st);
    }
    const Interval c1 = replicate_interval(pooled[i].s1, s1);
    const Interval ct = replicate_interval(pooled[i].st, st);
    EXPECT_EQ(idx[i].s1_ci.lo, c1.lo);
    EXPECT_EQ(idx[i].s1_ci.hi, c1.hi);
    EXPECT_EQ(idx[i].st_ci.lo, ct.lo);
    EXPECT_EQ(idx[i].st_ci.hi, ct.hi);
    // (Whether the intervals cover c_i^2 / 14 is a matter of 95 %, checked over many
    // seeds below, not of one seed: this seed's x3 intervals end 0.001 and 1e-6 above.)
  }
  // Replicate 3 of the pooled vectors is the design of saltelli_replicate_seed(7, 3).
  const Evaluated third = evaluate(
      saltelli_design(SamplerKind::kSobol, saltelli_replicate_seed(7, 3), 64, 3), 0.0,
      1.0, f);
  EXPECT_EQ(per[3][1].st, jansen_indices(third.fa, third.fb, third.fab, 0)[1].st);
  // A parameter the model ignores: ST = 0 and its interval [0, 0], exactly.
  const Evaluated z =
      replicated(7, 64, 3, 10, 0.0, 1.0, [](const double* x) { return x[0] + x[1]; });
  const auto zi = replicate_indices(z.fa, z.fb, z.fab, 10);
  EXPECT_EQ(zi[2].st, 0.0);
  EXPECT_EQ(zi[2].st_ci.lo, 0.0);
  EXPECT_EQ(zi[2].st_ci.hi, 0.0);
  EXPECT_THROW(replicate_indices(e.fa, e.fb, e.fab, 7), std::invalid_argument);
  EXPECT_THROW(replicate_indices(e.fa, e.fb, e.fab, 0), std::invalid_argument);
  EXPECT_EQ(sensitivity_interval_method(10), "replicates");
  EXPECT_EQ(sensitivity_interval_method(1), "bootstrap");
}

// Over 40 seeds at N = 64 and R = 10, the replicate intervals cover the analytic
// indices (>= 90 % of them) and are as wide as the seed-to-seed spread of the point
// estimate says (median width <= 3 x its central 95 % range) -- the bootstrap of the
// base rows is about 50 x too wide on such a design (issue 36).
void expect_calibrated(const std::function<double(const double*)>& f, double lo,
                       double hi, const std::vector<double>& s1,
                       const std::vector<double>& st, const char* what) {
  const int k = static_cast<int>(s1.size()), seeds = 40;
  int covered = 0, intervals = 0;
  std::vector<std::vector<double>> est(2 * k), width(2 * k);
  for (int seed = 1; seed <= seeds; ++seed) {
    const Evaluated e = replicated(static_cast<std::uint64_t>(seed), 64, k, 10, lo, hi, f);
    const auto idx = replicate_indices(e.fa, e.fb, e.fab, 10);
    for (int i = 0; i < k; ++i) {
      for (int w = 0; w < 2; ++w) {
        const double x = w == 0 ? idx[i].s1 : idx[i].st;
        const Interval ci = w == 0 ? idx[i].s1_ci : idx[i].st_ci;
        const double truth = w == 0 ? s1[i] : st[i];
        covered += ci.lo <= truth && truth <= ci.hi ? 1 : 0;
        ++intervals;
        est[2 * i + w].push_back(x);
        width[2 * i + w].push_back(ci.hi - ci.lo);
      }
    }
  }
  EXPECT_GE(covered, 0.9 * intervals) << what << ": " << covered << " of " << intervals;
  std::printf("%s: %d of %d intervals cover the analytic index\n", what, covered,
              intervals);
  for (int q = 0; q < 2 * k; ++q) {
    if (s1[q / 2] == 0.0 && st[q / 2] == 0.0) continue;  // nothing to spread
    std::sort(est[q].begin(), est[q].end());
    std::sort(width[q].begin(), width[q].end());
    const double range = quantile_sorted(est[q], 0.975) - quantile_sorted(est[q], 0.025);
    const double median = quantile_sorted(width[q], 0.5);
    std::printf("%s index %d (%s of x%d): median width %.5f, seed-to-seed 95%% range "
                "%.5f\n", what, q, q % 2 ? "ST" : "S1", q / 2 + 1, median, range);
    EXPECT_LE(median, 3.0 * range) << what << " index " << q;
    EXPECT_GT(median, range / 3.0) << what << " index " << q;  // not too narrow either
  }
}

TEST(SensitivityReplicates, CoverAndMatchTheSpreadOnTheLinearModel) {
  expect_calibrated([](const double* x) { return x[0] + 2 * x[1] + 3 * x[2]; }, 0.0, 1.0,
                    {1 / 14.0, 4 / 14.0, 9 / 14.0}, {1 / 14.0, 4 / 14.0, 9 / 14.0},
                    "linear");
}

TEST(SensitivityReplicates, CoverAndMatchTheSpreadOnIshigami) {
  const double pi = std::numbers::pi;
  // Analytic indices of a = 7, b = 0.1 (Ishigami & Homma 1990): V = a^2/8 + b pi^4/5 +
  // b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V13 = b^2 pi^8 (1/18 - 1/50).
  const double a = 7.0, b = 0.1, p4 = std::pow(pi, 4), p8 = std::pow(pi, 8);
  const double v = a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5;
  const double v1 = 0.5 * (1 + b * p4 / 5) * (1 + b * p4 / 5), v2 = a * a / 8;
  const double v13 = b * b * p8 * (1.0 / 18 - 1.0 / 50);
  expect_calibrated(ishigami, -pi, pi, {v1 / v, v2 / v, 0.0},
                    {(v1 + v13) / v, v2 / v, v13 / v}, "ishigami");
}

}  // namespace
}  // namespace quadmc
