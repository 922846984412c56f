#pragma once
/// @file
/// Robustness criteria on a study (docs/design.md, "Criteria"): `[criteria]` in the INI
/// (`VARIANT = EXPR, EXPR...`, `*` for every variant) and `--require 'VARIANT: EXPR'`.
/// EXPR is a margin criterion (`failure_rate <= 0.05`, `p95(pos_rms) <= 0.3`, with a
/// failed sample counted as the worst value in the metric's declared direction,
/// MetricInfo::direction) or a paired one against another variant on the same samples,
/// coded as the headline comparison codes them (worst_rank_pairs(): a failed sample is
/// the metric's worst infinity, a never-settled run its duration):
/// `median_diff(METRIC, OTHER) OP x` (median of d = variant - other over the pairs not
/// both failed, percentile-bootstrap 95 % CI) and `win_rate(METRIC, OTHER) OP x` (the
/// headline's win rate: fraction of valid pairs where the variant is better, ties and
/// both-failed pairs 1/2, Wilson 95 % CI), so a failing law cannot win by dropping out.

#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/study/margin.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc {

/// A parsed criterion for one variant.
struct StudyCriterion {
  enum class Kind { kMargin, kMedianDiff, kWinRate };
  Kind kind{Kind::kMargin};
  std::size_t variant{0};  ///< index into plan.variants
  Criterion margin;        ///< kMargin: the statistic; others: metric, op, threshold
  std::size_t other{0};    ///< paired kinds: the variant compared against
  std::string text;        ///< canonical text of the expression
  std::string origin;      ///< "study.ini:12" or "--require"
};

/// The outcome of one criterion at one sweep point.
struct CriterionResult {
  std::string variant;
  std::string text;               ///< canonical expression
  std::uint64_t point{0};         ///< sweep point (0 without a sweep)
  double value{0.0};              ///< the left-hand side
  double ci_lo{NAN}, ci_hi{NAN};  ///< 95 % interval of the value; NaN where none
  std::uint64_t n{0};             ///< samples (pairs) the value is computed from
  bool pass{false};
};

/// Splits an expression list at the commas outside parentheses ("a, f(b, c)" -> 2).
std::vector<std::string> split_criteria(const std::string& text);

/// Parses the config's criteria (`cfg.criteria`) against the plan's variants and plant;
/// throws ConfigError naming the origin, the expression and what is wrong (an unknown
/// variant or metric, a bad operator or number). A criterion on a variant of the plant
/// that the study does not run (study.variants narrowed with --set) is skipped and, with
/// `skipped`, described there.
std::vector<StudyCriterion> parse_study_criteria(
    const StudyPlan& plan, std::vector<std::string>* skipped = nullptr);

/// Evaluates every criterion at every sweep point on complete results, in criterion
/// order then point order. Pure: the bootstrap of median_diff is seeded from the study
/// seed, the criterion's position and the point.
std::vector<CriterionResult> evaluate_criteria(
    const StudyPlan& plan, const std::vector<StudyCriterion>& criteria,
    const StudyResults& results);

/// Number of failed results.
std::size_t count_failed(const std::vector<CriterionResult>& results);

}  // namespace quadmc
