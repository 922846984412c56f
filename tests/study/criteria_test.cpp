// Study criteria: parsing (with the offending text named), and evaluation on synthetic
// results where the answer is known: failure rates with their Wilson interval, failed
// samples ranked worst in every statistic (so a failing law cannot win by dropping out),
// pairs where both failed left out.

#include "quadmc/study/criteria.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadmc/sim/status.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {
namespace {

StudyPlan plan_with(const std::string& criteria, long samples = 10) {
  return make_plan(build_config(read_ini_text(
      "[study]\nsamples = " + std::to_string(samples) +
          "\nvariants = rteel+sbs, teel+sbs\n[criteria]\n" + criteria + "\n",
      "t.ini")));
}

int pos_rms_slot() {
  for (const auto& c : summary_columns(PlantKind::kQuadrotor))
    if (c.name == "pos_rms") return c.slot;
  return -1;
}

// Results of the two variants: pos_rms values, NaN = failed (diverged).
StudyResults results_of(const std::vector<double>& a, const std::vector<double>& b) {
  StudyResults r;
  r.reset(2, a.size());
  const int slot = pos_rms_slot();
  for (std::size_t v = 0; v < 2; ++v) {
    const auto& x = v == 0 ? a : b;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const bool ok = !std::isnan(x[i]);
      r.variants[v].status[i] =
          static_cast<std::uint8_t>(ok ? Status::kOk : Status::kDiverged);
      r.variants[v].metrics[i * kMetricSlots + static_cast<std::size_t>(slot)] = x[i];
    }
  }
  return r;
}

std::vector<CriterionResult> eval(const StudyPlan& plan, const StudyResults& r) {
  return evaluate_criteria(plan, parse_study_criteria(plan), r);
}

TEST(Criteria, SplitKeepsCommasInsideParentheses) {
  EXPECT_EQ(split_criteria("failure_rate <= 0.05, median_diff(pos_rms, teel+sbs) < 0"),
            (std::vector<std::string>{"failure_rate <= 0.05",
                                      "median_diff(pos_rms, teel+sbs) < 0"}));
  EXPECT_EQ(split_criteria("a"), std::vector<std::string>{"a"});
}

TEST(Criteria, BadCriteriaAreRefusedNamingTheText) {
  auto message = [](const std::string& c) {
    try {
      plan_with(c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("rteel+sbz = failure_rate <= 0.1")
                .find("'rteel+sbz' is not a study variant; did you mean 'rteel+sbs'?"),
            std::string::npos);
  EXPECT_NE(message("* = p95(pos_rmss) <= 1").find("'pos_rmss' is not a metric"),
            std::string::npos);
  EXPECT_NE(message("teel+sbs = median_diff(pos_rms, teel+sbs) < 0")
                .find("a variant compared with itself"),
            std::string::npos);
  EXPECT_NE(message("teel+sbs = win_rate(pos_rms, rteel+sbs) >= 2")
                .find("a win rate threshold must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(message("* = failure_rate = 0.1").find("criteria.*"), std::string::npos);
  EXPECT_NE(message("* = failure_rate <= 0.1,").find("empty criterion"),
            std::string::npos);
}

TEST(Criteria, FailureRateOfALawFailingHalfTheCases) {
  const StudyPlan plan = plan_with("* = failure_rate <= 0.05");
  const double f = NAN;
  const auto r = eval(
      plan, results_of({1, 1, 1, 1, 1, 1, 1, 1, 1, 1}, {1, f, 1, f, 1, f, 1, f, 1, f}));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_TRUE(r[0].pass);
  EXPECT_EQ(r[0].value, 0.0);
  EXPECT_FALSE(r[1].pass);
  EXPECT_EQ(r[1].variant, "teel+sbs");
  EXPECT_EQ(r[1].value, 0.5);
  const Interval w = wilson_interval(5, 10);
  EXPECT_EQ(r[1].ci_lo, w.lo);
  EXPECT_EQ(r[1].ci_hi, w.hi);
  EXPECT_EQ(count_failed(r), 1u);
}

TEST(Criteria, FailedSamplesAreTheWorstValueOfEveryStatistic) {
  const double f = NAN;
  // rteel+sbs is 0.1 better than teel+sbs wherever it survives, and fails on 2 of 10.
  const std::vector<double> ref{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::vector<double> a;
  for (double x : ref) a.push_back(x - 0.1);
  a[3] = f;
  a[7] = f;
  const StudyPlan plan = plan_with(
      "rteel+sbs = median_diff(pos_rms, teel+sbs) < 0, win_rate(pos_rms, teel+sbs) >= "
      "0.9, "
      "max(pos_rms) <= 100");
  const auto r = eval(plan, results_of(a, ref));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_TRUE(r[0].pass);  // 8 of 10 differences are -0.1: the median still is
  EXPECT_NEAR(r[0].value, -0.1, 1e-12);
  EXPECT_EQ(r[0].n, 10u);
  EXPECT_FALSE(r[1].pass);  // the two failures are losses: 8 wins of 10
  EXPECT_DOUBLE_EQ(r[1].value, 0.8);
  EXPECT_FALSE(r[2].pass);  // a failure is +inf, above any bound
  EXPECT_EQ(r[2].value, INFINITY);

  // Failing on 6 of 10: the median difference is +inf, not NaN, and fails.
  for (int i : {0, 1, 2, 4}) a[static_cast<std::size_t>(i)] = f;
  const auto r6 = eval(plan, results_of(a, ref));
  EXPECT_EQ(r6[0].value, INFINITY);
  EXPECT_FALSE(r6[0].pass);
}

TEST(Criteria, PairsWhereBothFailedAreLeftOut) {
  const double f = NAN;
  const StudyPlan plan = plan_with("rteel+sbs = median_diff(pos_rms, teel+sbs) <= 0", 4);
  const auto r = eval(plan, results_of({f, 1, 2, f}, {f, 2, 3, 4}));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].n, 3u);  // sample 0 dropped; sample 3 is +inf - 4
  EXPECT_EQ(r[0].value, -1.0);
  EXPECT_TRUE(r[0].pass);
}

TEST(Criteria, StarSkipsTheVariantAPairedCriterionComparesAgainst) {
  const StudyPlan plan = plan_with("* = win_rate(pos_rms, teel+sbs) >= 0.5");
  const auto c = parse_study_criteria(plan);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(plan.variants[c[0].variant].name, "rteel+sbs");
}

}  // namespace
}  // namespace quadmc
