#pragma once
// `lee`: the geometric SE(3) tracking law of Lee, Leok and McClamroch (CDC 2010) as a
// quadrotor controller of the closed loop (src/sim/closed_loop.hpp; docs/design.md,
// "Baseline laws"), on scalar type S. No controller state: thrust and moment are a
// function of the measured state and the reference (position to snap, yaw to its second
// derivative). Gains [gains.lee]; nominal mass and inertia [nominal].

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "../lanes.hpp"
#include "../plants/quadrotor.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/geometric/lee.hpp"
#include "quadmc/math/rotation.hpp"

namespace quadmc {

struct Lee {
  using Plant = QuadrotorPlant;
  static std::string name() { return "lee"; }
  /// No adapted gain: the gain metrics are NaN.
  static const char* gain_unit() { return "1"; }
  /// Nothing selects code.
  static bool same_batch(const Scenario&, const Scenario&) { return true; }

  template <class S>
  struct On {
    using PlantOut = typename Plant::template On<S>::Output;
    using Command = typename Plant::template On<S>::Command;

    struct Params {
      LeeGainsT<S> gains;
      S m0;
      Vec3<S> J0;
      explicit Params(const Lanes<S>& in)
          : gains(lanes::gather(in, [](const Scenario& s) -> const auto& { return s.lee; })),
            m0(lanes::gather(in, [](const Scenario& s) { return s.nominal.mass_kg; })),
            J0(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.nominal.inertia_kgm2;
            })) {}
    };
    struct State {};
    struct Output {
      Command command;
      geometric::LeeCommandT<S> law;
    };
    struct Columns {
      int eur, b3d, psi, eR, eW;
    };

    static State initial_state(const Params&, const Lanes<S>&) { return {}; }
    static void start(const Params&, State&, const PlantOut&) {}
    static void command(const Params& p, const State&, const PlantOut& y, Output& out) {
      const geometric::LeeReference r{y.ref.p, y.ref.v,   y.ref.a,        y.ref.j,
                                      y.ref.s, y.ref.yaw, y.ref.yaw_rate, y.ref.yaw_acc};
      out.law = geometric::lee_command<S>(p.gains, p.m0, p.J0, y.p, y.v, y.R, y.w, r);
      out.command = {out.law.thrust_n, out.law.moment_nm};
    }
    template <class F>
    static void singular(const Output& out, F&& fail) {
      fail(out.law.desired.no_thrust, geometric::kLeeNoThrust);
      fail(out.law.desired.parallel, geometric::kLeeParallel);
    }
    static void observe(const Params&, const State&, const PlantOut& y, const Output& out,
                        StepObservationT<S>& ob) {
      ob.yaw_error = y.yaw_error();
      ob.att_error = (y.R.col(2) - out.law.desired.Rd.col(2)).norm();
      ob.nu_saturated = qm::Mask<S>(false);
    }
    static void update(const Params&, State&, const PlantOut&, const Output&) {}

    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.eur = tr.add_column("euler_ref", 3, "rad");
      c.b3d = tr.add_column("b3d", 3, "1");
      c.psi = tr.add_column("attitude_error_psi", 1, "1");
      c.eR = tr.add_column("e_R", 3, "1");
      c.eW = tr.add_column("e_W", 3, "rad/s");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State&,
                       const PlantOut&, const Output& out) {
      tr.put_each(c.eur, [&](int i) {
        return rotation_to_euler(qm::lane_of(out.law.desired.Rd, i));
      });
      tr.put(c.b3d, Vec3<S>(out.law.desired.Rd.col(2)));
      tr.put(c.psi, out.law.error.psi);
      tr.put(c.eR, out.law.error.eR);
      tr.put(c.eW, out.law.error.eW);
    }
  };
};

}  // namespace quadmc
