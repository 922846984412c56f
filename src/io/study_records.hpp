#pragma once
/// @file
/// HDF5 compound records of a study file's summary table and paired comparisons, shared
/// by the writer and the reader so the layout is defined once.

#include <H5Cpp.h>

#include <cstdint>
#include <string>

#include "quadmc/study/sensitivity.hpp"
#include "quadmc/study/statistics.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc {

/// One row of /variants/<v>/summary (point = sweep point, 0 without a sweep). `metric`
/// is a variable-length string: written from a string that outlives the write, read
/// as memory HDF5 allocates (release with DataSet::vlenReclaim).
struct SummaryRecord {
  std::uint64_t point;
  const char* metric;
  std::uint64_t n_ok;
  double mean, std, min, p05, p25, p50, p75, p95, p99, max, mean_ci_lo, mean_ci_hi;
};

/// The row as quadmc 0.1 wrote it (metric a fixed 40-byte string), still read.
struct LegacySummaryRecord {
  std::uint64_t point;
  char metric[40];
  std::uint64_t n_ok;
  double mean, std, min, p05, p25, p50, p75, p95, p99, max, mean_ci_lo, mean_ci_hi;
};

/// The scalar /comparison/<v>/<m>.
struct ComparisonRecord {
  std::uint64_t n;
  double median_diff, ci_lo, ci_hi, win_rate, wilcoxon_p;
  // All valid pairs, failures ranked worst (absent from files before issue 17).
  std::uint64_t n_all;
  double hl_shift, hl_ci_lo, hl_ci_hi, win_rate_all, worst_rank_p;
};

/// One row of /sensitivity/<v>/<m>: the indices of one parameter (string points into
/// the plan's group names).
struct SensitivityRecord {
  const char* parameter;
  double s1, s1_ci_lo, s1_ci_hi, st, st_ci_lo, st_ci_hi;
  std::uint64_t n_rows;
};
H5::CompType sensitivity_record_type();

/// Writes /sensitivity of a saltelli study (replacing one that exists).
void write_sensitivity(const H5::Group& root, const StudyPlan& plan,
                       const std::vector<SensitivityTable>& tables);

/// One row of /failure_comparison/<v>: the paired failure-rate difference at a point.
struct FailureComparisonRecord {
  std::uint64_t n, both_failed, variant_only, reference_only;
  double diff, ci_lo, ci_hi, mcnemar_p;
};

/// One row of /criteria (strings variable-length, pointing into the results).
struct CriterionRecord {
  const char* variant;
  const char* criterion;
  std::uint64_t point;
  double value, ci_lo, ci_hi;
  std::uint64_t n;
  std::uint8_t pass;
};

/// HDF5 types of the records.
H5::CompType summary_record_type();
H5::CompType legacy_summary_record_type();
H5::CompType criterion_record_type();
H5::CompType comparison_record_type();

/// Conversions.
/// `metric` must outlive every use of the record.
SummaryRecord to_record(std::uint64_t point, const std::string& metric, const Summary& s);
Summary from_record(const SummaryRecord& r);
/// Converts a 0.1 row; `metric` is left null (read it from the legacy row).
SummaryRecord from_legacy(const LegacySummaryRecord& r);
ComparisonRecord to_record(const PairedComparison& c, const WorstRankComparison& all);
PairedComparison from_record(const ComparisonRecord& r);
WorstRankComparison worst_rank_from_record(const ComparisonRecord& r);
/// The compound type of /comparison records; `with_all = false`: the six fields of
/// files written before the worst-rank fields existed.
H5::CompType comparison_record_type(bool with_all);
H5::CompType failure_comparison_record_type();
FailureComparisonRecord to_record(const PairedRateDifference& d);
PairedRateDifference from_record(const FailureComparisonRecord& r);

}  // namespace quadmc
