// Margin search: bisection on a synthetic monotone criterion, criterion parsing, and
// failed samples counting as the worst value.

#include "quadmc/study/margin.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

MarginEvaluation synthetic(double x, double threshold, int* calls) {
  ++*calls;
  MarginEvaluation e;
  e.value = x;
  e.statistic = x;
  e.holds = x <= threshold;
  return e;
}

TEST(Margin, BisectionFindsKnownThresholdWithinTolerance) {
  for (double thr : {0.123, 3.3, 9.99}) {
    int calls = 0;
    const MarginResult r = bisect_margin(
        [&](double x) { return synthetic(x, thr, &calls); }, 0.0, 10.0, 0.01);
    ASSERT_EQ(r.outcome, MarginResult::Outcome::kFound) << thr;
    EXPECT_LE(r.margin, thr);
    EXPECT_GT(r.margin, thr - 0.01);
    EXPECT_TRUE(r.lo.holds);
    EXPECT_FALSE(r.hi.holds);
    EXPECT_LE(r.hi.value - r.lo.value, 0.01);
    EXPECT_LE(calls, 2 + 10);  // both ends, then log2(10 / 0.01) < 10 halvings
    EXPECT_EQ(static_cast<int>(r.evaluations.size()), calls);
  }
}

TEST(Margin, CriterionMetEverywhereOrNowhereIsReportedNotANumber) {
  int calls = 0;
  const MarginResult all = bisect_margin(
      [&](double x) { return synthetic(x, 100.0, &calls); }, 0.0, 10.0, 0.01);
  EXPECT_EQ(all.outcome, MarginResult::Outcome::kHoldsEverywhere);
  EXPECT_STREQ(all.outcome_name(), "holds_everywhere");
  EXPECT_EQ(all.evaluations.size(), 2u);
  const MarginResult none = bisect_margin(
      [&](double x) { return synthetic(x, -1.0, &calls); }, 0.0, 10.0, 0.01);
  EXPECT_EQ(none.outcome, MarginResult::Outcome::kFailsEverywhere);
  EXPECT_TRUE(std::isnan(none.margin));
  EXPECT_EQ(none.evaluations.size(), 1u);
}

TEST(Margin, ParsesCriteria) {
  const Criterion a = parse_criterion("failure_rate <= 0.05", PlantKind::kQuadrotor);
  EXPECT_EQ(a.stat, Criterion::Stat::kFailureRate);
  EXPECT_TRUE(a.holds(0.05));
  EXPECT_FALSE(a.holds(0.051));
  const Criterion b = parse_criterion(" p95(pos_tail_max)<0.2", PlantKind::kQuadrotor);
  EXPECT_EQ(b.stat, Criterion::Stat::kQuantile);
  EXPECT_DOUBLE_EQ(b.quantile, 0.95);
  EXPECT_EQ(b.metric, "pos_tail_max");
  EXPECT_FALSE(b.holds(0.2));
  const Criterion c = parse_criterion("median(r33_min) >= 0.9", PlantKind::kQuadrotor);
  EXPECT_TRUE(c.holds(0.95));
  EXPECT_FALSE(c.holds(NAN));
}

TEST(Margin, RefusesBadCriteria) {
  for (const char* bad : {"failure_rate", "failure_rate <= 2", "failure_rate <= x",
                          "p95(pos_tail_max) <= ", "p100(pos_rms) < 1", "p0(pos_rms) < 1",
                          "foo(pos_rms) < 1", "p95(nonsense) < 1", "pos_rms < 1",
                          "0 < failure_rate <= 1", "p95(pos_rms < 1"}) {
    EXPECT_THROW(parse_criterion(bad, PlantKind::kQuadrotor), ConfigError) << bad;
  }
  // thrust metrics do not exist on the small plants
  EXPECT_THROW(parse_criterion("max(thrust_max) < 1", PlantKind::kSmc2), ConfigError);
}

TEST(Margin, FailedSamplesCountAsWorstValue) {
  const std::vector<std::uint8_t> st = {0, 0, 1, 0};
  std::vector<double> m(4 * kMetricSlots, NAN);
  const int s = metric_offset(Metric::kPosRms);
  m[0 * kMetricSlots + s] = 0.1;
  m[1 * kMetricSlots + s] = 0.2;
  m[3 * kMetricSlots + s] = 0.3;
  const Criterion fr = parse_criterion("failure_rate <= 0.3", PlantKind::kQuadrotor);
  EXPECT_DOUBLE_EQ(criterion_statistic(fr, PlantKind::kQuadrotor, st.data(), m.data(), 4),
                   0.25);
  const Criterion mx = parse_criterion("max(pos_rms) <= 1", PlantKind::kQuadrotor);
  EXPECT_EQ(criterion_statistic(mx, PlantKind::kQuadrotor, st.data(), m.data(), 4),
            INFINITY);
  const Criterion md = parse_criterion("median(pos_rms) <= 1", PlantKind::kQuadrotor);
  EXPECT_DOUBLE_EQ(criterion_statistic(md, PlantKind::kQuadrotor, st.data(), m.data(), 4),
                   0.25);
  // The worst value is the metric's declared direction's, whatever the operator: +inf
  // for pos_rms (lower is better) even under >=, -inf for r33_min (higher is better).
  const Criterion lo = parse_criterion("min(pos_rms) >= 0", PlantKind::kQuadrotor);
  EXPECT_EQ(criterion_statistic(lo, PlantKind::kQuadrotor, st.data(), m.data(), 4), 0.1);
  const int r = metric_offset(Metric::kR33Min);
  for (int i : {0, 1, 3}) m[i * kMetricSlots + r] = 0.9;
  for (const char* c : {"min(r33_min) >= 0.5", "min(r33_min) <= 0.5"})
    EXPECT_EQ(criterion_statistic(parse_criterion(c, PlantKind::kQuadrotor),
                                  PlantKind::kQuadrotor, st.data(), m.data(), 4),
              -INFINITY)
        << c;
}

TEST(Margin, BisectionEndsAtTheEvaluationLimitOrWhereDoublesStopHalving) {
  auto holds_below = [](double threshold) {
    return [threshold](double x) {
      MarginEvaluation e;
      e.value = x;
      e.holds = x < threshold;
      return e;
    };
  };
  // A tolerance no double bracket can reach: the midpoint stops moving after ~54
  // halvings.
  MarginResult r = bisect_margin(holds_below(0.3), 0.0, 1.0, 1e-300, 1000);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_LT(r.evaluations.size(), 70u);
  EXPECT_LT(r.lo.value, 0.3);  // holds
  EXPECT_GE(r.hi.value, 0.3);  // fails
  EXPECT_EQ(std::nextafter(r.lo.value, 1.0), r.hi.value);
  // The evaluation limit.
  r = bisect_margin(holds_below(0.3), 0.0, 1.0, 1e-300, 10);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(r.evaluations.size(), 10u);
  // An ordinary search is not "stopped early".
  r = bisect_margin(holds_below(0.3), 0.0, 1.0, 0.01);
  EXPECT_FALSE(r.stopped_early);
  EXPECT_LE(r.hi.value - r.lo.value, 0.01);
}

}  // namespace
}  // namespace quadmc
