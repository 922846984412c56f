#pragma once
/// @file
/// The event of a rare-event estimate (`quadmc rare --event`, issue 39; docs/design.md,
/// "Rare events") and the continuous severity whose levels subset simulation climbs.
///
/// Two forms:
/// - `failure`: the run fails (any status that counts in the study's failure rate). Its
///   severity is the *margin-to-failure score* (failure_score()), which is continuous
///   in the parameters before the first failure so that intermediate levels exist, and
///   reaches 1 exactly where the position or overturn check trips: the event is score
///   >= 1. The body-rate and oscillation checks have no continuous term: a run they fail
///   jumps to 1 (counted, but not guiding the levels; quadmc rare warns).
/// - `METRIC OP x` with OP one of `>`, `>=`, `<`, `<=` (e.g. `pos_rms > 0.5`,
///   `r33_min < 0.3`): the severity is the metric (`>`/`>=`) or its negative (`<`/`<=`),
///   the threshold x (or -x). A failed run (and a metric the run leaves undefined) takes
///   the metric's worst value in its declared direction (MetricInfo::direction), as the
///   criteria do: it is in the event when the event asks for bad values (`pos_rms > x`,
///   `r33_min < x`), outside it otherwise.
///
/// An invalid sampled case (a negative mass...) has severity NaN: never in the event
/// (subset simulation counts NaN as -infinity).

#include <cstdint>
#include <string>

#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {

/// A parsed `--event`.
struct RareEvent {
  bool failure{true};    ///< the `failure` form
  MetricColumn column{};  ///< the metric form: its column
  std::string op;        ///< ">", ">=", "<", "<="
  double value{0.0};     ///< the metric form's x
  std::string text;      ///< canonical text ("failure", "pos_rms > 0.5")
  /// Threshold b of the event severity >= b: 1 for `failure`, x for `>=`, -x for `<=`,
  /// and the next double above those for the strict `>` and `<`.
  double threshold() const;
  /// What the severity is, for tables and attributes.
  std::string severity_name() const;
};

/// Parses `failure` or `METRIC OP x` for plant p (METRIC a summary column of p, x a
/// finite number). Throws ConfigError naming `--event`, the text and what is wrong (an
/// unknown metric with the known ones, a missing or unknown operator, a non-finite x).
/// `failure` needs a plant with a failure score (failure_score()): the quadrotor or the
/// integrator examples.
RareEvent parse_rare_event(const std::string& text, PlantKind p);

/// Margin-to-failure score of a run of scenario `sc` (dimensionless): the largest of
///   pos_max / fail.position_m   (the divergence check trips at 1), and
///   1 - r33_min                 (the overturn check, R33 <= 0, trips at 1; when on),
/// the terms whose metric the plant has. A failed run scores at least 1 (+infinity for
/// nonfinite, singular or error, which have no distance), a run that did not fail below
/// 1 (at most the largest double below 1), so {score >= 1} is exactly the failure
/// event. An excluded run (invalid case) scores NaN.
double failure_score(const Scenario& sc, const SimulationResult& r);

/// Severity of a run for event e (see the file comment).
double rare_severity(const RareEvent& e, const Scenario& sc, const SimulationResult& r);

}  // namespace quadmc
