#pragma once
// `pid`: a PX4-style cascade as a quadrotor controller of the closed loop
// (src/sim/closed_loop.hpp; docs/design.md, "Baseline laws"), on scalar type S: position
// P -> velocity PID with anti-windup -> thrust vector with tilt limit -> attitude P on
// the quaternion error (reduced attitude first, yaw weighted) -> body-rate PID ->
// torques. All stages run at the control rate; the stages are
// control/px4/px4_cascade.hpp. States: the velocity and rate integrators and the
// low-passed derivatives of the measured velocity and rate.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "../lanes.hpp"
#include "../plants/quadrotor.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/px4/px4_cascade.hpp"
#include "quadmc/math/rotation.hpp"

namespace quadmc {

namespace lanes {
template <>
struct Gather<px4::ThrustLimitsT<double>> {
  template <class S, class G>
  static px4::ThrustLimitsT<S> to(const G& g) {
    using L = px4::ThrustLimitsT<double>;
    return {g([](const L& l) { return l.min_n; }), g([](const L& l) { return l.max_n; }),
            g([](const L& l) { return l.xy_margin_n; }), g([](const L& l) { return l.m0; })};
  }
};
template <>
struct Gather<px4::PidConstantsT<double>> {
  template <class S, class G>
  static px4::PidConstantsT<S> to(const G& g) {
    using C = px4::PidConstantsT<double>;
    px4::PidConstantsT<S> c;
    c.limits = g([](const C& x) -> const auto& { return x.limits; });
    c.torque_max = g([](const C& x) -> const auto& { return x.torque_max; });
    c.alpha_v = g([](const C& x) { return x.alpha_v; });
    c.alpha_w = g([](const C& x) { return x.alpha_w; });
    return c;
  }
};
}  // namespace lanes

struct Pid {
  using Plant = QuadrotorPlant;
  static std::string name() { return "pid"; }
  /// No adapted gain: the gain metrics are NaN.
  static const char* gain_unit() { return "1"; }
  /// Nothing selects code.
  static bool same_batch(const Scenario&, const Scenario&) { return true; }

  /// Thrust limits, torque scale and derivative low-passes of scenario sc.
  static px4::PidConstantsT<double> constants(const Scenario& sc) {
    const PidGains& g = sc.pid;
    const double m0 = sc.nominal.mass_kg;
    const double full = sc.vehicle.thrust_to_weight * m0 * kGravity;  // 4 T_rotor
    const double rotor = full / 4.0;
    px4::PidConstantsT<double> c;
    c.limits = {g.thrust_min * full, g.thrust_max * full, g.thrust_xy_margin * full, m0};
    c.torque_max = {sc.vehicle.arm_m * rotor, sc.vehicle.arm_m * rotor,
                    2.0 * sc.vehicle.yaw_moment_ratio_m * rotor};
    const double two_pi_dt = 2.0 * 3.141592653589793 * sc.dt();
    c.alpha_v = 1.0 - std::exp(-two_pi_dt * g.veld_lp_hz);
    c.alpha_w = 1.0 - std::exp(-two_pi_dt * g.dterm_cutoff_hz);
    return c;
  }

  template <class S>
  struct On {
    using PlantOut = typename Plant::template On<S>::Output;
    using Command = typename Plant::template On<S>::Command;

    struct Params {
      PidGainsT<S> gains;
      px4::PidConstantsT<S> c;
      double dt;
      explicit Params(const Lanes<S>& in)
          : gains(lanes::gather(in, [](const Scenario& s) -> const auto& { return s.pid; })),
            c(lanes::gather(in, [](const Scenario& s) { return Pid::constants(s); })),
            dt(in[0].dt()) {}
    };
    using State = px4::PidStateT<S>;
    struct Output {
      Command command;
      px4::PidStepT<S> step;
    };
    struct Columns {
      int eur, b3d, vsp, wsp, vi, wi;
    };

    static State initial_state(const Params&, const Lanes<S>&) { return {}; }
    static void start(const Params&, State& s, const PlantOut& y) {
      s.v_prev = y.v;
      s.w_prev = y.w;
    }
    static void command(const Params& p, const State& s, const PlantOut& y, Output& out) {
      out.step = px4::pid_step<S>(p.gains, p.c, s, p.dt, y.p, y.v, y.w, y.R, y.ref.p,
                                  y.ref.v, y.ref.a, y.ref.yaw, y.ref.yaw_rate);
      out.command = {out.step.thrust_n, out.step.torque_nm};
    }
    /// No singular condition.
    template <class F>
    static void singular(const Output&, F&&) {}
    static void observe(const Params&, const State&, const PlantOut& y, const Output& out,
                        StepObservationT<S>& ob) {
      ob.yaw_error = y.yaw_error();
      ob.att_error = (y.R.col(2) - out.step.Rd.col(2)).norm();
      ob.nu_saturated = qm::Mask<S>(false);
    }
    static void update(const Params& p, State& s, const PlantOut& y, const Output& out) {
      px4::pid_update<S>(p.gains, p.dt, y.v, y.w, out.step, s);
    }

    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.eur = tr.add_column("euler_ref", 3, "rad");
      c.b3d = tr.add_column("b3d", 3, "1");
      c.vsp = tr.add_column("velocity_sp", 3, "m/s");
      c.wsp = tr.add_column("rate_sp", 3, "rad/s");
      c.vi = tr.add_column("velocity_integral", 3, "m/s^2");
      c.wi = tr.add_column("rate_integral", 3, "1");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State& s,
                       const PlantOut&, const Output& out) {
      tr.put_each(c.eur, [&](int i) { return rotation_to_euler(qm::lane_of(out.step.Rd, i)); });
      tr.put(c.b3d, Vec3<S>(out.step.Rd.col(2)));
      tr.put(c.vsp, out.step.v_sp);
      tr.put(c.wsp, out.step.rate_sp);
      tr.put(c.vi, s.vel_int);
      tr.put(c.wi, s.rate_int);
    }
  };
};

}  // namespace quadmc
