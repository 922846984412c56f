#pragma once
// The triple integrator of dissertation 5.3 (`integrator3` plant),
//   x1' = x2, x2' = x3, x3' = u + delta(t),
// as a plant of the closed-loop skeleton (src/sim/closed_loop.hpp); delta is the x
// component of `disturbance.force`. Failure: |x1| > fail.position_m (diverged).

#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/trace.hpp"
#include "scalar_plant.hpp"

namespace quadmc {

struct Integrator3Plant : ScalarInputPlant<3> {
  static constexpr PlantKind kKind = PlantKind::kIntegrator3;
  static constexpr const char* kName = "integrator3";
  static constexpr const char* kDefaultVariant = "rteel";
  static constexpr int kGainWidth = 3;  ///< defined elements of the gain_* metrics
  struct Model : BaseModel {
    Model(const Scenario& sc, double h) : BaseModel(sc, h) {}
  };
  struct Columns {
    int x, u, d;
  };

  static State initial_state(const Model&, const Scenario& sc) { return sc.initial.x; }
  static State derivative(const Model&, const State& s, const Input& in) {
    return State(s[1], s[2], in.u + in.delta);
  }

  static void declare(Trace& tr, const Model&, Columns& c) {
    c.x = tr.add_column("x", 3, "1");
    c.u = tr.add_column("u", 1, "1");
    c.d = tr.add_column("disturbance", 1, "1");
  }
  static void record(Trace& tr, const Columns& c, const Model& m, const Output& y,
                     const Applied& a, double t) {
    tr.put(c.x, y.x);
    tr.put(c.u, a);
    tr.put(c.d, m.disturbance.at(t).x());
  }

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
};

}  // namespace quadmc
