#pragma once
// A nested-saturation law TL (teel, rteel) on the triple integrator, as a controller of
// the closed-loop skeleton (src/sim/closed_loop.hpp): u = nu(y) with
// y = (x1 + 2 x2 + x3, x2 + x3, x3) (5.25), the gains of axis x. The same law as one
// axis of the quadrotor's translational law. Variant name "<TL>".

#include <Eigen/Core>
#include <string>

#include "../plants/integrator3.hpp"
#include "quadmc/control/nested_saturation.hpp"

namespace quadmc {

template <class TL>
struct ChainRegulator {
  using Plant = Integrator3Plant;
  static std::string name() { return TL::kName; }
  /// The gain metrics do not apply to the integrator chain; dimensionless.
  static const char* gain_unit() { return "1"; }

  struct Params {
    const NestedSaturationParams& gains;
    explicit Params(const Scenario& sc) : gains(sc.translational) {}
  };
  struct State {};
  struct Output {
    Plant::Command command{0.0};
    const char* singular{nullptr};
    Eigen::Vector3d y;
    bool nu_saturated{false};
  };
  struct Columns {
    int y;
  };

  static State initial_state(const Params&, const Scenario&) { return {}; }
  static void start(const Params&, State&, const Plant::Output&) {}
  static void command(const Params& p, const State&, const Plant::Output& in,
                      Output& out) {
    const Eigen::Vector3d& x = in.x;
    out.y = {x[0] + 2.0 * x[1] + x[2], x[1] + x[2], x[2]};
    const NestedSaturationOutput<> o =
        nested_saturation<TL>(out.y[0], out.y[1], out.y[2], p.gains.axis[0], p.gains);
    out.command = o.nu;
    out.nu_saturated = o.outer_beyond_linear;
  }
  static void observe(const Params&, const State&, const Plant::Output&,
                      const Output& out, StepObservation& ob) {
    ob.nu_saturated = out.nu_saturated;
  }
  static void update(const Params&, State&, const Plant::Output&, const Output&) {}

  static void declare(Trace& tr, const Params&, Columns& c) {
    c.y = tr.add_column("y", 3, "1");
  }
  static void record(Trace& tr, const Columns& c, const Params&, const State&,
                     const Plant::Output&, const Output& out) {
    tr.put(c.y, out.y);
  }
};

}  // namespace quadmc
