// Study-level comparisons (study_summary.hpp): the headline over all valid pairs with a
// failed run ranked worst, the survivors-only comparison beside it, and the paired
// failure-rate difference, on synthetic status and metric arrays.

#include "quadmc/study/study_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace quadmc {
namespace {

constexpr auto kOk = static_cast<std::uint8_t>(Status::kOk);
constexpr auto kDiverged = static_cast<std::uint8_t>(Status::kDiverged);
constexpr auto kInvalid = static_cast<std::uint8_t>(Status::kInvalid);

// Rows of one variant: status and a pos_rms metric per sample.
struct Rows {
  std::vector<std::uint8_t> status;
  std::vector<double> metrics;  // n x kMetricSlots
};

// By value: callers pass the temporary comparison_rows() returns.
ComparisonRow row_of(const std::vector<ComparisonRow>& rows, const std::string& m) {
  for (const auto& r : rows)
    if (r.metric == m) return r;
  throw std::runtime_error("no comparison row " + m);
}

// The worse law diverges on the hardest 20 % of the cases and otherwise tracks like the
// reference; samples 0..4 are invalid for both (not simulated).
void make_pair(std::size_t n, Rows& law, Rows& ref) {
  std::mt19937_64 g(99);
  const int slot = metric_offset(Metric::kPosRms);
  for (Rows* r : {&law, &ref}) {
    r->status.assign(n, kOk);
    r->metrics.assign(n * kMetricSlots, 0.0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double difficulty = static_cast<double>(g() >> 11) * 0x1.0p-53;
    const double noise = static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5;
    ref.metrics[i * kMetricSlots + slot] = 0.1 + difficulty;
    law.metrics[i * kMetricSlots + slot] = 0.1 + difficulty + 0.01 * noise;
    if (difficulty > 0.8) {
      law.status[i] = kDiverged;
      law.metrics[i * kMetricSlots + slot] = NAN;  // a failed run has no metric
    }
    if (i < 5) law.status[i] = ref.status[i] = kInvalid;
  }
}

TEST(ComparisonRows, TheHeadlineCountsTheFailuresTheSurvivorsOnlyRowCannotSee) {
  const std::size_t n = 300;
  Rows law, ref;
  make_pair(n, law, ref);
  std::size_t failed = 0, invalid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    failed += law.status[i] == kDiverged;
    invalid += law.status[i] == kInvalid;
  }
  ASSERT_GT(failed, 40u);
  const auto rows =
      comparison_rows(PlantKind::kQuadrotor, law.status.data(), law.metrics.data(),
                      ref.status.data(), ref.metrics.data(), n, 5);
  const ComparisonRow r = row_of(rows, "pos_rms");
  EXPECT_EQ(r.c.n, n - failed - invalid);  // survivors only
  EXPECT_EQ(r.all.n, n - invalid);         // every valid pair, failures included
  EXPECT_GT(r.c.wilcoxon_p, 0.05);         // the survivors show no difference
  EXPECT_LT(r.all.wilcoxon_p, 1e-6);       // the headline does
  EXPECT_GT(r.all.ci_lo, 0.0);
  const PairedRateDifference f =
      failure_comparison(law.status.data(), ref.status.data(), n);
  EXPECT_EQ(f.n, n - invalid);
  EXPECT_EQ(f.variant_only, failed);
  EXPECT_EQ(f.reference_only, 0u);
  EXPECT_EQ(f.both_failed, 0u);
  EXPECT_GT(f.ci_lo, 0.0);
  // Swapped roles: the reference is the failing one, the headline shift turns negative.
  const auto back =
      comparison_rows(PlantKind::kQuadrotor, ref.status.data(), ref.metrics.data(),
                      law.status.data(), law.metrics.data(), n, 5);
  EXPECT_LT(row_of(back, "pos_rms").all.ci_hi, 0.0);
  EXPECT_EQ(failure_comparison(ref.status.data(), law.status.data(), n).reference_only,
            failed);
}

TEST(ComparisonRows, ALawFailingNearlyEverywhereStillGetsAHeadlineRow) {
  // One survivor pair: no survivors-only statistics, but the headline exists.
  const std::size_t n = 20;
  Rows law, ref;
  make_pair(n, law, ref);
  for (std::size_t i = 6; i < n; ++i) law.status[i] = kDiverged;
  const auto rows =
      comparison_rows(PlantKind::kQuadrotor, law.status.data(), law.metrics.data(),
                      ref.status.data(), ref.metrics.data(), n, 5);
  const ComparisonRow r = row_of(rows, "pos_rms");
  EXPECT_EQ(r.c.n, 1u);
  EXPECT_EQ(r.all.n, 15u);
  EXPECT_EQ(r.all.shift, INFINITY);  // most Walsh averages involve its failures
  EXPECT_LT(r.all.wilcoxon_p, 0.01);
}

// Issue 36.1: r33_min is better when higher. A law that overturns where the reference
// survives must come out worse (negative shift, win < 1/2), not better as when a failure
// was coded +inf, that metric's best value.
TEST(ComparisonRows, AFailureRanksWorstInTheMetricsOwnDirection) {
  const std::size_t n = 40;
  Rows law, ref;
  make_pair(n, law, ref);
  const int slot = metric_offset(Metric::kR33Min);
  for (std::size_t i = 0; i < n; ++i) {
    law.status[i] = ref.status[i] = kOk;
    ref.metrics[i * kMetricSlots + slot] = 0.99;
    law.metrics[i * kMetricSlots + slot] = 0.995;  // slightly better when it survives
  }
  for (std::size_t i = 0; i < 8; ++i) {
    law.status[i] = kDiverged;
    law.metrics[i * kMetricSlots + slot] = NAN;
  }
  const ComparisonRow r = row_of(
      comparison_rows(PlantKind::kQuadrotor, law.status.data(), law.metrics.data(),
                      ref.status.data(), ref.metrics.data(), n, 5),
      "r33_min");
  EXPECT_EQ(r.all.n, n);
  EXPECT_NEAR(r.all.win_rate, 32.0 / 40.0, 1e-15);  // the survivors are better
  // 8 of 40 pairs at -inf: the Walsh median is the survivors' +0.005, but the interval's
  // lower end reaches the failures; the survivors-only rule sees only the gain.
  EXPECT_NEAR(r.all.shift, 0.005, 1e-12);
  EXPECT_EQ(r.all.ci_lo, -INFINITY);
  EXPECT_NEAR(r.c.median_diff, 0.005, 1e-12);
  EXPECT_DOUBLE_EQ(r.c.win_rate, 1.0);
  // Fail on more than half of the cases: the shift itself is -inf (worst), never +inf.
  for (std::size_t i = 8; i < 30; ++i) law.status[i] = kDiverged;
  const ComparisonRow w = row_of(
      comparison_rows(PlantKind::kQuadrotor, law.status.data(), law.metrics.data(),
                      ref.status.data(), ref.metrics.data(), n, 5),
      "r33_min");
  EXPECT_EQ(w.all.shift, -INFINITY);
  EXPECT_LT(w.all.win_rate, 0.5);
}

// Issue 36.3: an ok run that never settles (settle_time_s NaN) ranks after every settled
// run and before every failure, in both rules, instead of being dropped.
TEST(ComparisonRows, ANeverSettledRunRanksBetweenTheSettledAndTheFailed) {
  const std::size_t n = 12;
  Rows law, ref;
  make_pair(n, law, ref);
  const int slot = metric_offset(Metric::kSettleTime);
  for (std::size_t i = 0; i < n; ++i) {
    law.status[i] = ref.status[i] = kOk;
    law.metrics[i * kMetricSlots + slot] = 1.0 + 0.1 * static_cast<double>(i);
    ref.metrics[i * kMetricSlots + slot] = 2.0 + 0.1 * static_cast<double>(i);
  }
  law.metrics[0 * kMetricSlots + slot] = NAN;  // never settled vs settled at 2.0
  ref.metrics[1 * kMetricSlots + slot] = NAN;  // settled 1.1 vs never settled
  law.metrics[2 * kMetricSlots + slot] = NAN;  // never settled vs failed
  ref.status[2] = kDiverged;
  ref.metrics[2 * kMetricSlots + slot] = NAN;
  const MetricColumn col{"settle_time_s", Metric::kSettleTime, slot};
  const RankedPairs rp = worst_rank_pairs(col, law.status.data(), law.metrics.data(),
                                          ref.status.data(), ref.metrics.data(), n, 10.0);
  EXPECT_EQ(rp.a[0], 10.0);  // the run's duration
  EXPECT_EQ(rp.ref[1], 10.0);
  EXPECT_EQ(rp.ref[2], INFINITY);
  EXPECT_GT(rp.a[0], rp.ref[0]);  // worse than settled
  EXPECT_LT(rp.a[2], rp.ref[2]);  // better than failed
  // A duration shorter than an observed settle time (a sampled duration): the largest
  // settle time stands for "never", still after every settled run.
  EXPECT_EQ(worst_rank_pairs(col, law.status.data(), law.metrics.data(),
                             ref.status.data(), ref.metrics.data(), n, 0.5)
                .a[0],
            2.0 + 0.1 * 11.0);
  const ComparisonRow r = row_of(
      comparison_rows(PlantKind::kQuadrotor, law.status.data(), law.metrics.data(),
                      ref.status.data(), ref.metrics.data(), n, 5, 1, 10.0),
      "settle_time_s");
  EXPECT_EQ(r.all.n, n);   // no pair dropped
  EXPECT_EQ(r.c.n, n - 1);  // the survivors: all but the failed reference
  // law better on 10 of 11 settled-vs-settled pairs and on the failed one; worse on one.
  EXPECT_NEAR(r.all.win_rate, 11.0 / 12.0, 1e-15);
}

// Issue 36.3: a metric one side does not have (gain_* of a law without an adaptive gain:
// NaN in every ok run) is no comparison: the row is marked not applicable, NaN, no p.
TEST(ComparisonRows, AMetricTheReferenceDoesNotHaveIsNotApplicable) {
  const std::size_t n = 30;
  Rows law, ref;
  make_pair(n, law, ref);
  const int slot = metric_offset(Metric::kGainFinal);
  for (std::size_t i = 0; i < n; ++i) {
    law.metrics[i * kMetricSlots + slot] = 1.0;
    if (ref.status[i] == kOk) ref.metrics[i * kMetricSlots + slot] = NAN;
  }
  // Some reference runs fail: before, the comparison ran over exactly those pairs.
  for (std::size_t i = 5; i < 10; ++i) ref.status[i] = kDiverged;
  const ComparisonRow r = row_of(
      comparison_rows(PlantKind::kQuadrotor, law.status.data(), law.metrics.data(),
                      ref.status.data(), ref.metrics.data(), n, 5),
      "gain_final_x");
  EXPECT_FALSE(r.applicable);
  EXPECT_EQ(r.all.n, 0u);
  EXPECT_TRUE(std::isnan(r.all.wilcoxon_p));
  EXPECT_TRUE(std::isnan(r.c.wilcoxon_p));
  EXPECT_TRUE(row_of(comparison_rows(PlantKind::kQuadrotor, law.status.data(),
                                     law.metrics.data(), ref.status.data(),
                                     ref.metrics.data(), n, 5),
                     "pos_rms")
                  .applicable);
  EXPECT_EQ(column_direction("gain_final_x"), MetricDirection::kLower);
  EXPECT_EQ(column_direction("r33_min"), MetricDirection::kHigher);
  EXPECT_THROW(column_direction("r33"), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc
