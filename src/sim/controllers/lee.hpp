#pragma once
// `lee`: the geometric SE(3) tracking law of Lee, Leok and McClamroch (CDC 2010) as a
// quadrotor controller of the closed-loop skeleton (src/sim/closed_loop.hpp;
// docs/design.md, "Baseline laws"). No controller state: thrust and moment are a
// function of the measured state and the reference (position to snap, yaw to its second
// derivative). Gains [gains.lee]; nominal mass and inertia [nominal].

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "../plants/quadrotor.hpp"
#include "quadmc/control/geometric/lee.hpp"
#include "quadmc/math/rotation.hpp"

namespace quadmc {

struct Lee {
  using Plant = QuadrotorPlant;
  static std::string name() { return "lee"; }
  /// No adapted gain: the gain metrics are NaN.
  static const char* gain_unit() { return "1"; }

  struct Params {
    const LeeGains& gains;
    double m0;
    Eigen::Vector3d J0;
    explicit Params(const Scenario& sc)
        : gains(sc.lee), m0(sc.nominal.mass_kg), J0(sc.nominal.inertia_kgm2) {}
  };
  struct State {};
  struct Output {
    Plant::Command command;
    const char* singular{nullptr};
    geometric::LeeCommand law;
  };
  struct Columns {
    int eur, b3d, psi, eR, eW;
  };

  static State initial_state(const Params&, const Scenario&) { return {}; }
  static void start(const Params&, State&, const Plant::Output&) {}
  static void command(const Params& p, const State&, const Plant::Output& y,
                      Output& out) {
    const geometric::LeeReference r{y.ref.p, y.ref.v,   y.ref.a,        y.ref.j,
                                    y.ref.s, y.ref.yaw, y.ref.yaw_rate, y.ref.yaw_acc};
    out.law = geometric::lee_command(p.gains, p.m0, p.J0, y.p, y.v, y.R, y.w, r);
    out.singular = geometric::singular_message(out.law.desired);
    if (out.singular) return;
    out.command = {out.law.thrust_n, out.law.moment_nm};
  }
  static void observe(const Params&, const State&, const Plant::Output& y,
                      const Output& out, StepObservation& ob) {
    ob.yaw_error = y.yaw_error();
    ob.att_error = (y.R.col(2) - out.law.desired.Rd.col(2)).norm();
    ob.nu_saturated = false;
  }
  static void update(const Params&, State&, const Plant::Output&, const Output&) {}

  static void declare(Trace& tr, const Params&, Columns& c) {
    c.eur = tr.add_column("euler_ref", 3, "rad");
    c.b3d = tr.add_column("b3d", 3, "1");
    c.psi = tr.add_column("attitude_error_psi", 1, "1");
    c.eR = tr.add_column("e_R", 3, "1");
    c.eW = tr.add_column("e_W", 3, "rad/s");
  }
  static void record(Trace& tr, const Columns& c, const Params&, const State&,
                     const Plant::Output&, const Output& out) {
    tr.put(c.eur, rotation_to_euler(out.law.desired.Rd));
    tr.put(c.b3d, Eigen::Vector3d(out.law.desired.Rd.col(2)));
    tr.put(c.psi, out.law.error.psi);
    tr.put(c.eR, out.law.error.eR);
    tr.put(c.eW, out.law.error.eW);
  }
};

}  // namespace quadmc
