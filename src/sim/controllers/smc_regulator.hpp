#pragma once
// A sliding-mode law L (smc, asmc1, asmc2, sbs1, sbs2) on the smc2 example plant, as a
// controller of the closed loop (src/sim/closed_loop.hpp) on scalar type S; its gain K^
// (K for the fixed-gain laws) starts at K and adapts once per control period. The laws'
// gains are plain doubles (SmcGains), so it runs one sample at a time. Variant name
// "<L>".

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "../lanes.hpp"
#include "../plants/smc2.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/smc_law.hpp"

namespace quadmc {

template <class L>
struct SmcRegulator {
  using Plant = Smc2Plant;
  static std::string name() { return L::kName; }
  /// K-hat (or K) of the dimensionless smc2 plant.
  static const char* gain_unit() { return "1"; }
  /// The laws' gains are plain doubles (SmcGains): no batched engine.
  static constexpr bool kBatched = false;
  static bool same_batch(const Scenario&, const Scenario&) { return false; }

  template <class S>
  struct On {
    using PlantOut = typename Plant::template On<S>::Output;

    struct Params {
      const SmcGains& gains;
      double dt;
      explicit Params(const Lanes<S>& in) : gains(in[0].smc), dt(in[0].dt()) {
        static_assert(qm::width<S> == 1, "the smc2 laws run one sample at a time");
      }
    };
    struct State {
      S gain{NAN};  ///< K^ (adaptive laws) or K
    };
    struct Output {
      S command{0.0};
      S s{0.0};  ///< sliding variable
    };
    struct Columns {
      int gain, s;
    };

    static State initial_state(const Params& p, const Lanes<S>&) { return {p.gains.K}; }
    static void start(const Params&, State&, const PlantOut&) {}
    static void command(const Params& p, const State& st, const PlantOut& in, Output& out) {
      out.command = L::command(p.gains, st.gain, in.x[0], in.x[1]);
      out.s = smc_surface(p.gains, in.x[0], in.x[1]);
    }
    /// No singular condition.
    template <class F>
    static void singular(const Output&, F&&) {}
    static void observe(const Params&, const State& st, const PlantOut&, const Output&,
                        StepObservationT<S>& ob) {
      ob.gain = Vec3<S>(st.gain, S(NAN), S(NAN));
    }
    static void update(const Params& p, State& st, const PlantOut&, const Output& out) {
      L::update(st.gain, p.gains, out.s, p.dt);
    }

    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.gain = tr.add_column("gain", 1, "1");
      c.s = tr.add_column("s", 1, "1");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State& st,
                       const PlantOut&, const Output& out) {
      tr.put(c.gain, st.gain);
      tr.put(c.s, out.s);
    }
  };
};

}  // namespace quadmc
