#pragma once
/// @file
/// Per-simulation metrics (contract names, DESIGN section 9), accumulated on the fly in
/// O(1) memory: nothing grows with the number of time steps.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "quadmc/sim/status.hpp"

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

/// Static description of one metric.
struct MetricInfo {
  const char* name;  ///< contract name, e.g. "pos_rms"
  int width;         ///< 1, or 3 for per-axis metrics (gain_*)
  const char* unit;  ///< unit string
  const char* doc;   ///< one-line definition
};

/// Description of metric m.
const MetricInfo& metric_info(Metric m);
/// Offset of metric m in MetricValues.
int metric_offset(Metric m);
/// Metric by contract name; returns Metric::kCount when unknown.
Metric metric_by_name(const std::string& name);

/// Total number of scalar slots (a width-3 metric takes 3).
inline constexpr int kMetricSlots = 25;  // 16 scalar metrics + 3 per-axis metrics x 3
/// All metric values of one simulation (NaN where not applicable or not defined).
using MetricValues = std::array<double, kMetricSlots>;

/// Settings of the metric definitions.
struct MetricSettings {
  double tail_fraction{
      0.25};  ///< Tail window of pos_tail_max, fraction of the run (0, 1].
  double settle_tol_m{0.05};  ///< Tolerance of settle_time_s (units of the error).
  void validate() const;      ///< Throws std::invalid_argument naming `metrics.<key>`.
};

/// What the closed loop observes at one control sample.
struct StepObservation {
  double t{0.0};           ///< time [s]
  double interval_s{0.0};  ///< weight of this sample in integrals (dt, 0 at the end)
  double error{0.0};       ///< tracking-error norm (|e_p| [m] on the quadrotor)
  double yaw_error{NAN};   ///< psi - psi_d wrapped [rad]
  double att_error{NAN};   ///< |b3 - b3d|
  double thrust{NAN};      ///< applied thrust [N]
  Eigen::Vector3d torque{0.0, 0.0, 0.0};  ///< applied torque [N m] (u on small plants)
  bool rotor_clipped{false};              ///< any rotor clipped by the mixer
  bool nu_saturated{false};               ///< outer saturation beyond its linear region
  Eigen::Vector3d gain{NAN, NAN, NAN};    ///< K-hat or a-hat per axis
  double r33{NAN};                        ///< R33 of the attitude
};

/// Streaming accumulator of MetricValues.
class MetricAccumulator {
 public:
  /// duration_s: planned run length; hover_thrust_n: m0 g for thrust_l2.
  MetricAccumulator(const MetricSettings& s, double duration_s, double hover_thrust_n);
  /// Adds one control sample. Allocation free.
  void observe(const StepObservation& o);
  /// Final values; fail_time_s is NaN for status ok.
  MetricValues finish(Status status, double fail_time_s) const;

 private:
  MetricSettings settings_;
  double duration_s_, hover_thrust_n_, tail_start_s_;
  long n_{0};
  double sum_e2_{0}, max_e_{0}, tail_max_e_{0}, sum_yaw2_{0}, sum_att2_{0};
  long n_yaw_{0}, n_att_{0};
  double last_violation_t_{-1.0}, next_after_violation_t_{0.0};
  bool violated_last_{false};
  double thrust_max_{-INFINITY}, thrust_sum_{0};
  long n_thrust_{0};
  double torque_max_{0}, effort_{0}, thrust_l2_{0}, tv_{0};
  Eigen::Vector3d prev_torque_{0, 0, 0};
  long n_clipped_{0}, n_nu_sat_{0};
  Eigen::Vector3d gain_last_{NAN, NAN, NAN}, gain_max_{-INFINITY, -INFINITY, -INFINITY},
      gain_sum_{0, 0, 0};
  long n_gain_{0};
  double r33_min_{INFINITY};
  double last_t_{0.0};
};

}  // namespace quadmc
