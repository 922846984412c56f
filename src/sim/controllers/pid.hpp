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
    px4::PidConstantsT<double> c;
    double dt;
    explicit Params(const Scenario& sc) : gains(sc.pid), c(constants(sc)), dt(sc.dt()) {}
    /// Thrust limits, torque scale and derivative low-pass of scenario sc.
    static px4::PidConstantsT<double> constants(const Scenario& sc) {
      const PidGains& g = sc.pid;
      const double m0 = sc.nominal.mass_kg;
      const double full = sc.vehicle.thrust_to_weight * m0 * kGravity;  // 4 T_rotor
      const double rotor = full / 4.0;
      px4::PidConstantsT<double> c;
      c.limits = {g.thrust_min * full, g.thrust_max * full, g.thrust_xy_margin * full,
                  m0};
      c.torque_max = {sc.vehicle.arm_m * rotor, sc.vehicle.arm_m * rotor,
                      2.0 * sc.vehicle.yaw_moment_ratio_m * rotor};
      c.alpha = 1.0 - std::exp(-2.0 * 3.141592653589793 * g.dterm_cutoff_hz * sc.dt());
      return c;
    }
  };
  using State = px4::PidStateT<double>;
  struct Output {
    Plant::Command command;
    const char* singular{nullptr};
    px4::PidStepT<double> step;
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
    out.step = px4::pid_step<double>(p.gains, p.c, s, p.dt, y.p, y.v, y.w, y.R, y.ref.p,
                                     y.ref.v, y.ref.a, y.ref.yaw, y.ref.yaw_rate);
    out.command = {out.step.thrust_n, out.step.torque_nm};
    out.singular = nullptr;
  }
  static void observe(const Params&, const State&, const Plant::Output& y,
                      const Output& out, StepObservation& ob) {
    ob.yaw_error = y.yaw_error();
    ob.att_error = (y.R.col(2) - out.step.Rd.col(2)).norm();
    ob.nu_saturated = false;
  }
  static void update(const Params& p, State& s, const Plant::Output& y,
                     const Output& out) {
    px4::pid_update<double>(p.gains, p.dt, y.v, y.w, out.step, s);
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
    tr.put(c.eur, rotation_to_euler(out.step.Rd));
    tr.put(c.b3d, Eigen::Vector3d(out.step.Rd.col(2)));
    tr.put(c.vsp, out.step.v_sp);
    tr.put(c.wsp, out.step.rate_sp);
    tr.put(c.vi, s.vel_int);
    tr.put(c.wi, s.rate_int);
  }
};

}  // namespace quadmc
