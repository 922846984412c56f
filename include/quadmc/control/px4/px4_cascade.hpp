#pragma once
/// @file
/// The stages of a PX4-style multicopter cascade (docs/design.md, "Baseline laws"),
/// after PX4's PositionControl, ControlMath, AttitudeControl and RateControl, in
/// physical units (NED, FRD; thrust vector F [N], F = -T b3):
///
///   position P:   v_sp = vd + Kp (pd - p), horizontal norm <= vel_max_xy (the position
///                 term has priority), vertical in [-vel_max_up, vel_max_down]
///   velocity PID: a_sp = ad + Kv (v_sp - v) + I - Kd v'   (v' low-passed difference)
///   thrust:       b3 = normalise(-a_x, -a_y, g), tilt <= tilt_max;
///                 F = b3 min(m0 (a_z - g) / b3_z, -T_min); vertical priority with a
///                 horizontal margin, |F| <= T_max
///   anti-windup:  vertical integration stops while thrust is at a limit and the error
///                 pushes further; horizontal tracking anti-windup (gain 2 / Kv_xy) on
///                 the part of a_sp the thrust could not produce; |I_z| <= g
///   attitude P:   reduced attitude (shortest rotation of b3 to b3d) first, the yaw part
///                 weighted by yaw_weight, rate_sp = Kp (.) 2 qe_vec (yaw gain / weight)
///                 + R^T e3 psi_d', |rate_sp_i| <= rate_max_i
///   rate PID:     tau_n = Kp e + I - Kd w' (normalised), clipped to [-1, 1]; the
///                 integrator freezes in the saturated direction, its gain fades with
///                 the error (1 - (e / 400 deg/s)^2), |I| <= int_lim
///
/// Pure functions; the controller (src/sim/controllers/pid.hpp) holds the states.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "quadmc/control/px4/pid_gains.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc::px4 {

/// v0 + v1 limited to |.| <= max, v0 having priority (PX4 ControlMath::constrainXY).
inline Eigen::Vector2d constrain_xy(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1,
                                    double max) {
  if ((v0 + v1).norm() <= max) return v0 + v1;
  if (v0.norm() >= max) return v0.normalized() * max;
  if ((v1 - v0).norm() < 0.001) return v0.normalized() * max;
  if (v0.norm() < 0.001) return v1.normalized() * max;
  const Eigen::Vector2d u1 = v1.normalized();
  const double m = u1.dot(v0), c = v0.dot(v0) - max * max;
  return v0 + u1 * (-m + std::sqrt(m * m - c));
}

/// Rotates the unit vector `body` toward `world` until their angle is <= max_angle
/// (PX4 ControlMath::limitTilt).
inline Eigen::Vector3d limit_tilt(const Eigen::Vector3d& body,
                                  const Eigen::Vector3d& world, double max_angle) {
  const double dot = std::clamp(body.dot(world), -1.0, 1.0);
  const double angle = std::min(std::acos(dot), max_angle);
  Eigen::Vector3d rejection = body - dot * world;
  if (rejection.squaredNorm() < 1.1920929e-07) rejection.x() = 1.0;
  return std::cos(angle) * world + std::sin(angle) * rejection.normalized();
}

/// Velocity setpoint of the position P stage [m/s].
inline Eigen::Vector3d position_control(const PidGains& g, const Eigen::Vector3d& p,
                                        const Eigen::Vector3d& pd,
                                        const Eigen::Vector3d& vd) {
  const Eigen::Vector3d from_position = g.pos_p.cwiseProduct(pd - p);
  Eigen::Vector3d v_sp;
  v_sp.head<2>() = constrain_xy(from_position.head<2>(), vd.head<2>(), g.vel_max_xy);
  v_sp.z() = std::clamp(vd.z() + from_position.z(), -g.vel_max_up, g.vel_max_down);
  return v_sp;
}

