#pragma once
/// @file
/// `quadmc diff OLD.h5 NEW.h5` as a library (docs/design.md, "Criteria"): the same study
/// run by two builds (or two gain sets), compared sample by sample. Per (variant,
/// metric): the paired difference NEW - OLD over the samples where both runs succeeded
/// (median with bootstrap 95 % CI, Wilcoxon signed-rank p); per variant: the failure-rate
/// change with Newcombe's paired 95 % interval and the exact McNemar p (as summarize's
/// failure-rate difference). A change is flagged as a regression when it is worse beyond
/// the tolerance with confidence: the CI of the median difference lies above
/// `tolerance * |median(OLD)|` (below its negative for a higher-is-better metric,
/// MetricInfo::direction) and p < alpha; the failure rate's interval lies above
/// `tolerance` and p < alpha. The same rule the other way marks an improvement. A row
/// with no pairs (n = 0) is "n/a".

#include <cstdint>
#include <string>
#include <vector>

namespace quadmc {

/// The options of `quadmc diff`.
struct DiffRequest {
  std::string old_path, new_path;
  std::vector<std::string> metrics;  ///< summary columns; default pos_rms, pos_tail_max
  double alpha{0.05};                ///< significance level of the Wilcoxon test
  double tolerance{0.0};  ///< relative for metrics (of |median OLD|), absolute for rates
  bool allow_config_change{false};  ///< compare studies whose configs differ
};

/// One compared quantity.
struct DiffRow {
  std::string variant;
  std::string quantity;  ///< metric column or "failure_rate"
  std::uint64_t point{0};
  std::uint64_t n{0};                 ///< pairs used (metrics: both ok; rates: both run)
  double old_value{0}, new_value{0};  ///< medians over their ok samples, or rates
  double change{0};                   ///< median of NEW - OLD, or the rate change
  double ci_lo{0}, ci_hi{0};
  double p{1};  ///< Wilcoxon p (metrics), McNemar exact p (rates)
  bool flagged{false};   ///< worse beyond the tolerance with confidence (exit 5)
  bool improved{false};  ///< better beyond the tolerance with confidence (not a failure)
};

/// The comparison. `config_note` says how the configs differ ("" when equal).
struct DiffReport {
  std::vector<DiffRow> rows;
  std::string config_note;
  std::string study;
  std::size_t flagged() const;
};

/// Compares; throws ConfigError when the files are not two complete runs of one study
/// (a different config names the first differing line unless allow_config_change; a
/// different sample count, seed, sampler, variants or sweep is always refused) or a
/// metric is unknown.
DiffReport diff_studies(const DiffRequest& request);

}  // namespace quadmc
