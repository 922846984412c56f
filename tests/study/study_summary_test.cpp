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

const ComparisonRow& row_of(const std::vector<ComparisonRow>& rows,
                            const std::string& m) {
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
  const ComparisonRow& r = row_of(rows, "pos_rms");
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
  const ComparisonRow& r = row_of(rows, "pos_rms");
  EXPECT_EQ(r.c.n, 1u);
  EXPECT_EQ(r.all.n, 15u);
  EXPECT_EQ(r.all.shift, INFINITY);  // most Walsh averages involve its failures
  EXPECT_LT(r.all.wilcoxon_p, 0.01);
}

}  // namespace
}  // namespace quadmc
