#pragma once
// A sliding-mode law L (smc, asmc1, asmc2, sbs1, sbs2) on the smc2 example plant, as a
// controller of the closed-loop skeleton (src/sim/closed_loop.hpp); its gain K^ (K for
// the fixed-gain laws) starts at K and adapts once per control period. Variant name
// "<L>".

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "../plants/smc2.hpp"
#include "quadmc/control/smc_law.hpp"

namespace quadmc {

template <class L>
struct SmcRegulator {
  using Plant = Smc2Plant;
  static std::string name() { return L::kName; }
  /// K-hat (or K) of the dimensionless smc2 plant.
  static const char* gain_unit() { return "1"; }

  struct Params {
    const SmcGains& gains;
    double dt;
    explicit Params(const Scenario& sc) : gains(sc.smc), dt(sc.dt()) {}
  };
  struct State {
    double gain{NAN};  ///< K^ (adaptive laws) or K
  };
  struct Output {
    Plant::Command command{0.0};
    const char* singular{nullptr};
    double s{0.0};  ///< sliding variable
  };
  struct Columns {
    int gain, s;
  };

  static State initial_state(const Params& p, const Scenario&) { return {p.gains.K}; }
  static void start(const Params&, State&, const Plant::Output&) {}
  static void command(const Params& p, const State& st, const Plant::Output& in,
                      Output& out) {
    out.command = L::command(p.gains, st.gain, in.x[0], in.x[1]);
    out.s = smc_surface(p.gains, in.x[0], in.x[1]);
  }
  static void observe(const Params&, const State& st, const Plant::Output&, const Output&,
                      StepObservation& ob) {
    ob.gain = Eigen::Vector3d(st.gain, NAN, NAN);
  }
  static void update(const Params& p, State& st, const Plant::Output&,
                     const Output& out) {
    L::update(st.gain, p.gains, out.s, p.dt);
  }

  static void declare(Trace& tr, const Params&, Columns& c) {
    c.gain = tr.add_column("gain", 1, "1");
    c.s = tr.add_column("s", 1, "1");
  }
  static void record(Trace& tr, const Columns& c, const Params&, const State& st,
                     const Plant::Output&, const Output& out) {
    tr.put(c.gain, st.gain);
    tr.put(c.s, out.s);
  }
};

}  // namespace quadmc
