#pragma once
// `pid`: a PX4-style cascade as a quadrotor controller of the closed-loop skeleton
// (src/sim/closed_loop.hpp; docs/design.md, "Baseline laws"): position P -> velocity PID
// with anti-windup -> thrust vector with tilt limit -> attitude P on the quaternion error
// (reduced attitude first, yaw weighted) -> body-rate PID -> torques. All stages run at
// the control rate; the stages are control/px4/px4_cascade.hpp. States: the velocity and
// rate integrators and the low-passed derivatives of the measured velocity and rate.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "../plants/quadrotor.hpp"
#include "quadmc/control/px4/px4_cascade.hpp"
#include "quadmc/math/rotation.hpp"

namespace quadmc {

struct Pid {
  using Plant = QuadrotorPlant;
  static std::string name() { return "pid"; }
  /// No adapted gain: the gain metrics are NaN.
  static const char* gain_unit() { return "1"; }

  struct Params {
    const PidGains& gains;
    px4::ThrustLimits limits;
    Eigen::Vector3d torque_max;  ///< torque of a normalised 1 [N m]: l Tr, l Tr, 2 c Tr
    double dt;
    double alpha;  ///< derivative low-pass: 1 - exp(-2 pi f_c dt)
    explicit Params(const Scenario& sc) : gains(sc.pid), dt(sc.dt()) {
      const double m0 = sc.nominal.mass_kg;
      const double full = sc.vehicle.thrust_to_weight * m0 * kGravity;  // 4 T_rotor
      limits = {gains.thrust_min * full, gains.thrust_max * full,
                gains.thrust_xy_margin * full, m0};
      const double rotor = full / 4.0;
      torque_max = {sc.vehicle.arm_m * rotor, sc.vehicle.arm_m * rotor,
                    2.0 * sc.vehicle.yaw_moment_ratio_m * rotor};
      alpha = 1.0 - std::exp(-2.0 * 3.141592653589793 * gains.dterm_cutoff_hz * dt);
    }
  };
  struct State {
    Eigen::Vector3d vel_int{Eigen::Vector3d::Zero()};   ///< velocity integrator [m/s^2]
    Eigen::Vector3d rate_int{Eigen::Vector3d::Zero()};  ///< rate integrator [1]
    Eigen::Vector3d v_prev, w_prev;                     ///< last measured v, w
    Eigen::Vector3d v_dot{Eigen::Vector3d::Zero()};     ///< low-passed v' [m/s^2]
    Eigen::Vector3d w_dot{Eigen::Vector3d::Zero()};     ///< low-passed w' [rad/s^2]
  };
  struct Output {
    Plant::Command command;
    const char* singular{nullptr};
    Eigen::Vector3d v_sp, integral, v_dot, w_dot, rate_sp;
    px4::VelocityStage vel;
    px4::RateStage rate;
    Eigen::Matrix3d Rd;
  };
  struct Columns {
    int eur, b3d, vsp, wsp, vi, wi;
  };

  static State initial_state(const Params&, const Scenario&) { return {}; }
  static void start(const Params&, State& s, const Plant::Output& y) {
    s.v_prev = y.v;
    s.w_prev = y.w;
  }
  static void command(const Params& p, const State& s, const Plant::Output& y,
                      Output& out) {
    const PidGains& g = p.gains;
    out.v_dot = s.v_dot + p.alpha * ((y.v - s.v_prev) / p.dt - s.v_dot);
    out.w_dot = s.w_dot + p.alpha * ((y.w - s.w_prev) / p.dt - s.w_dot);
    out.integral = s.vel_int;
    out.integral.z() = std::clamp(out.integral.z(), -kGravity, kGravity);
    out.v_sp = px4::position_control(g, y.p, y.ref.p, y.ref.v);
    out.vel = px4::velocity_control(g, p.limits, out.v_sp, y.v, out.v_dot, out.integral,
                                    y.ref.a);
    out.Rd = px4::thrust_to_attitude(out.vel.thrust, y.ref.yaw);
    out.rate_sp = px4::attitude_control(g, y.R, out.Rd, y.ref.yaw_rate);
    out.rate = px4::rate_control(g, out.rate_sp, y.w, out.w_dot, s.rate_int, p.dt);
    out.command = {out.vel.thrust.norm(), p.torque_max.cwiseProduct(out.rate.torque_n)};
    out.singular = nullptr;
  }
  static void observe(const Params&, const State&, const Plant::Output& y,
                      const Output& out, StepObservation& ob) {
    ob.yaw_error = y.yaw_error();
    ob.att_error = (y.R.col(2) - out.Rd.col(2)).norm();
    ob.nu_saturated = false;
  }
  static void update(const Params& p, State& s, const Plant::Output& y,
                     const Output& out) {
    s.vel_int = out.integral + p.gains.vel_i.cwiseProduct(out.vel.int_error) * p.dt;
    s.rate_int = out.rate.integral;
    s.v_prev = y.v;
    s.w_prev = y.w;
    s.v_dot = out.v_dot;
    s.w_dot = out.w_dot;
  }

  static void declare(Trace& tr, const Params&, Columns& c) {
    c.eur = tr.add_column("euler_ref", 3, "rad");
    c.b3d = tr.add_column("b3d", 3, "1");
    c.vsp = tr.add_column("velocity_sp", 3, "m/s");
    c.wsp = tr.add_column("rate_sp", 3, "rad/s");
    c.vi = tr.add_column("velocity_integral", 3, "m/s^2");
    c.wi = tr.add_column("rate_integral", 3, "1");
  }
  static void record(Trace& tr, const Columns& c, const Params&, const State& s,
                     const Plant::Output&, const Output& out) {
    tr.put(c.eur, rotation_to_euler(out.Rd));
    tr.put(c.b3d, Eigen::Vector3d(out.Rd.col(2)));
    tr.put(c.vsp, out.v_sp);
    tr.put(c.wsp, out.rate_sp);
    tr.put(c.vi, s.vel_int);
    tr.put(c.wi, s.rate_int);
  }
};

}  // namespace quadmc
