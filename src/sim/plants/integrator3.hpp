#pragma once
// The triple integrator of dissertation 5.3 (`integrator3` plant),
//   x1' = x2, x2' = x3, x3' = u + delta(t),
// as a plant of the closed loop (src/sim/closed_loop.hpp) on scalar type S; delta is the
// x component of `disturbance.force`. Failure: |x1| > fail.position_m (diverged).

#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/trace.hpp"
#include "scalar_plant.hpp"

namespace quadmc {

struct Integrator3Plant : ScalarInputPlant {
  static constexpr PlantKind kKind = PlantKind::kIntegrator3;
  static constexpr const char* kName = "integrator3";
  static constexpr const char* kDefaultVariant = "rteel";
  static constexpr int kGainWidth = 3;  ///< defined elements of the gain_* metrics

  /// |x1| in the pos_* metrics, the input u in the effort metrics.
  static bool metric_applies(Metric m) {
    return m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax ||
           m == Metric::kSettleTime || m == Metric::kTorqueMax ||
           m == Metric::kEffortL2 || m == Metric::kTorqueTv ||
           m == Metric::kNuSatFraction || m == Metric::kFailTime;
  }
  static void theory_checks(const Scenario& sc, std::vector<TheoryCheck>& out) {
    translational_theory_checks(sc, 1, out);
    translational_discrete_check(sc, 1, out);
  }

  template <class S>
  struct On : Base<3, S> {
    using B = Base<3, S>;
    using typename B::Applied;
    using typename B::Command;
    using typename B::Input;
    using typename B::Output;
    using typename B::State;
    using Model = typename B::BaseModel;
    struct Columns {
      int x, u, d;
    };

    static State initial_state(const Model&, const Lanes<S>& in) {
      return lanes::gather(in, [](const Scenario& s) -> const auto& { return s.initial.x; });
    }
    static void advance(const Model&, State& x, const std::array<Input, 3>& in, double h) {
      const auto f = [&](int stage, const State& s) {
        const Input& i = in[static_cast<std::size_t>(stage)];
        return State(s[1], s[2], i.u + i.delta);
      };
      x = rk4_step_staged(f, x, h);
    }

    static void declare(TraceSink<S>& tr, const Model&, Columns& c) {
      c.x = tr.add_column("x", 3, "1");
      c.u = tr.add_column("u", 1, "1");
      c.d = tr.add_column("disturbance", 1, "1");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Model& m, const Output& y,
                       const Output&, const Command&, const Applied& a, double t) {
      tr.put(c.x, y.x);
      tr.put(c.u, a);
      tr.put_each(c.d, [&](int i) {
        return m.sc[static_cast<std::size_t>(i)]->disturbance.force.at(t).x();
      });
    }
  };
};

}  // namespace quadmc
