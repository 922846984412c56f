#include "io/study_records.hpp"

#include <cstring>

namespace quadmc {

namespace {

// The members of both summary layouts, `metric` of the given string type.
template <class Record>
H5::CompType summary_type(const H5::StrType& metric_type) {
  H5::CompType t(sizeof(Record));
  t.insertMember("point", HOFFSET(Record, point), H5::PredType::NATIVE_UINT64);
  t.insertMember("metric", HOFFSET(Record, metric), metric_type);
  t.insertMember("n_ok", HOFFSET(Record, n_ok), H5::PredType::NATIVE_UINT64);
#define QUADMC_FIELD(f) \
  t.insertMember(#f, HOFFSET(Record, f), H5::PredType::NATIVE_DOUBLE)
  QUADMC_FIELD(mean);
  QUADMC_FIELD(std);
  QUADMC_FIELD(min);
  QUADMC_FIELD(p05);
  QUADMC_FIELD(p25);
  QUADMC_FIELD(p50);
  QUADMC_FIELD(p75);
  QUADMC_FIELD(p95);
  QUADMC_FIELD(p99);
  QUADMC_FIELD(max);
  QUADMC_FIELD(mean_ci_lo);
  QUADMC_FIELD(mean_ci_hi);
#undef QUADMC_FIELD
  return t;
}

}  // namespace

H5::CompType summary_record_type() {
  return summary_type<SummaryRecord>(H5::StrType(H5::PredType::C_S1, H5T_VARIABLE));
}

H5::CompType legacy_summary_record_type() {
  return summary_type<LegacySummaryRecord>(H5::StrType(H5::PredType::C_S1, 40));
}

H5::CompType criterion_record_type() {
  const H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
  H5::CompType t(sizeof(CriterionRecord));
  t.insertMember("variant", HOFFSET(CriterionRecord, variant), str);
  t.insertMember("criterion", HOFFSET(CriterionRecord, criterion), str);
  t.insertMember("point", HOFFSET(CriterionRecord, point), H5::PredType::NATIVE_UINT64);
  t.insertMember("value", HOFFSET(CriterionRecord, value), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("ci_lo", HOFFSET(CriterionRecord, ci_lo), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("ci_hi", HOFFSET(CriterionRecord, ci_hi), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("n", HOFFSET(CriterionRecord, n), H5::PredType::NATIVE_UINT64);
  t.insertMember("pass", HOFFSET(CriterionRecord, pass), H5::PredType::NATIVE_UINT8);
  return t;
}

H5::CompType comparison_record_type() { return comparison_record_type(true); }

H5::CompType comparison_record_type(bool with_all) {
  H5::CompType t(sizeof(ComparisonRecord));
  t.insertMember("n", HOFFSET(ComparisonRecord, n), H5::PredType::NATIVE_UINT64);
#define QUADMC_FIELD(f) \
  t.insertMember(#f, HOFFSET(ComparisonRecord, f), H5::PredType::NATIVE_DOUBLE)
  QUADMC_FIELD(median_diff);
  QUADMC_FIELD(ci_lo);
  QUADMC_FIELD(ci_hi);
  QUADMC_FIELD(win_rate);
  QUADMC_FIELD(wilcoxon_p);
  if (with_all) {
    t.insertMember("n_all", HOFFSET(ComparisonRecord, n_all),
                   H5::PredType::NATIVE_UINT64);
    QUADMC_FIELD(hl_shift);
    QUADMC_FIELD(hl_ci_lo);
    QUADMC_FIELD(hl_ci_hi);
    QUADMC_FIELD(win_rate_all);
    QUADMC_FIELD(worst_rank_p);
  }
#undef QUADMC_FIELD
  return t;
}

H5::CompType sensitivity_record_type() {
  const H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
  H5::CompType t(sizeof(SensitivityRecord));
  t.insertMember("parameter", HOFFSET(SensitivityRecord, parameter), str);
#define QUADMC_FIELD(f) \
  t.insertMember(#f, HOFFSET(SensitivityRecord, f), H5::PredType::NATIVE_DOUBLE)
  QUADMC_FIELD(s1);
  QUADMC_FIELD(s1_ci_lo);
  QUADMC_FIELD(s1_ci_hi);
  QUADMC_FIELD(st);
  QUADMC_FIELD(st_ci_lo);
  QUADMC_FIELD(st_ci_hi);
#undef QUADMC_FIELD
  t.insertMember("n_rows", HOFFSET(SensitivityRecord, n_rows),
                 H5::PredType::NATIVE_UINT64);
  return t;
}

H5::CompType failure_comparison_record_type() {
  H5::CompType t(sizeof(FailureComparisonRecord));
#define QUADMC_FIELD(f, type) \
  t.insertMember(#f, HOFFSET(FailureComparisonRecord, f), H5::PredType::type)
  QUADMC_FIELD(n, NATIVE_UINT64);
  QUADMC_FIELD(both_failed, NATIVE_UINT64);
  QUADMC_FIELD(variant_only, NATIVE_UINT64);
  QUADMC_FIELD(reference_only, NATIVE_UINT64);
  QUADMC_FIELD(diff, NATIVE_DOUBLE);
  QUADMC_FIELD(ci_lo, NATIVE_DOUBLE);
  QUADMC_FIELD(ci_hi, NATIVE_DOUBLE);
  QUADMC_FIELD(mcnemar_p, NATIVE_DOUBLE);
#undef QUADMC_FIELD
  return t;
}

SummaryRecord to_record(std::uint64_t point, const std::string& metric,
                        const Summary& s) {
  SummaryRecord x{};
  x.point = point;
  x.metric = metric.c_str();
  x.n_ok = s.n;
  x.mean = s.mean;
  x.std = s.std;
  x.min = s.min;
  x.p05 = s.p05;
  x.p25 = s.p25;
  x.p50 = s.p50;
  x.p75 = s.p75;
  x.p95 = s.p95;
  x.p99 = s.p99;
  x.max = s.max;
  x.mean_ci_lo = s.mean_ci_lo;
  x.mean_ci_hi = s.mean_ci_hi;
  return x;
}

Summary from_record(const SummaryRecord& r) {
  Summary x;
  x.n = static_cast<std::size_t>(r.n_ok);
  x.mean = r.mean;
  x.std = r.std;
  x.min = r.min;
  x.p05 = r.p05;
  x.p25 = r.p25;
  x.p50 = r.p50;
  x.p75 = r.p75;
  x.p95 = r.p95;
  x.p99 = r.p99;
  x.max = r.max;
  x.mean_ci_lo = r.mean_ci_lo;
  x.mean_ci_hi = r.mean_ci_hi;
  return x;
}

SummaryRecord from_legacy(const LegacySummaryRecord& r) {
  return {r.point, nullptr, r.n_ok, r.mean, r.std, r.min,        r.p05,       r.p25,
          r.p50,   r.p75,   r.p95,  r.p99,  r.max, r.mean_ci_lo, r.mean_ci_hi};
}

ComparisonRecord to_record(const PairedComparison& c, const WorstRankComparison& all) {
  return {c.n,   c.median_diff, c.ci_lo,   c.ci_hi,   c.win_rate,   c.wilcoxon_p,
          all.n, all.shift,     all.ci_lo, all.ci_hi, all.win_rate, all.wilcoxon_p};
}

WorstRankComparison worst_rank_from_record(const ComparisonRecord& r) {
  return {static_cast<std::size_t>(r.n_all),
          r.hl_shift,
          r.hl_ci_lo,
          r.hl_ci_hi,
          r.win_rate_all,
          r.worst_rank_p};
}

FailureComparisonRecord to_record(const PairedRateDifference& d) {
  return {d.n,    d.both_failed, d.variant_only, d.reference_only,
          d.diff, d.ci_lo,       d.ci_hi,        d.mcnemar_p};
}

PairedRateDifference from_record(const FailureComparisonRecord& r) {
  return {static_cast<std::size_t>(r.n),
          static_cast<std::size_t>(r.both_failed),
          static_cast<std::size_t>(r.variant_only),
          static_cast<std::size_t>(r.reference_only),
          r.diff,
          r.ci_lo,
          r.ci_hi,
          r.mcnemar_p};
}

PairedComparison from_record(const ComparisonRecord& r) {
  return {static_cast<std::size_t>(r.n),
          r.median_diff,
          r.ci_lo,
          r.ci_hi,
          r.win_rate,
          r.wilcoxon_p};
}

}  // namespace quadmc
