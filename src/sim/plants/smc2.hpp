#pragma once
// The dissertation's second-order example (ch. 7, `smc2` plant),
//   x'' = I sin x + delta(t) + u,  delta = x component of `disturbance.force`,
// as a plant of the closed-loop skeleton (src/sim/closed_loop.hpp). Failure:
// |x| > fail.position_m (diverged).

#include <cmath>

#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/trace.hpp"
#include "scalar_plant.hpp"

namespace quadmc {

struct Smc2Plant : ScalarInputPlant<2> {
  static constexpr PlantKind kKind = PlantKind::kSmc2;
  static constexpr const char* kName = "smc2";
  static constexpr const char* kDefaultVariant = "smc";
  static constexpr int kGainWidth = 1;  ///< one adaptive gain: gain_*_x only
  struct Model : BaseModel {
    double I;  ///< plant coefficient (scenario.smc2_I, true value)
    Model(const Scenario& sc, double h) : BaseModel(sc, h), I(sc.sim.smc2_I) {}
  };
  struct Columns {
    int x, u;
  };

  static State initial_state(const Model&, const Scenario& sc) {
    return State(sc.initial.x[0], sc.initial.x[1]);
  }
  static State derivative(const Model& m, const State& s, const Input& in) {
    return State(s[1], m.I * qm::sin(s[0]) + in.delta + in.u);
  }

  static void declare(Trace& tr, const Model&, Columns& c) {
    c.x = tr.add_column("x", 2, "1");
    c.u = tr.add_column("u", 1, "1");
  }
  static void record(Trace& tr, const Columns& c, const Model&, const Output& y,
                     const Applied& a, double) {
    tr.put(c.x, y.x);
    tr.put(c.u, a);
  }

  /// |x| in the pos_* metrics, u in the effort metrics, K^ in gain_* (first element).
  static bool metric_applies(Metric m) {
    return m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax ||
           m == Metric::kSettleTime || m == Metric::kTorqueMax ||
           m == Metric::kEffortL2 || m == Metric::kTorqueTv || m == Metric::kGainFinal ||
           m == Metric::kGainMax || m == Metric::kGainMean || m == Metric::kFailTime;
  }
  static void theory_checks(const Scenario& sc, std::vector<TheoryCheck>& out) {
    smc2_discrete_check(sc, out);
  }
};

}  // namespace quadmc