/// Thrust limits of the cascade [N].
struct ThrustLimits {
  double min_n, max_n, xy_margin_n;
  double m0;  ///< nominal mass [kg]
};

/// Output of the velocity stage.
struct VelocityStage {
  Eigen::Vector3d thrust;     ///< F [N] (NED), -T b3d
  Eigen::Vector3d acc_sp;     ///< a_sp [m/s^2] before the thrust stage
  Eigen::Vector3d int_error;  ///< the error the integrator integrates (after anti-windup)
};

/// Velocity PID, thrust vector, limits and anti-windup. `integral` already has
/// |I_z| <= g; `vel_dot`: low-passed derivative of the measured velocity.
inline VelocityStage velocity_control(const PidGains& g, const ThrustLimits& lim,
                                      const Eigen::Vector3d& v_sp,
                                      const Eigen::Vector3d& v,
                                      const Eigen::Vector3d& vel_dot,
                                      const Eigen::Vector3d& integral,
                                      const Eigen::Vector3d& acc_ff) {
  VelocityStage s;
  Eigen::Vector3d ve = v_sp - v;
  s.acc_sp = acc_ff + g.vel_p.cwiseProduct(ve) + integral - g.vel_d.cwiseProduct(vel_dot);
  // Thrust direction from the horizontal acceleration (decoupled from the vertical).
  Eigen::Vector3d b3 =
      Eigen::Vector3d(-s.acc_sp.x(), -s.acc_sp.y(), kGravity).normalized();
  b3 = limit_tilt(b3, Eigen::Vector3d::UnitZ(), g.tilt_max_rad);
  const double thrust_ned_z = lim.m0 * (s.acc_sp.z() - kGravity);
  const double collective = std::min(thrust_ned_z / b3.z(), -lim.min_n);
  s.thrust = b3 * collective;
  // Vertical anti-windup: stop integrating into a thrust limit.
  if ((s.thrust.z() >= -lim.min_n && ve.z() >= 0.0) ||
      (s.thrust.z() <= -lim.max_n && ve.z() <= 0.0))
    ve.z() = 0.0;
  // Vertical priority, keeping a horizontal margin.
  const double xy_norm = s.thrust.head<2>().norm();
  const double allocated_xy = std::min(xy_norm, lim.xy_margin_n);
  const double z_max2 = lim.max_n * lim.max_n - allocated_xy * allocated_xy;
  s.thrust.z() = std::max(s.thrust.z(), -std::sqrt(z_max2));
  const double xy_max2 = lim.max_n * lim.max_n - s.thrust.z() * s.thrust.z();
  const double xy_max = xy_max2 > 0.0 ? std::sqrt(xy_max2) : 0.0;
  if (xy_norm > xy_max) s.thrust.head<2>() *= xy_max / xy_norm;
  // Horizontal tracking anti-windup on the acceleration the thrust cannot produce.
  const Eigen::Vector2d produced = s.thrust.head<2>() / lim.m0;
  const Eigen::Vector2d wanted = s.acc_sp.head<2>();
  const Eigen::Vector2d limited =
      wanted.squaredNorm() > produced.squaredNorm() ? produced : wanted;
  ve.head<2>() -= (2.0 / g.vel_p.x()) * (wanted - limited);
  s.int_error = ve;
  return s;
}

/// Desired attitude from the thrust vector and the yaw setpoint (PX4 bodyzToAttitude):
/// b3d = -F/|F|, b1d in the plane of yaw, nose kept forward when inverted.
inline Eigen::Matrix3d thrust_to_attitude(const Eigen::Vector3d& thrust, double yaw) {
  Eigen::Vector3d bz = -thrust;
  if (bz.squaredNorm() < 1.1920929e-07) bz = Eigen::Vector3d::UnitZ();
  bz.normalize();
  const Eigen::Vector3d yc(-std::sin(yaw), std::cos(yaw), 0.0);
  Eigen::Vector3d bx = yc.cross(bz);
  if (bz.z() < 0.0) bx = -bx;
  if (std::abs(bz.z()) < 1e-6) bx = Eigen::Vector3d::UnitZ();
  bx.normalize();
  Eigen::Matrix3d Rd;
  Rd << bx, bz.cross(bx), bz;
  return Rd;
}

