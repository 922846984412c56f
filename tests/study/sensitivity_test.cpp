// Saltelli design + Jansen estimators (study/sensitivity.hpp) against analytic Sobol
// indices: the Ishigami function (a = 7, b = 0.1) and a linear model.

#include "quadmc/study/sensitivity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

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

}  // namespace
}  // namespace quadmc
