#include "quadmc/sim/metric.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

namespace {

constexpr MetricInfo kInfo[kMetricCount] = {
    {"pos_rms", 1, "m", "sqrt(mean over samples of |e|^2)", MetricDirection::kLower},
    {"pos_max", 1, "m", "max |e|", MetricDirection::kLower},
    {"pos_tail_max", 1, "m", "max |e| over the last metrics.tail_fraction of the run", MetricDirection::kLower},
    {"yaw_rms", 1, "rad", "RMS of the wrapped yaw error", MetricDirection::kLower},
    {"att_rms", 1, "1", "RMS of |b3 - b3d|", MetricDirection::kLower},
    {"settle_time_s", 1, "s",
     "first time after which |e| stays below metrics.settle_tol_m", MetricDirection::kLower},
    {"thrust_max", 1, "N", "max applied thrust", MetricDirection::kLower},
    {"thrust_mean", 1, "N", "mean applied thrust", MetricDirection::kLower},
    {"torque_max", 1, "N m", "max |tau|_inf (|u| on small plants)", MetricDirection::kLower},
    {"effort_l2", 1, "N^2 m^2 s", "integral of |tau|^2 dt (u^2 on small plants)", MetricDirection::kLower},
    {"thrust_l2", 1, "N^2 s", "integral of (T - m0 g)^2 dt", MetricDirection::kLower},
    {"torque_tv", 1, "N m / s", "sum |tau_k+1 - tau_k|_1 / duration (chattering index)", MetricDirection::kLower},
    {"sat_fraction", 1, "1", "fraction of samples with any rotor clipped (mixer on)", MetricDirection::kLower},
    {"nu_sat_fraction", 1, "1",
     "fraction of samples with sigma3 beyond its linear region", MetricDirection::kLower},
    {"gain_final", 3, "per law", "final K-hat [rad/s^2] (a-hat [1] for abs) per axis", MetricDirection::kLower},
    {"gain_max", 3, "per law", "max K-hat [rad/s^2] (a-hat [1] for abs) per axis", MetricDirection::kLower},
    {"gain_mean", 3, "per law", "mean K-hat [rad/s^2] (a-hat [1] for abs) per axis", MetricDirection::kLower},
    {"r33_min", 1, "1", "min R33 (overturn margin)", MetricDirection::kHigher},
    {"fail_time_s", 1, "s", "time of failure, NaN when ok", MetricDirection::kHigher},
};

constexpr int offset_of(int m) {
  int off = 0;
  for (int i = 0; i < m; ++i) off += kInfo[i].width;
  return off;
}
static_assert(offset_of(kMetricCount) == kMetricSlots, "kMetricSlots out of date");

}  // namespace

const char* direction_name(MetricDirection d) {
  return d == MetricDirection::kHigher ? "higher" : "lower";
}

const MetricInfo& metric_info(Metric m) { return kInfo[static_cast<int>(m)]; }

int metric_offset(Metric m) { return offset_of(static_cast<int>(m)); }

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

}  // namespace quadmc
