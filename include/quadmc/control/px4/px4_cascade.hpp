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
/// Pure functions, templates on the scalar type S (double; a batch type holding several
/// samples in the batched engine, whose lanes give the double's bits: PX4's branches are
/// per-lane selections, math/quaternion.hpp gives Eigen's quaternion arithmetic). The
/// controllers (src/sim/controllers/pid.hpp, the batched PidLaw) hold the states.

#include <Eigen/Core>

#include "quadmc/control/px4/pid_gains.hpp"
#include "quadmc/math/quaternion.hpp"
#include "quadmc/math/scalar.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc::px4 {

/// std::clamp(v, lo, hi) per lane.
template <class S>
inline S clamp(const S& v, const S& lo, const S& hi) {
  return qm::select(v < lo, lo, qm::select(hi < v, hi, v));
}

/// v0 + v1 limited to |.| <= max, v0 having priority (PX4 ControlMath::constrainXY).
template <class S>
inline Vec2<S> constrain_xy(const Vec2<S>& v0, const Vec2<S>& v1, const S& max) {
  const Vec2<S> sum = v0 + v1;
  qm::FirstCase<S, Vec2<S>> r(sum);
  r.when(sum.norm() <= max, [&] { return sum; });
  if (!r.open()) return r.value();  // within the limit (in every lane)
  const S n0 = v0.norm();
  const auto along_v0 = [&] { return Vec2<S>(normalized(v0) * max); };
  return r.when(n0 >= max, along_v0)
      .when((v1 - v0).norm() < 0.001, along_v0)
      .when(n0 < 0.001, [&] { return Vec2<S>(normalized(v1) * max); })
      .otherwise([&] {
        const Vec2<S> u1 = normalized(v1);
        const S m = u1.dot(v0), c = v0.dot(v0) - max * max;
        return Vec2<S>(v0 + u1 * (-m + qm::sqrt(m * m - c)));
      });
}

/// Rotates the unit vector `body` toward e3 until their angle is <= max_angle (PX4
/// ControlMath::limitTilt with world = e3).
template <class S>
inline Vec3<S> limit_tilt(const Vec3<S>& body, const S& max_angle) {
  const Vec3<S> world(S(0.0), S(0.0), S(1.0));
  const S dot = clamp(body.dot(world), S(-1.0), S(1.0));
  const S angle = qm::min(qm::acos(dot), max_angle);
  Vec3<S> rejection = body - dot * world;
  rejection.x() =
      qm::select(rejection.squaredNorm() < 1.1920929e-07, S(1.0), rejection.x());
  return qm::cos(angle) * world + qm::sin(angle) * normalized(rejection);
}

/// Velocity setpoint of the position P stage [m/s]; pd, vd: the reference's.
template <class S>
inline Vec3<S> position_control(const PidGainsT<S>& g, const Vec3<S>& p,
                                const Eigen::Vector3d& pd, const Eigen::Vector3d& vd) {
  const Vec3<S> from_position = g.pos_p.cwiseProduct(pd.cast<S>() - p);
  const Vec2<S> vd_xy = vd.head<2>().cast<S>();
  Vec3<S> v_sp;
  v_sp.template head<2>() =
      constrain_xy<S>(from_position.template head<2>(), vd_xy, g.vel_max_xy);
  v_sp.z() = clamp(S(vd.z() + from_position.z()), S(-g.vel_max_up), g.vel_max_down);
  return v_sp;
}

/// Thrust limits of the cascade [N].
template <class S = double>
struct ThrustLimitsT {
  S min_n, max_n, xy_margin_n;
  S m0;  ///< nominal mass [kg]
};
using ThrustLimits = ThrustLimitsT<double>;

/// Output of the velocity stage.
template <class S = double>
struct VelocityStageT {
  Vec3<S> thrust;     ///< F [N] (NED), -T b3d
  Vec3<S> acc_sp;     ///< a_sp [m/s^2] before the thrust stage
  Vec3<S> int_error;  ///< the error the integrator integrates (after anti-windup)
};
using VelocityStage = VelocityStageT<double>;

