#include "quadmc/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace quadmc {

const std::vector<std::string>& trajectory_names() {
  static const std::vector<std::string> n{"hover", "figure8", "circle", "lee2010"};
  return n;
}

std::string trajectory_name(TrajectoryKind k) {
  return trajectory_names()[static_cast<int>(k)];
}

void TrajectoryParams::validate() const {
  auto pos = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0.0)) {
      std::ostringstream os;
      os << "reference." << key << " = " << v << " violates " << key << " > 0";
      throw std::invalid_argument(os.str());
    }
  };
  auto fin = [](double v, const char* key) {
    if (!std::isfinite(v)) {
      std::ostringstream os;
      os << "reference." << key << " = " << v << " must be finite";
      throw std::invalid_argument(os.str());
    }
  };
  fin(climb_m, "climb");
  pos(climb_tau_s, "climb_tau");
  fin(ax_m, "ax");
  fin(ay_m, "ay");
  pos(px_s, "px");
  pos(py_s, "py");
  fin(t0_s, "t0");
  fin(yaw_rad, "yaw");
  fin(yaw_rate_rad_s, "yaw_rate");
}

ReferencePoint evaluate_trajectory(const TrajectoryParams& tp, double t) {
  ReferencePoint r;
  r.yaw = tp.yaw_rad + tp.yaw_rate_rad_s * t;
  r.yaw_rate = tp.yaw_rate_rad_s;
  if (tp.kind == TrajectoryKind::kLee2010) {
    constexpr double kPi = std::numbers::pi;
    const double s = std::sin(kPi * t), c = std::cos(kPi * t);
    r.p = {0.4 * t, 0.4 * s, 0.6 * c};
    r.v = {0.4, 0.4 * kPi * c, -0.6 * kPi * s};
    r.a = {0.0, -0.4 * kPi * kPi * s, -0.6 * kPi * kPi * c};
    constexpr double kPi3 = kPi * kPi * kPi, kPi4 = kPi3 * kPi;
    r.j = {0.0, -0.4 * kPi3 * c, 0.6 * kPi3 * s};
    r.s = {0.0, 0.4 * kPi4 * s, 0.6 * kPi4 * c};
    return r;
  }
  // Climb: z = -h (1 - exp(-t/tau)).
  const double e = std::exp(-t / tp.climb_tau_s);
  const double h = tp.climb_m, tau = tp.climb_tau_s;
  r.p.z() = -h * (1.0 - e);
  r.v.z() = -h / tau * e;
  r.a.z() = h / (tau * tau) * e;
  r.j.z() = -h / (tau * tau * tau) * e;
  r.s.z() = h / (tau * tau * tau * tau) * e;
  if (tp.kind == TrajectoryKind::kHover || t < tp.t0_s) return r;
  const double s = t - tp.t0_s;
  constexpr double k2Pi = 2.0 * std::numbers::pi;
  if (tp.kind == TrajectoryKind::kFigure8) {
    const double wx = k2Pi / tp.px_s, wy = k2Pi / tp.py_s;
    r.p.x() = tp.ax_m * std::sin(wx * s);
    r.v.x() = tp.ax_m * wx * std::cos(wx * s);
    r.a.x() = -tp.ax_m * wx * wx * std::sin(wx * s);
    r.j.x() = -tp.ax_m * wx * wx * wx * std::cos(wx * s);
    r.s.x() = tp.ax_m * wx * wx * wx * wx * std::sin(wx * s);
    r.p.y() = tp.ay_m * std::sin(wy * s);
    r.v.y() = tp.ay_m * wy * std::cos(wy * s);
    r.a.y() = -tp.ay_m * wy * wy * std::sin(wy * s);
    r.j.y() = -tp.ay_m * wy * wy * wy * std::cos(wy * s);
    r.s.y() = tp.ay_m * wy * wy * wy * wy * std::sin(wy * s);
  } else {  // circle of radius ax, starting at the origin, centre (-ax, 0)
    const double w = k2Pi / tp.px_s, R = tp.ax_m;
    r.p.x() = R * (std::cos(w * s) - 1.0);
    r.p.y() = R * std::sin(w * s);
    r.v.x() = -R * w * std::sin(w * s);
    r.v.y() = R * w * std::cos(w * s);
    r.a.x() = -R * w * w * std::cos(w * s);
    r.a.y() = -R * w * w * std::sin(w * s);
    r.j.x() = R * w * w * w * std::sin(w * s);
    r.j.y() = -R * w * w * w * std::cos(w * s);
    r.s.x() = R * w * w * w * w * std::cos(w * s);
    r.s.y() = R * w * w * w * w * std::sin(w * s);
  }
  return r;
}

double max_vertical_acceleration(const TrajectoryParams& tp, double duration_s) {
  double m = -INFINITY;
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / 1e-3)));
  for (int k = 0; k <= n; ++k) {
    const double t = duration_s * k / n;
    m = std::max(m, evaluate_trajectory(tp, t).a.z());
  }
  return m;
}

}  // namespace quadmc
