#include "quadmc/sim/metrics.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace quadmc {

namespace {

constexpr MetricInfo kInfo[kMetricCount] = {
    {"pos_rms", 1, "m", "sqrt(mean over samples of |e|^2)"},
    {"pos_max", 1, "m", "max |e|"},
    {"pos_tail_max", 1, "m", "max |e| over the last metrics.tail_fraction of the run"},
    {"yaw_rms", 1, "rad", "RMS of the wrapped yaw error"},
    {"att_rms", 1, "1", "RMS of |b3 - b3d|"},
    {"settle_time_s", 1, "s",
     "first time after which |e| stays below metrics.settle_tol_m"},
    {"thrust_max", 1, "N", "max applied thrust"},
    {"thrust_mean", 1, "N", "mean applied thrust"},
    {"torque_max", 1, "N m", "max |tau|_inf (|u| on small plants)"},
    {"effort_l2", 1, "N^2 m^2 s", "integral of |tau|^2 dt (u^2 on small plants)"},
    {"thrust_l2", 1, "N^2 s", "integral of (T - m0 g)^2 dt"},
    {"torque_tv", 1, "N m / s", "sum |tau_k+1 - tau_k|_1 / duration (chattering index)"},
    {"sat_fraction", 1, "1", "fraction of samples with any rotor clipped (mixer on)"},
    {"nu_sat_fraction", 1, "1",
     "fraction of samples with sigma3 beyond its linear region"},
    {"gain_final", 3, "gain", "final K-hat (or a-hat for abs) per axis"},
    {"gain_max", 3, "gain", "max K-hat (or a-hat) per axis"},
    {"gain_mean", 3, "gain", "mean K-hat (or a-hat) per axis"},
    {"r33_min", 1, "1", "min R33 (overturn margin)"},
    {"fail_time_s", 1, "s", "time of failure, NaN when ok"},
};

constexpr int offset_of(int m) {
  int off = 0;
  for (int i = 0; i < m; ++i) off += kInfo[i].width;
  return off;
}
static_assert(offset_of(kMetricCount) == kMetricSlots, "kMetricSlots out of date");

}  // namespace

const MetricInfo& metric_info(Metric m) { return kInfo[static_cast<int>(m)]; }

int metric_offset(Metric m) { return offset_of(static_cast<int>(m)); }

Metric metric_by_name(const std::string& name) {
  for (int i = 0; i < kMetricCount; ++i) {
    if (name == kInfo[i].name) return static_cast<Metric>(i);
  }
  return Metric::kCount;
}

void MetricSettings::validate() const {
  if (!(tail_fraction > 0.0 && tail_fraction <= 1.0)) {
    std::ostringstream os;
    os << "metrics.tail_fraction = " << tail_fraction
       << " violates 0 < tail_fraction <= 1";
    throw std::invalid_argument(os.str());
  }
  if (!(settle_tol_m > 0.0 && std::isfinite(settle_tol_m))) {
    std::ostringstream os;
    os << "metrics.settle_tol_m = " << settle_tol_m << " violates settle_tol_m > 0";
    throw std::invalid_argument(os.str());
  }
}

MetricAccumulator::MetricAccumulator(const MetricSettings& s, double duration_s,
                                     double hover_thrust_n)
    : settings_(s),
      duration_s_(duration_s),
      hover_thrust_n_(hover_thrust_n),
      tail_start_s_((1.0 - s.tail_fraction) * duration_s) {}

void MetricAccumulator::observe(const StepObservation& o) {
  ++n_;
  last_t_ = o.t;
  const double e = o.error;
  sum_e2_ += e * e;
  max_e_ = std::max(max_e_, e);
  // Small tolerance so that the tail window starts on the sample at (1 - f) T.
  if (o.t >= tail_start_s_ - 1e-9) tail_max_e_ = std::max(tail_max_e_, e);
  if (!(e < settings_.settle_tol_m)) {
    last_violation_t_ = o.t;
    violated_last_ = true;
  } else if (violated_last_) {
    next_after_violation_t_ = o.t;
    violated_last_ = false;
  }
  if (!std::isnan(o.yaw_error)) {
    sum_yaw2_ += o.yaw_error * o.yaw_error;
    ++n_yaw_;
  }
  if (!std::isnan(o.att_error)) {
    sum_att2_ += o.att_error * o.att_error;
    ++n_att_;
  }
  if (!std::isnan(o.thrust)) {
    thrust_max_ = std::max(thrust_max_, o.thrust);
    thrust_sum_ += o.thrust;
    ++n_thrust_;
    const double dT = o.thrust - hover_thrust_n_;
    thrust_l2_ += dT * dT * o.interval_s;
  }
  torque_max_ = std::max(torque_max_, o.torque.cwiseAbs().maxCoeff());
  effort_ += o.torque.squaredNorm() * o.interval_s;
  if (n_ > 1) tv_ += (o.torque - prev_torque_).cwiseAbs().sum();
  prev_torque_ = o.torque;
  n_clipped_ += o.rotor_clipped ? 1 : 0;
  n_nu_sat_ += o.nu_saturated ? 1 : 0;
  if (!std::isnan(o.gain.x())) {
    gain_last_ = o.gain;
    for (int i = 0; i < 3; ++i) gain_max_[i] = std::fmax(gain_max_[i], o.gain[i]);
    gain_sum_ += o.gain;
    ++n_gain_;
  }
  if (!std::isnan(o.r33)) r33_min_ = std::min(r33_min_, o.r33);
}

MetricValues MetricAccumulator::finish(Status status, double fail_time_s) const {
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
  const double span = status == Status::kOk ? duration_s_ : last_t_;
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
