#include "quadmc/control/px4/pid_gains.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quadmc {

template <>
void PidGainsT<double>::validate() const {
  auto fail = [](const std::string& key, double v, const char* what) {
    std::ostringstream os;
    os << "gains.pid." << key << " = " << v << " violates " << what;
    throw std::invalid_argument(os.str());
  };
  auto vec = [&](const Eigen::Vector3d& g, const char* name, bool positive) {
    const char* xs = "xyz";
    for (int i = 0; i < 3; ++i) {
      const bool ok = std::isfinite(g[i]) && (positive ? g[i] > 0.0 : g[i] >= 0.0);
      if (!ok) fail(std::string(name) + "_" + xs[i], g[i], positive ? "> 0" : ">= 0");
    }
  };
  vec(pos_p, "pos_p", true);
  vec(vel_p, "vel_p", true);
  vec(vel_i, "vel_i", false);
  vec(vel_d, "vel_d", false);
  vec(att_p, "att_p", true);
  vec(rate_max, "rate_max", true);
  vec(rate_p, "rate_p", true);
  vec(rate_i, "rate_i", false);
  vec(rate_d, "rate_d", false);
  vec(rate_int_lim, "rate_int_lim", false);
  auto pos = [&](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0.0)) fail(key, v, "> 0");
  };
  pos(vel_max_xy, "vel_max_xy");
  pos(vel_max_up, "vel_max_up");
  pos(vel_max_down, "vel_max_down");
  pos(dterm_cutoff_hz, "dterm_cutoff_hz");
  pos(veld_lp_hz, "veld_lp_hz");
  if (!(std::isfinite(tilt_max_rad) && tilt_max_rad > 0.0 &&
        tilt_max_rad <= 1.5707963267948966))
    fail("tilt_max", tilt_max_rad, "0 < tilt_max <= pi/2");
  if (!(std::isfinite(thrust_min) && thrust_min >= 0.0 && thrust_min < thrust_max))
    fail("thrust_min", thrust_min, "0 <= thrust_min < thrust_max");
  if (!(std::isfinite(thrust_max) && thrust_max > 0.0 && thrust_max <= 1.0))
    fail("thrust_max", thrust_max, "0 < thrust_max <= 1");
  if (!(std::isfinite(thrust_xy_margin) && thrust_xy_margin >= 0.0 &&
        thrust_xy_margin < thrust_max))
    fail("thrust_xy_margin", thrust_xy_margin, "0 <= thrust_xy_margin < thrust_max");
  if (!(std::isfinite(yaw_weight) && yaw_weight > 0.0 && yaw_weight <= 1.0))
    fail("yaw_weight", yaw_weight, "0 < yaw_weight <= 1");
}

}  // namespace quadmc
