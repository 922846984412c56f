#pragma once
// The dissertation's quadrotor controller as one composed controller of the closed-loop
// skeleton (src/sim/closed_loop.hpp; docs/design.md, "Controllers"): a translational
// nested-saturation law TL (teel, rteel) gives thrust and b3d, a second-order command
// filter supplies b3d's reference and two derivatives, and an attitude backstepping law
// AL (bs ... asbs2) gives the torque tau = J0 u. Variant name "<TL>+<AL>".

#include <Eigen/Core>
#include <string>

#include "../plants/quadrotor.hpp"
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

  struct Params {
    const NestedSaturationParams& translational;
    const AttitudeGains& attitude;
    double m0;               ///< nominal mass [kg]
    Eigen::Vector3d J0, a0;  ///< nominal inertia (diagonal) and Coriolis coefficients
    CommandFilter filter;
    double dt;
    explicit Params(const Scenario& sc)
        : translational(sc.translational),
          attitude(sc.attitude),
          m0(sc.nominal.mass_kg),
          J0(sc.nominal.inertia_kgm2),
          a0(coriolis_coefficients(sc.nominal.inertia_kgm2)),
          filter(sc.filter, sc.dt()),
          dt(sc.dt()) {}
  };
  struct State {
    Eigen::Vector3d chi{Eigen::Vector3d::Zero()};      ///< integral of e_p
    CommandFilter::State filter;                       ///< b3d filter (x, y components)
    Eigen::Vector3d att_chi{Eigen::Vector3d::Zero()};  ///< integral of the attitude e
    Eigen::Vector3d gain;  ///< attitude law state: K^, a^, K or NaN
  };
  struct Output {
    Plant::Command command;
    const char* singular{nullptr};
    TranslationalCommand<> tc;
    Eigen::Vector2d b3d_xy;
    BacksteppingTerms bt;
  };
  struct Columns {
    int eur, b3d, gain, nu;
  };

  static State initial_state(const Params& p, const Scenario&) {
    State s;
    s.gain = AL::template initial_gain<double>(p.attitude, p.a0);
    return s;
  }
  /// The filter starts at rest on the first commanded b3d.
  static void start(const Params& p, State& s, const Plant::Output& y) {
    s.filter.x =
        translational_command<TL>(p.translational, p.m0, s.chi, y.e_p, y.e_v, y.ref.a)
            .b3d.template head<2>();
  }
  static void command(const Params& p, const State& s, const Plant::Output& y,
                      Output& out) {
    out.tc =
        translational_command<TL>(p.translational, p.m0, s.chi, y.e_p, y.e_v, y.ref.a);
    if (out.tc.singular) {
      out.singular = kB3dSingular;
      return;
    }
    out.b3d_xy = out.tc.b3d.template head<2>();
    const Eigen::Vector2d xdd = p.filter.acceleration(s.filter, out.b3d_xy);
    AttitudeReference aref;
    aref.eta << s.filter.x, y.ref.yaw;
    aref.eta_dot << s.filter.xd, y.ref.yaw_rate;
    aref.eta_ddot << xdd, y.ref.yaw_acc;
    out.bt = backstepping_terms(y.R, y.w, s.att_chi, aref, p.attitude);
    if (out.bt.singular) {
      out.singular = kGSingular;
      return;
    }
    const Eigen::Vector3d u = AL::command(out.bt, p.attitude, p.a0, s.gain);
    out.command = {out.tc.thrust_n, p.J0.cwiseProduct(u)};
    out.singular = nullptr;
  }
  static void observe(const Params&, const State& s, const Plant::Output& y,
                      const Output& out, StepObservation& ob) {
    ob.yaw_error = out.bt.e.z();
    ob.att_error = (y.R.col(2) - out.tc.b3d).norm();
    ob.nu_saturated = out.tc.outer_saturated;
    ob.gain = s.gain;
  }
  static void update(const Params& p, State& s, const Plant::Output& y,
                     const Output& out) {
    s.chi += p.dt * y.e_p;
    p.filter.step(s.filter, out.b3d_xy);
    s.att_chi += p.dt * out.bt.e;
    AL::update(s.gain, out.bt, p.attitude, p.dt);
  }

  static void declare(Trace& tr, const Params&, Columns& c) {
    c.eur = tr.add_column("euler_ref", 3, "rad");
    c.b3d = tr.add_column("b3d", 3, "1");
    c.gain = tr.add_column("gain", 3, AL::kGainUnit);
    c.nu = tr.add_column("nu", 3, "m/s^2");
  }
  static void record(Trace& tr, const Columns& c, const Params&, const State& s,
                     const Plant::Output& y, const Output& out) {
    const Eigen::Vector2d rp = roll_pitch_of_b3(out.tc.b3d, y.ref.yaw);
    tr.put(c.eur, Eigen::Vector3d(rp.x(), rp.y(), y.ref.yaw));
    tr.put(c.b3d, out.tc.b3d);
    tr.put(c.gain, s.gain);
    tr.put(c.nu, out.tc.nu);
  }
};

}  // namespace quadmc
