#pragma once
// An attitude backstepping law AL (bs ... asbs2) alone on the attitude plant, as a
// controller of the closed-loop skeleton (src/sim/closed_loop.hpp): the outputs
// eta = (R13, R23, psi) track the Euler reference's eta_d with its exact derivatives;
// torque tau = J0 u. Variant name "<AL>".

#include <Eigen/Core>
#include <string>

#include "../plants/attitude.hpp"
#include "quadmc/control/attitude_backstepping.hpp"

namespace quadmc {

template <class AL>
struct AttitudeTracker {
  using Plant = AttitudePlant;
  static std::string name() { return AL::kName; }
  /// Unit of the gain metrics (the law's adapted or fixed gain).
  static const char* gain_unit() { return AL::kGainUnit; }

  struct Params {
    const AttitudeGains& gains;
    Eigen::Vector3d J0, a0;  ///< nominal inertia (diagonal) and Coriolis coefficients
    double dt;
    explicit Params(const Scenario& sc)
        : gains(sc.attitude),
          J0(sc.nominal.inertia_kgm2),
          a0(coriolis_coefficients(sc.nominal.inertia_kgm2)),
          dt(sc.dt()) {}
  };
  struct State {
    Eigen::Vector3d chi{Eigen::Vector3d::Zero()};  ///< integral of e
    Eigen::Vector3d gain;                          ///< K^, a^, K or NaN
  };
  struct Output {
    Plant::Command command;
    const char* singular{nullptr};
    BacksteppingTerms bt;
  };
  struct Columns {
    int gain, eta, etar, z2, z1, chi;
  };

  static State initial_state(const Params& p, const Scenario&) {
    State s;
    s.gain = AL::template initial_gain<double>(p.gains, p.a0);
    return s;
  }
  static void start(const Params&, State&, const Plant::Output&) {}
  static void command(const Params& p, const State& s, const Plant::Output& y,
                      Output& out) {
    out.bt = backstepping_terms(y.R, y.w, s.chi, y.ref.eta, p.gains);
    if (out.bt.singular) {
      out.singular = "attitude map G singular (|phi| or |theta| at 90 deg)";
      return;
    }
    out.command = p.J0.cwiseProduct(AL::command(out.bt, p.gains, p.a0, s.gain));
    out.singular = nullptr;
  }
  static void observe(const Params&, const State& s, const Plant::Output&,
                      const Output& out, StepObservation& ob) {
    ob.yaw_error = out.bt.e.z();
    ob.gain = s.gain;
  }
  static void update(const Params& p, State& s, const Plant::Output&, const Output& out) {
    s.chi += p.dt * out.bt.e;
    AL::update(s.gain, out.bt, p.gains, p.dt);
  }

  static void declare(Trace& tr, const Params&, Columns& c) {
    c.gain = tr.add_column("gain", 3, AL::kGainUnit);
    c.eta = tr.add_column("eta", 3, "1");
    c.etar = tr.add_column("eta_ref", 3, "1");
    c.z2 = tr.add_column("z2", 3, "rad/s");
    c.z1 = tr.add_column("z1", 3, "1");
    c.chi = tr.add_column("chi", 3, "s");
  }
  static void record(Trace& tr, const Columns& c, const Params&, const State& s,
                     const Plant::Output& y, const Output& out) {
    tr.put(c.gain, s.gain);
    tr.put(c.eta, out.bt.eta);
    tr.put(c.etar, y.ref.eta.eta);
    tr.put(c.z2, out.bt.z2);
    tr.put(c.z1, out.bt.z1);
    tr.put(c.chi, s.chi);
  }
};

}  // namespace quadmc
