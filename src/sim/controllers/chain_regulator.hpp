#pragma once
// A nested-saturation law TL (teel, rteel) on the triple integrator, as a controller of
// the closed loop (src/sim/closed_loop.hpp) on scalar type S: u = nu(y) with
// y = (x1 + 2 x2 + x3, x2 + x3, x3) (5.25), the gains of axis x. The same law as one
// axis of the quadrotor's translational law. Variant name "<TL>".

#include <Eigen/Core>
#include <string>

#include "../lanes.hpp"
#include "../plants/integrator3.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/nested_saturation.hpp"

namespace quadmc {

template <class TL>
struct ChainRegulator {
  using Plant = Integrator3Plant;
  static std::string name() { return TL::kName; }
  /// The gain metrics do not apply to the integrator chain; dimensionless.
  static const char* gain_unit() { return "1"; }
  /// Lanes share the settings that select the law's code.
  static bool same_batch(const Scenario& a, const Scenario& b) {
    return a.translational.saturation == b.translational.saturation &&
           a.translational.switching.kind == b.translational.switching.kind &&
           a.translational.inner_sign == b.translational.inner_sign;
  }

  template <class S>
  struct On {
    using PlantOut = typename Plant::template On<S>::Output;

    struct Params {
      NestedSaturationParamsT<S> gains;
      explicit Params(const Lanes<S>& in)
          : gains(lanes::gather(in, [](const Scenario& s) -> const auto& {
              return s.translational;
            })) {}
    };
    struct State {};
    struct Output {
      S command{0.0};
      Vec3<S> y;
      qm::Mask<S> nu_saturated{false};
    };
    struct Columns {
      int y;
    };

    static State initial_state(const Params&, const Lanes<S>&) { return {}; }
    static void start(const Params&, State&, const PlantOut&) {}
    static void command(const Params& p, const State&, const PlantOut& in, Output& out) {
      const Vec3<S>& x = in.x;
      out.y = {x[0] + 2.0 * x[1] + x[2], x[1] + x[2], x[2]};
      const NestedSaturationOutput<S> o =
          nested_saturation<TL>(out.y[0], out.y[1], out.y[2], p.gains.axis[0], p.gains);
      out.command = o.nu;
      out.nu_saturated = o.outer_beyond_linear;
    }
    /// No singular condition.
    template <class F>
    static void singular(const Output&, F&&) {}
    static void observe(const Params&, const State&, const PlantOut&, const Output& out,
                        StepObservationT<S>& ob) {
      ob.nu_saturated = out.nu_saturated;
    }
    static void update(const Params&, State&, const PlantOut&, const Output&) {}

    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.y = tr.add_column("y", 3, "1");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State&,
                       const PlantOut&, const Output& out) {
      tr.put(c.y, out.y);
    }
  };
};

}  // namespace quadmc
