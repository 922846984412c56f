#pragma once
/// @file
/// Reference trajectories of the quadrotor (docs/design.md, "Reference trajectories";
/// dissertation 8.2), analytic in position, velocity and acceleration (inertial NED, z
/// down) and in yaw, with the jerk and snap the geometric law needs (Lee 2010: its
/// desired angular velocity and acceleration follow from them exactly).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace quadmc {

/// Trajectory family.
enum class TrajectoryKind {
  kHover,  ///< x = y = 0, z = -h (1 - exp(-t/tau)) (dissertation's exp(t/10) corrected).
  kFigure8,  ///< Hover climb, then x = Ax sin(2 pi (t-t0)/Px), y = Ay sin(2 pi
             ///< (t-t0)/Py).
  kCircle,   ///< Hover climb, then a horizontal circle of radius Ax, period Px, from t0.
  kLee2010,  ///< Lee et al. 2010: (0.4 t, 0.4 sin(pi t), 0.6 cos(pi t)).
};

/// Names as the config spells them (`hover`, `figure8`, `circle`, `lee2010`).
const std::vector<std::string>& trajectory_names();
std::string trajectory_name(TrajectoryKind k);

/// Parameters of the reference (units in comments).
struct TrajectoryParams {
  TrajectoryKind kind{TrajectoryKind::kHover};
  double climb_m{1.0};         ///< Final climb height h [m] (z_d -> -h).
  double climb_tau_s{10.0};    ///< Climb time constant tau [s].
  double ax_m{1.0};            ///< figure8 x amplitude / circle radius [m].
  double ay_m{1.0};            ///< figure8 y amplitude [m].
  double px_s{300.0};          ///< figure8 x period / circle period [s] (printed: 300).
  double py_s{75.0};           ///< figure8 y period [s] (printed: 75, a 1:4 Lissajous).
  double t0_s{50.0};           ///< Start of the horizontal motion [s].
  double yaw_rad{0.0};         ///< Yaw reference psi_d(0) [rad].
  double yaw_rate_rad_s{0.0};  ///< Constant yaw rate: psi_d = yaw + yaw_rate t [rad/s].
  void validate() const;       ///< Throws std::invalid_argument naming `reference.<key>`.
  bool operator==(const TrajectoryParams&) const = default;
};

/// Reference at one instant.
struct ReferencePoint {
  Eigen::Vector3d p{0.0, 0.0, 0.0};              ///< p_d [m]
  Eigen::Vector3d v{0.0, 0.0, 0.0};              ///< p_d' [m/s]
  Eigen::Vector3d a{0.0, 0.0, 0.0};              ///< p_d'' [m/s^2]
  Eigen::Vector3d j{0.0, 0.0, 0.0};              ///< p_d''' (jerk) [m/s^3]
  Eigen::Vector3d s{0.0, 0.0, 0.0};              ///< p_d'''' (snap) [m/s^4]
  double yaw{0.0}, yaw_rate{0.0}, yaw_acc{0.0};  ///< psi_d [rad] and derivatives
};

/// Evaluates the reference at time t [s]. Pure; inline-cheap (a few exp/sin calls).
ReferencePoint evaluate_trajectory(const TrajectoryParams& tp, double t);

/// Maximum of p_d''_z over [0, duration] (sampled at 1 ms plus the analytic extremes),
/// used by the no-overturn proposition of `quadmc check`.
double max_vertical_acceleration(const TrajectoryParams& tp, double duration_s);

}  // namespace quadmc