/// The quaternion with non-negative real part of the pair q, -q.
inline Eigen::Quaterniond canonical(const Eigen::Quaterniond& q) {
  return q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

/// Attitude P (PX4 AttitudeControl::update): rate setpoint [rad/s] of attitude R toward
/// Rd, reduced attitude first and yaw weighted; yaw_rate_ff: psi_d' [rad/s].
inline Eigen::Vector3d attitude_control(const PidGains& g, const Eigen::Matrix3d& R,
                                        const Eigen::Matrix3d& Rd, double yaw_rate_ff) {
  const Eigen::Quaterniond q(R), qd_full(Rd);
  const Eigen::Vector3d ez = R.col(2), ezd = Rd.col(2);
  Eigen::Quaterniond qd_red = Eigen::Quaterniond::FromTwoVectors(ez, ezd);
  if (std::abs(qd_red.x()) > 1.0 - 1e-5 || std::abs(qd_red.y()) > 1.0 - 1e-5)
    qd_red = qd_full;  // thrust exactly opposite: full attitude control
  else
    qd_red = qd_red * q;
  Eigen::Quaterniond q_mix = canonical(qd_red.inverse() * qd_full);
  const double w = std::clamp(q_mix.w(), -1.0, 1.0), z = std::clamp(q_mix.z(), -1.0, 1.0);
  const Eigen::Quaterniond qd =
      qd_red * Eigen::Quaterniond(std::cos(g.yaw_weight * std::acos(w)), 0.0, 0.0,
                                  std::sin(g.yaw_weight * std::asin(z)));
  const Eigen::Quaterniond qe = canonical(q.inverse() * qd);
  Eigen::Vector3d gain = g.att_p;
  gain.z() /= g.yaw_weight;
  Eigen::Vector3d rate_sp = gain.cwiseProduct(2.0 * qe.vec());
  rate_sp += R.transpose().col(2) * yaw_rate_ff;
  return rate_sp.cwiseMax(-g.rate_max).cwiseMin(g.rate_max);
}

/// Output of the rate stage.
struct RateStage {
  Eigen::Vector3d torque_n;  ///< normalised torque, clipped to [-1, 1]
  Eigen::Vector3d integral;  ///< the integrator after this period's update
};

/// Rate PID on the normalised torque and its integrator update over dt.
inline RateStage rate_control(const PidGains& g, const Eigen::Vector3d& rate_sp,
                              const Eigen::Vector3d& rate,
                              const Eigen::Vector3d& rate_dot,
                              const Eigen::Vector3d& integral, double dt) {
  RateStage s;
  const Eigen::Vector3d e = rate_sp - rate;
  const Eigen::Vector3d u =
      g.rate_p.cwiseProduct(e) + integral - g.rate_d.cwiseProduct(rate_dot);
  s.torque_n = u.cwiseMax(-1.0).cwiseMin(1.0);
  constexpr double k400DegS = 400.0 * 3.141592653589793 / 180.0;
  for (int i = 0; i < 3; ++i) {
    double ei = e[i];
    if (u[i] > 1.0) ei = std::min(ei, 0.0);   // saturated positive: no further windup
    if (u[i] < -1.0) ei = std::max(ei, 0.0);  // saturated negative
    const double r = ei / k400DegS;
    const double factor = std::max(0.0, 1.0 - r * r);
    s.integral[i] = std::clamp(integral[i] + factor * g.rate_i[i] * ei * dt,
                               -g.rate_int_lim[i], g.rate_int_lim[i]);
  }
  return s;
}

}  // namespace quadmc::px4
