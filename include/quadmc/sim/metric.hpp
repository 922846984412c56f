#pragma once
/// @file
/// Per-simulation metrics (contract names; docs/design.md, "Metrics"): identifiers,
/// their description, the value array of one simulation and the settings of their
/// definitions. Accumulated on the fly by sim/metric_accumulator.hpp.

#include <array>

namespace quadmc {

/// Metric identifiers, in storage order.
enum class Metric : int {
  kPosRms,
  kPosMax,
  kPosTailMax,
  kYawRms,
  kAttRms,
  kSettleTime,
  kThrustMax,
  kThrustMean,
  kTorqueMax,
  kEffortL2,
  kThrustL2,
  kTorqueTv,
  kSatFraction,
  kNuSatFraction,
  kGainFinal,
  kGainMax,
  kGainMean,
  kR33Min,
  kFailTime,
  kCount
};
inline constexpr int kMetricCount = static_cast<int>(Metric::kCount);

/// Which way a metric is better (docs/design.md, "Metrics"). Every comparison, the
/// headline's failure coding (a failed run ranks worst in this direction), `win` ("the
/// variant is better"), `diff` and the paired criteria follow it.
enum class MetricDirection : int {
  kLower,   ///< smaller is better (errors, effort, times, gain growth)
  kHigher,  ///< larger is better (r33_min, the overturn margin)
};

/// "lower" or "higher" (the stored attribute and `quadmc list`'s column).
const char* direction_name(MetricDirection d);

/// Static description of one metric.
struct MetricInfo {
  const char* name;           ///< contract name, e.g. "pos_rms"
  int width;                  ///< 1, or 3 for per-axis metrics (gain_*)
  const char* unit;           ///< unit string (on the quadrotor; see metric_unit() per plant)
  const char* doc;            ///< one-line definition
  MetricDirection direction;  ///< which way is better
};

/// Description of metric m.
const MetricInfo& metric_info(Metric m);
/// Offset of metric m in MetricValues.
int metric_offset(Metric m);

/// Total number of scalar slots (a width-3 metric takes 3).
inline constexpr int kMetricSlots = 25;  // 16 scalar metrics + 3 per-axis metrics x 3
/// All metric values of one simulation (NaN where not applicable or not defined).
using MetricValues = std::array<double, kMetricSlots>;

/// Settings of the metric definitions (`[metrics]`).
struct MetricSettings {
  double tail_fraction{
      0.25};  ///< Tail window of pos_tail_max, fraction of the run (0, 1].
  double settle_tol_m{0.05};  ///< Tolerance of settle_time_s (units of the error).
  void validate() const;      ///< Throws std::invalid_argument naming `metrics.<key>`.
};

}  // namespace quadmc