/// Velocity PID, thrust vector, limits and anti-windup. `integral` already has
/// |I_z| <= g; `vel_dot`: low-passed derivative of the measured velocity; acc_ff: the
/// reference's acceleration.
template <class S>
inline VelocityStageT<S> velocity_control(const PidGainsT<S>& g,
                                          const ThrustLimitsT<S>& lim,
                                          const Vec3<S>& v_sp, const Vec3<S>& v,
                                          const Vec3<S>& vel_dot, const Vec3<S>& integral,
                                          const Eigen::Vector3d& acc_ff) {
  VelocityStageT<S> s;
  Vec3<S> ve = v_sp - v;
  s.acc_sp = acc_ff.cast<S>() + g.vel_p.cwiseProduct(ve) + integral -
             g.vel_d.cwiseProduct(vel_dot);
  // Thrust direction from the horizontal acceleration (decoupled from the vertical).
  Vec3<S> b3 = normalized(Vec3<S>(-s.acc_sp.x(), -s.acc_sp.y(), S(kGravity)));
  b3 = limit_tilt(b3, g.tilt_max_rad);
  const S thrust_ned_z = lim.m0 * (s.acc_sp.z() - kGravity);
  const S collective = qm::min(S(thrust_ned_z / b3.z()), S(-lim.min_n));
  s.thrust = b3 * collective;
  // Vertical anti-windup: stop integrating into a thrust limit.
  ve.z() = qm::select((s.thrust.z() >= -lim.min_n && ve.z() >= 0.0) ||
                          (s.thrust.z() <= -lim.max_n && ve.z() <= 0.0),
                      S(0.0), ve.z());
  // Vertical priority, keeping a horizontal margin.
  const S xy_norm = s.thrust.template head<2>().norm();
  const S allocated_xy = qm::min(xy_norm, lim.xy_margin_n);
  const S z_max2 = lim.max_n * lim.max_n - allocated_xy * allocated_xy;
  s.thrust.z() = qm::max(s.thrust.z(), S(-qm::sqrt(z_max2)));
  const S xy_max2 = lim.max_n * lim.max_n - s.thrust.z() * s.thrust.z();
  const S xy_max = qm::select_lazy(
      xy_max2 > 0.0, [&] { return qm::sqrt(xy_max2); }, [] { return S(0.0); });
  const auto scale = xy_norm > xy_max;
  if (qm::any(scale)) {
    const S f = xy_max / xy_norm;
    for (int i = 0; i < 2; ++i)
      s.thrust[i] = qm::select(scale, S(s.thrust[i] * f), s.thrust[i]);
  }
  // Horizontal tracking anti-windup on the acceleration the thrust cannot produce.
  const Vec2<S> produced = s.thrust.template head<2>() / lim.m0;
  const Vec2<S> wanted = s.acc_sp.template head<2>();
  const Vec2<S> limited =
      qm::select(wanted.squaredNorm() > produced.squaredNorm(), produced, wanted);
  ve.template head<2>() -= (2.0 / g.vel_p.x()) * (wanted - limited);
  s.int_error = ve;
  return s;
}

/// Desired attitude from the thrust vector and the yaw setpoint [rad] (PX4
/// bodyzToAttitude): b3d = -F/|F|, b1d in the plane of yaw, nose kept forward when
/// inverted.
template <class S>
inline Mat3<S> thrust_to_attitude(const Vec3<S>& thrust, double yaw) {
  Vec3<S> bz = -thrust;
  const Vec3<S> ez(S(0.0), S(0.0), S(1.0));
  bz = normalized(qm::select(bz.squaredNorm() < 1.1920929e-07, ez, bz));
  const Vec3<S> yc(S(-qm::sin(yaw)), S(qm::cos(yaw)), S(0.0));
  Vec3<S> bx = yc.cross(bz);
  bx = qm::select(bz.z() < 0.0, Vec3<S>(-bx), bx);
  bx = normalized(qm::select(qm::abs(bz.z()) < 1e-6, ez, bx));
  Mat3<S> Rd;
  Rd.col(0) = bx;
  Rd.col(1) = bz.cross(bx);
  Rd.col(2) = bz;
  return Rd;
}

