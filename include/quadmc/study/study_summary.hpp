#pragma once
/// @file
/// Per-variant statistics of a study: failure counts with the Wilson interval, summary
/// rows of every applicable metric over the successful samples (NaNs and failed samples
/// excluded, so a NaN never reaches a summary row), and paired comparisons against the
/// reference variant on the samples where both succeeded.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/statistics.hpp"

namespace quadmc {

/// One scalar metric column (a width-3 metric gives three: name_x, name_y, name_z).
struct MetricColumn {
  std::string name;  ///< e.g. "pos_rms", "gain_final_y"
  Metric metric;     ///< the metric
  int slot;          ///< index into MetricValues
};

/// Applicable metric columns of a plant (all metrics incl. fail_time_s).
std::vector<MetricColumn> metric_columns(PlantKind p);
/// Columns that get summary rows and comparisons (fail_time_s excluded).
std::vector<MetricColumn> summary_columns(PlantKind p);
/// The summary column `name` of plant p. When there is none, `unknown` (if given)
/// receives "'name' is not a metric of plant P; did you mean 'x' (every column)" and
/// the result is false.
bool find_summary_column(PlantKind p, const std::string& name, MetricColumn& out,
                         std::string* unknown = nullptr);

/// The columns of plant p named by `metrics` (a per-axis metric such as gain_final
/// expands to gain_final_x/_y/_z); default pos_rms and pos_tail_max. Throws ConfigError
/// naming an unknown metric and listing the known ones.
std::vector<MetricColumn> resolve_metric_columns(PlantKind p,
                                                 std::vector<std::string> metrics);

/// Direction of a metric column ("pos_rms", "gain_final_x"; fail_time_s included).
/// Throws std::invalid_argument for a name that is no metric column.
MetricDirection column_direction(const std::string& column);

/// Failure statistics of one variant.
struct FailureStats {
  /// By kAllStatuses order (ok ... error, invalid, oscillating, not_run).
  std::array<std::uint64_t, kStatusCount> counts{};
  std::uint64_t n_run{0};    ///< samples run (status != not_run), invalid ones included
  double failure_rate{NAN};  ///< failed / n_valid() (invalid cases excluded)
  Interval ci;               ///< Wilson 95 % interval of failure_rate
  /// Samples with status invalid.
  std::uint64_t n_invalid() const { return counts[status_index(Status::kInvalid)]; }
  /// Samples the failure rate counts: run and valid.
  std::uint64_t n_valid() const { return n_run - n_invalid(); }
  /// Valid samples that did not end ok.
  std::uint64_t n_failed() const { return n_valid() - counts[0]; }
};

/// A summary row of one metric column.
struct SummaryRow {
  std::string metric;
  Summary s;
};

/// A paired comparison row of one metric column: the headline over all valid pairs
/// with failures ranked worst, and the survivors-only comparison.
struct ComparisonRow {
  std::string metric;
  PairedComparison c;       ///< survivors only: pairs where both ended ok
  WorstRankComparison all;  ///< all valid pairs, a failed run ranked worst (headline)
  std::uint64_t bootstrap_seed{0};  ///< the seed compare_paired() was given
  /// False when the variant or the reference does not have the metric (every ok run of
  /// that side without a value, e.g. gain_* of pid): the row is "n/a", its fields NaN,
  /// no p value, and it is in no Holm family.
  bool applicable{true};
};

/// Bootstrap resamples of every paired comparison of a study (compare_paired's n_boot).
inline constexpr int kBootstrapResamples = 2000;

/// Failure statistics from statuses.
FailureStats failure_stats(const std::uint8_t* status, std::uint64_t n);

/// Summary rows over successful samples; columns with fewer than 2 finite values are
/// omitted (their names are appended to `omitted`).
std::vector<SummaryRow> summary_rows(PlantKind p, const std::uint8_t* status,
                                     const double* metrics, std::uint64_t n,
                                     std::vector<std::string>* omitted);

/// One metric column of a variant and the reference per sample, coded for the
/// worst-rank comparison: an ok run's value; a failed run (valid, not ok) the metric's
/// worst infinity (+inf lower-is-better, -inf higher-is-better); settle_time_s of an ok
/// run that never settled (NaN) `duration_s`, or the largest settle time of either side
/// when larger, so it ranks after every settled run and before every failure; NaN for
/// a pair that is not valid (invalid or not run, or an ok run without a value).
struct RankedPairs {
  std::vector<double> a, ref;  ///< per sample, in the metric's units
};
RankedPairs worst_rank_pairs(const MetricColumn& c, const std::uint8_t* status,
                             const double* metrics, const std::uint8_t* ref_status,
                             const double* ref_metrics, std::uint64_t n,
                             double duration_s);

/// Paired comparisons of a variant against the reference, in the metric's direction
/// (MetricInfo::direction): over the pairs where both ended ok with values (`c`) and
/// over all valid pairs with a failed run ranked worst (`all`: a run that did not end
/// ok counts as the metric's worst infinity, +inf or -inf; pairs with an invalid or
/// not-run side, or an ok side with a NaN metric, are left out). settle_time_s: an ok
/// run that never settled (NaN) counts as `duration_s`, or the largest settle time of
/// the comparison when larger, so it ranks after every settled run and before every
/// failure, in both comparisons. A metric one side does not have (every ok run NaN)
/// gives a row with `applicable == false`. A column is omitted when neither comparison
/// has 2 pairs. The bootstrap seed derives from `seed` and the column, so results are
/// reproducible. The columns are computed on `threads` OpenMP threads (0: OpenMP's
/// default); the rows are the same for any count.
std::vector<ComparisonRow> comparison_rows(PlantKind p, const std::uint8_t* status,
                                           const double* metrics,
                                           const std::uint8_t* ref_status,
                                           const double* ref_metrics, std::uint64_t n,
                                           std::uint64_t seed, int threads = 0,
                                           double duration_s = 0.0);

/// The paired failure-rate difference of a variant against the reference over the
/// samples valid on both sides (failed = valid and not ok).
PairedRateDifference failure_comparison(const std::uint8_t* status,
                                        const std::uint8_t* ref_status, std::uint64_t n);

}  // namespace quadmc
