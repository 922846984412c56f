#pragma once
/// @file
/// Robustness margins: the largest value of a parameter, within a range, at which a
/// criterion on the study's statistics still holds, found by bisection on the same paired
/// samples at every evaluated value (`quadmc margin`).
///
/// Criteria: `failure_rate OP x` or `STAT(metric) OP x` with STAT one of `pNN` (any
/// percentile 1..99), `median`, `mean`, `min`, `max` and OP one of `<=`, `<`, `>=`, `>`.
/// A failed simulation counts as the worst value for the criterion's direction (+inf for
/// `<`/`<=`, -inf for `>`/`>=`): a law that fails cannot satisfy a metric criterion by
/// dropping out of the statistic.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/study/statistics.hpp"

namespace quadmc {

/// A parsed criterion.
struct Criterion {
  enum class Stat { kFailureRate, kQuantile, kMean, kMin, kMax };
  Stat stat{Stat::kFailureRate};
  double quantile{0.5};  ///< for kQuantile (median = 0.5)
  std::string metric;    ///< metric column (e.g. "pos_tail_max", "gain_final_x")
  std::string op;        ///< "<=", "<", ">=", ">"
  double threshold{0.0};
  std::string text;  ///< canonical text
  /// Whether value v satisfies the comparison.
  bool holds(double v) const;
};

/// A comparison `LHS OP RHS` split at its operator (<=, >=, <, >), both sides trimmed.
struct Comparison {
  std::string lhs, op, rhs;
};
/// Splits `text` (trimmed) into one comparison; false with `why` ("no comparison operator
/// (<=, <, >=, >)", "more than one comparison") when it is not one.
bool split_comparison(const std::string& text, Comparison& out, std::string& why);

/// Parses a criterion for plant p (the metric must be a summary column of p); throws
/// ConfigError naming `where` (the option or key it came from), the text and what is
/// wrong.
Criterion parse_criterion(const std::string& text, PlantKind p,
                          const std::string& where = "--criterion");

/// One evaluation of the criterion at a parameter value.
struct MarginEvaluation {
  double value{0.0};      ///< parameter value
  double statistic{0.0};  ///< the criterion's left-hand side
  bool holds{false};
  std::uint64_t n_run{0};  ///< samples simulated
  std::uint64_t n_failed{0};
  Interval failure_ci;  ///< Wilson 95 % interval of the failure rate
  double failure_rate() const { return n_run ? double(n_failed) / double(n_run) : NAN; }
};

/// The statistic of a criterion over one variant's samples (status and metrics rows).
double criterion_statistic(const Criterion& c, PlantKind p, const std::uint8_t* status,
                           const double* metrics, std::uint64_t n);

/// Outcome of a margin search.
struct MarginResult {
  enum class Outcome { kFound, kHoldsEverywhere, kFailsEverywhere };
  Outcome outcome{Outcome::kFound};
  double margin{NAN};       ///< largest value verified to hold (kFound, kHoldsEverywhere)
  MarginEvaluation lo, hi;  ///< bracket ends: lo holds, hi fails (kFound)
  std::vector<MarginEvaluation> evaluations;  ///< in evaluation order
  /// The search stopped at max_evaluations (or where doubles cannot halve the bracket)
  /// before the bracket was as narrow as the tolerance.
  bool stopped_early{false};
  const char* outcome_name() const;
};

/// Tolerance floor of a margin search relative to the range: a requested tolerance
/// below (hi - lo) * kMarginTolFloor is raised to it.
inline constexpr double kMarginTolFloor = 1e-6;
/// Most evaluations of one margin search (2 ends + bisections).
inline constexpr int kMarginMaxEvaluations = 64;

/// Bisection for the largest x in [lo, hi] where eval(x).holds, assuming the criterion
/// holds below a threshold and fails above it: evaluates both ends first (reporting
/// "holds everywhere" / "fails everywhere" instead of a number), then halves the bracket
/// until its width is <= tol, at most `max_evaluations` evaluations in all, and never
/// past the point where the midpoint equals an end. Preconditions: lo < hi, tol > 0.
MarginResult bisect_margin(const std::function<MarginEvaluation(double)>& eval, double lo,
                           double hi, double tol,
                           int max_evaluations = kMarginMaxEvaluations);

}  // namespace quadmc