/// The quaternion with non-negative real part of the pair q, -q.
template <class S>
inline QuaternionT<S> canonical(const QuaternionT<S>& q) {
  return qm::select(q.w < 0.0, QuaternionT<S>{-q.w, -q.x, -q.y, -q.z}, q);
}

/// Attitude P (PX4 AttitudeControl::update): rate setpoint [rad/s] of attitude R toward
/// Rd, reduced attitude first and yaw weighted; yaw_rate_ff: psi_d' [rad/s].
template <class S>
inline Vec3<S> attitude_control(const PidGainsT<S>& g, const Mat3<S>& R,
                                const Mat3<S>& Rd, double yaw_rate_ff) {
  const QuaternionT<S> q = quaternion_from_rotation<S>(R),
                       qd_full = quaternion_from_rotation<S>(Rd);
  const Vec3<S> ez = R.col(2), ezd = Rd.col(2);
  const QuaternionT<S> red = quaternion_from_two_vectors<S>(ez, ezd);
  // Thrust exactly opposite: full attitude control.
  const auto opposite = qm::abs(red.x) > 1.0 - 1e-5 || qm::abs(red.y) > 1.0 - 1e-5;
  const QuaternionT<S> qd_red = qm::select(opposite, qd_full, red * q);
  const QuaternionT<S> q_mix = canonical(inverse(qd_red) * qd_full);
  const S w = clamp(q_mix.w, S(-1.0), S(1.0)), z = clamp(q_mix.z, S(-1.0), S(1.0));
  const S zero(0.0);
  const QuaternionT<S> qd =
      qd_red * QuaternionT<S>{qm::cos(S(g.yaw_weight * qm::acos(w))), zero, zero,
                              qm::sin(S(g.yaw_weight * qm::asin(z)))};
  const QuaternionT<S> qe = canonical(inverse(q) * qd);
  Vec3<S> gain = g.att_p;
  gain.z() /= g.yaw_weight;
  Vec3<S> rate_sp = gain.cwiseProduct(2.0 * qe.vec());
  rate_sp += R.transpose().col(2) * yaw_rate_ff;
  for (int i = 0; i < 3; ++i)
    rate_sp[i] = qm::min(qm::max(rate_sp[i], S(-g.rate_max[i])), g.rate_max[i]);
  return rate_sp;
}

/// Output of the rate stage.
template <class S = double>
struct RateStageT {
  Vec3<S> torque_n;  ///< normalised torque, clipped to [-1, 1]
  Vec3<S> integral;  ///< the integrator after this period's update
};
using RateStage = RateStageT<double>;

/// Rate PID on the normalised torque and its integrator update over dt [s].
template <class S>
inline RateStageT<S> rate_control(const PidGainsT<S>& g, const Vec3<S>& rate_sp,
                                  const Vec3<S>& rate, const Vec3<S>& rate_dot,
                                  const Vec3<S>& integral, double dt) {
  RateStageT<S> s;
  const Vec3<S> e = rate_sp - rate;
  const Vec3<S> u = g.rate_p.cwiseProduct(e) + integral - g.rate_d.cwiseProduct(rate_dot);
  constexpr double k400DegS = 400.0 * 3.141592653589793 / 180.0;
  for (int i = 0; i < 3; ++i) {
    s.torque_n[i] = qm::min(qm::max(u[i], S(-1.0)), S(1.0));
    S ei = e[i];
    // Saturated: no further windup in the saturated direction.
    ei = qm::select(u[i] > 1.0, qm::min(ei, S(0.0)), ei);
    ei = qm::select(u[i] < -1.0, qm::max(ei, S(0.0)), ei);
    const S r = ei / k400DegS;
    const S factor = qm::max(S(0.0), S(1.0 - r * r));
    s.integral[i] = clamp(S(integral[i] + factor * g.rate_i[i] * ei * dt),
                          S(-g.rate_int_lim[i]), g.rate_int_lim[i]);
  }
  return s;
}

