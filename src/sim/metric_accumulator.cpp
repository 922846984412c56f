#include "quadmc/sim/metric_accumulator.hpp"

#include <cmath>

namespace quadmc {

template <>
MetricValues MetricAccumulatorT<double>::finish(Status status, double fail_time_s,
                                                double duration_s) const {
  MetricValues v;
  v.fill(NAN);
  auto set = [&](Metric m, double x) { v[metric_offset(m)] = x; };
  auto set3 = [&](Metric m, const Eigen::Vector3d& x) {
    for (int i = 0; i < 3; ++i) v[metric_offset(m) + i] = x[i];
  };
  if (n_ == 0) return v;
  const double n = static_cast<double>(n_);
  set(Metric::kPosRms, std::sqrt(sum_e2_ / n));
  set(Metric::kPosMax, max_e_);
  set(Metric::kPosTailMax,
      (status == Status::kOk || last_t_ >= tail_start_s_ - 1e-9) ? tail_max_e_ : NAN);
  if (n_yaw_ > 0) set(Metric::kYawRms, std::sqrt(sum_yaw2_ / n_yaw_));
  if (n_att_ > 0) set(Metric::kAttRms, std::sqrt(sum_att2_ / n_att_));
  double settle = NAN;
  if (status == Status::kOk) {
    if (last_violation_t_ < 0.0) {
      settle = 0.0;
    } else if (!violated_last_) {
      settle = next_after_violation_t_;
    }
  }
  set(Metric::kSettleTime, settle);
  if (n_thrust_ > 0) {
    set(Metric::kThrustMax, thrust_max_);
    set(Metric::kThrustMean, thrust_sum_ / n_thrust_);
    set(Metric::kThrustL2, thrust_l2_);
  }
  set(Metric::kTorqueMax, torque_max_);
  set(Metric::kEffortL2, effort_);
  const double span = status == Status::kOk ? duration_s : last_t_;
  set(Metric::kTorqueTv, span > 0.0 ? tv_ / span : 0.0);
  set(Metric::kSatFraction, n_clipped_ / n);
  set(Metric::kNuSatFraction, n_nu_sat_ / n);
  if (n_gain_ > 0) {
    set3(Metric::kGainFinal, gain_last_);
    Eigen::Vector3d gmax = gain_max_;
    for (int i = 0; i < 3; ++i) gmax[i] = std::isnan(gain_last_[i]) ? NAN : gmax[i];
    set3(Metric::kGainMax, gmax);
    set3(Metric::kGainMean, gain_sum_ / static_cast<double>(n_gain_));
  }
  if (std::isfinite(r33_min_)) set(Metric::kR33Min, r33_min_);
  set(Metric::kFailTime, status == Status::kOk ? NAN : fail_time_s);
  return v;
}

}  // namespace quadmc
