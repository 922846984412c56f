#pragma once
// The dissertation's quadrotor controller as one composed controller of the closed loop
// (src/sim/closed_loop.hpp; docs/design.md, "Controllers"), on scalar type S: a
// translational nested-saturation law TL (teel, rteel) gives thrust and b3d, a
// second-order command filter supplies b3d's reference and two derivatives, and an
// attitude backstepping law AL (bs ... asbs2) gives the torque tau = J0 u. Variant name
// "<TL>+<AL>".

#include <Eigen/Core>
#include <string>

#include "../lanes.hpp"
#include "../plants/quadrotor.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/control/command_filter.hpp"
#include "quadmc/control/translational_law.hpp"

namespace quadmc {

/// Messages of the two singular conditions (status `singular`).
inline constexpr const char* kB3dSingular = "b3d undefined: |g e3 - a_d - nu| = 0";
inline constexpr const char* kGSingular =
    "attitude map G singular (|phi| or |theta| at 90 deg)";

template <class TL, class AL>
struct Cascade {
  using Plant = QuadrotorPlant;
  static std::string name() { return std::string(TL::kName) + "+" + AL::kName; }
  /// Unit of the gain metrics: those of the attitude law's gain.
  static const char* gain_unit() { return AL::kGainUnit; }
  /// Lanes share the settings that select the laws' code.
  static bool same_batch(const Scenario& a, const Scenario& b) {
    return a.translational.saturation == b.translational.saturation &&
           a.translational.switching.kind == b.translational.switching.kind &&
           a.translational.inner_sign == b.translational.inner_sign &&
           a.attitude.switching.kind == b.attitude.switching.kind &&
           a.attitude.model_compensation == b.attitude.model_compensation;
  }

  template <class S>
  struct On {
    using PlantOut = typename Plant::template On<S>::Output;
    using Command = typename Plant::template On<S>::Command;
    using Mask = qm::Mask<S>;

    struct Params {
      NestedSaturationParamsT<S> translational;
      AttitudeGainsT<S> attitude;
      S m0;          ///< nominal mass [kg]
      Vec3<S> J0, a0;  ///< nominal inertia (diagonal) and Coriolis coefficients
      CommandFilterT<S> filter;
      double dt;
      explicit Params(const Lanes<S>& in)
          : translational(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.translational;
            })),
            attitude(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.attitude;
            })),
            m0(lanes::gather(in, [](const Scenario& s) { return s.nominal.mass_kg; })),
            J0(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.nominal.inertia_kgm2;
            })),
            a0(lanes::gather(in, [](const Scenario& s) {
              return coriolis_coefficients(s.nominal.inertia_kgm2);
            })),
            filter(lanes::gather(
                in, [](const Scenario& s) { return CommandFilter(s.filter, s.dt()); })),
            dt(in[0].dt()) {}
    };
    struct State {
      Vec3<S> chi{Vec3<S>::Zero()};  ///< integral of e_p
      typename CommandFilterT<S>::template StateT<S> filter;  ///< b3d filter (x, y)
      Vec3<S> att_chi{Vec3<S>::Zero()};  ///< integral of the attitude e
      Vec3<S> gain;                      ///< attitude law state: K^, a^, K or NaN
    };
    struct Output {
      Command command;
      TranslationalCommand<S> tc;
      Vec2<S> b3d_xy;
      BacksteppingTermsT<S> bt;
    };
    struct Columns {
      int eur, b3d, gain, nu;
    };

    static State initial_state(const Params& p, const Lanes<S>&) {
      State s;
      s.gain = AL::template initial_gain<S>(p.attitude, p.a0);
      return s;
    }
    /// The filter starts at rest on the first commanded b3d.
    static void start(const Params& p, State& s, const PlantOut& y) {
      s.filter.x = translational_command<TL>(p.translational, p.m0, s.chi, y.e_p, y.e_v,
                                             Vec3<S>(y.ref.a.template cast<S>()))
                       .b3d.template head<2>();
    }
    static void command(const Params& p, const State& s, const PlantOut& y, Output& out) {
      out.tc = translational_command<TL>(p.translational, p.m0, s.chi, y.e_p, y.e_v,
                                         Vec3<S>(y.ref.a.template cast<S>()));
      out.b3d_xy = out.tc.b3d.template head<2>();
      const Vec2<S> xdd = p.filter.acceleration(s.filter, out.b3d_xy);
      AttitudeReferenceT<S> aref;
      aref.eta << s.filter.x[0], s.filter.x[1], S(y.ref.yaw);
      aref.eta_dot << s.filter.xd[0], s.filter.xd[1], S(y.ref.yaw_rate);
      aref.eta_ddot << xdd[0], xdd[1], S(y.ref.yaw_acc);
      out.bt = backstepping_terms(y.R, y.w, s.att_chi, aref, p.attitude);
      const Vec3<S> u = AL::command(out.bt, p.attitude, p.a0, s.gain);
      out.command = {out.tc.thrust_n, p.J0.cwiseProduct(u)};
    }
    /// The singular conditions, in the order they are reported.
    template <class F>
    static void singular(const Output& out, F&& fail) {
      fail(out.tc.singular, kB3dSingular);
      fail(out.bt.singular, kGSingular);
    }
    static void observe(const Params&, const State& s, const PlantOut& y,
                        const Output& out, StepObservationT<S>& ob) {
      ob.yaw_error = out.bt.e.z();
      ob.att_error = (y.R.col(2) - out.tc.b3d).norm();
      ob.nu_saturated = out.tc.outer_saturated;
      ob.gain = s.gain;
    }
    static void update(const Params& p, State& s, const PlantOut& y, const Output& out) {
      s.chi += p.dt * y.e_p;
      p.filter.step(s.filter, out.b3d_xy);
      s.att_chi += p.dt * out.bt.e;
      AL::update(s.gain, out.bt, p.attitude, p.dt);
    }

    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.eur = tr.add_column("euler_ref", 3, "rad");
      c.b3d = tr.add_column("b3d", 3, "1");
      c.gain = tr.add_column("gain", 3, AL::kGainUnit);
      c.nu = tr.add_column("nu", 3, "m/s^2");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State& s,
                       const PlantOut& y, const Output& out) {
      tr.put_each(c.eur, [&](int i) {
        const Eigen::Vector2d rp = roll_pitch_of_b3(qm::lane_of(out.tc.b3d, i), y.ref.yaw);
        return Eigen::Vector3d(rp.x(), rp.y(), y.ref.yaw);
      });
      tr.put(c.b3d, out.tc.b3d);
      tr.put(c.gain, s.gain);
      tr.put(c.nu, out.tc.nu);
    }
  };
};

}  // namespace quadmc