/// The cascade's states: integrators and the low-passed derivatives of the measured
/// velocity and rate.
template <class S = double>
struct PidStateT {
  Vec3<S> vel_int{Vec3<S>::Zero()};   ///< velocity integrator [m/s^2]
  Vec3<S> rate_int{Vec3<S>::Zero()};  ///< rate integrator [1]
  Vec3<S> v_prev, w_prev;             ///< last measured v [m/s], w [rad/s]
  Vec3<S> v_dot{Vec3<S>::Zero()};     ///< low-passed v' [m/s^2]
  Vec3<S> w_dot{Vec3<S>::Zero()};     ///< low-passed w' [rad/s^2]
};

/// The per-run constants of the cascade besides its gains.
template <class S = double>
struct PidConstantsT {
  ThrustLimitsT<S> limits;
  Vec3<S> torque_max;  ///< torque of a normalised 1 [N m]: l Tr, l Tr, 2 c Tr
  S alpha_v;  ///< velocity-derivative low-pass (MPC_VELD_LP): 1 - exp(-2 pi f_c dt)
  S alpha_w;  ///< rate-derivative low-pass (IMU_DGYRO_CUTOFF): 1 - exp(-2 pi f_c dt)
};

/// Everything one control period computes (the command and what the update and the
/// trace need).
template <class S = double>
struct PidStepT {
  Vec3<S> v_sp, integral, v_dot, w_dot, rate_sp;
  VelocityStageT<S> vel;
  RateStageT<S> rate;
  Mat3<S> Rd;
  S thrust_n;         ///< collective thrust |F| [N]
  Vec3<S> torque_nm;  ///< body torque [N m]
};

/// The cascade at one control period of length dt [s]: plant position p, velocity v,
/// rate w, attitude R; the reference's position pd, velocity vd, acceleration ad, yaw
/// and yaw rate.
template <class S>
inline PidStepT<S> pid_step(const PidGainsT<S>& g, const PidConstantsT<S>& c,
                            const PidStateT<S>& s, double dt, const Vec3<S>& p,
                            const Vec3<S>& v, const Vec3<S>& w, const Mat3<S>& R,
                            const Eigen::Vector3d& pd, const Eigen::Vector3d& vd,
                            const Eigen::Vector3d& ad, double yaw, double yaw_rate) {
  PidStepT<S> o;
  o.v_dot = s.v_dot + c.alpha_v * ((v - s.v_prev) / dt - s.v_dot);
  o.w_dot = s.w_dot + c.alpha_w * ((w - s.w_prev) / dt - s.w_dot);
  o.integral = s.vel_int;
  o.integral.z() = clamp(o.integral.z(), S(-kGravity), S(kGravity));
  o.v_sp = position_control<S>(g, p, pd, vd);
  o.vel = velocity_control<S>(g, c.limits, o.v_sp, v, o.v_dot, o.integral, ad);
  o.Rd = thrust_to_attitude<S>(o.vel.thrust, yaw);
  o.rate_sp = attitude_control<S>(g, R, o.Rd, yaw_rate);
  o.rate = rate_control<S>(g, o.rate_sp, w, o.w_dot, s.rate_int, dt);
  o.thrust_n = o.vel.thrust.norm();
  o.torque_nm = c.torque_max.cwiseProduct(o.rate.torque_n);
  return o;
}

/// The states after the period of step o (measured v, w of that period).
template <class S>
inline void pid_update(const PidGainsT<S>& g, double dt, const Vec3<S>& v,
                       const Vec3<S>& w, const PidStepT<S>& o, PidStateT<S>& s) {
  s.vel_int = o.integral + g.vel_i.cwiseProduct(o.vel.int_error) * dt;
  s.rate_int = o.rate.integral;
  s.v_prev = v;
  s.w_prev = w;
  s.v_dot = o.v_dot;
  s.w_dot = o.w_dot;
}

}  // namespace quadmc::px4
