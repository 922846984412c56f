#pragma once
// An attitude backstepping law AL (bs ... asbs2) alone on the attitude plant, as a
// controller of the closed loop (src/sim/closed_loop.hpp) on scalar type S: the outputs
// eta = (R13, R23, psi) track the Euler reference's eta_d with its exact derivatives;
// torque tau = J0 u. Variant name "<AL>".

#include <Eigen/Core>
#include <string>

#include "../lanes.hpp"
#include "../plants/attitude.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/attitude_backstepping.hpp"

namespace quadmc {

template <class AL>
struct AttitudeTracker {
  using Plant = AttitudePlant;
  static std::string name() { return AL::kName; }
  /// Unit of the gain metrics (the law's adapted or fixed gain).
  static const char* gain_unit() { return AL::kGainUnit; }
  /// Lanes share the settings that select the law's code.
  static bool same_batch(const Scenario& a, const Scenario& b) {
    return a.attitude.switching.kind == b.attitude.switching.kind &&
           a.attitude.model_compensation == b.attitude.model_compensation;
  }

  template <class S>
  struct On {
    using PlantOut = typename Plant::template On<S>::Output;

    struct Params {
      AttitudeGainsT<S> gains;
      Vec3<S> J0, a0;  ///< nominal inertia (diagonal) and Coriolis coefficients
      double dt;
      explicit Params(const Lanes<S>& in)
          : gains(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.attitude;
            })),
            J0(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.nominal.inertia_kgm2;
            })),
            a0(lanes::gather(in, [](const Scenario& s) {
              return coriolis_coefficients(s.nominal.inertia_kgm2);
            })),
            dt(in[0].dt()) {}
    };
    struct State {
      Vec3<S> chi{Vec3<S>::Zero()};  ///< integral of e
      Vec3<S> gain;                  ///< K^, a^, K or NaN
    };
    struct Output {
      Vec3<S> command;
      BacksteppingTermsT<S> bt;
    };
    struct Columns {
      int gain, eta, etar, z2, z1, chi;
    };

    static State initial_state(const Params& p, const Lanes<S>&) {
      State s;
      s.gain = AL::template initial_gain<S>(p.gains, p.a0);
      return s;
    }
    static void start(const Params&, State&, const PlantOut&) {}
    static void command(const Params& p, const State& s, const PlantOut& y, Output& out) {
      AttitudeReferenceT<S> ref;
      ref.eta = y.ref.eta.eta.template cast<S>();
      ref.eta_dot = y.ref.eta.eta_dot.template cast<S>();
      ref.eta_ddot = y.ref.eta.eta_ddot.template cast<S>();
      out.bt = backstepping_terms(y.R, y.w, s.chi, ref, p.gains);
      out.command = p.J0.cwiseProduct(AL::command(out.bt, p.gains, p.a0, s.gain));
    }
    template <class F>
    static void singular(const Output& out, F&& fail) {
      fail(out.bt.singular, "attitude map G singular (|phi| or |theta| at 90 deg)");
    }
    static void observe(const Params&, const State& s, const PlantOut&, const Output& out,
                        StepObservationT<S>& ob) {
      ob.yaw_error = out.bt.e.z();
      ob.gain = s.gain;
    }
    static void update(const Params& p, State& s, const PlantOut&, const Output& out) {
      s.chi += p.dt * out.bt.e;
      AL::update(s.gain, out.bt, p.gains, p.dt);
    }

    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.gain = tr.add_column("gain", 3, AL::kGainUnit);
      c.eta = tr.add_column("eta", 3, "1");
      c.etar = tr.add_column("eta_ref", 3, "1");
      c.z2 = tr.add_column("z2", 3, "rad/s");
      c.z1 = tr.add_column("z1", 3, "1");
      c.chi = tr.add_column("chi", 3, "s");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State& s,
                       const PlantOut& y, const Output& out) {
      tr.put(c.gain, s.gain);
      tr.put(c.eta, out.bt.eta);
      tr.put(c.etar, y.ref.eta.eta);
      tr.put(c.z2, out.bt.z2);
      tr.put(c.z1, out.bt.z1);
      tr.put(c.chi, s.chi);
    }
  };
};

}  // namespace quadmc
