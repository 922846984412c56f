#pragma once
// The dissertation's second-order example (ch. 7, `smc2` plant),
//   x'' = I sin x + delta(t) + u,  delta = x component of `disturbance.force`,
// as a plant of the closed loop (src/sim/closed_loop.hpp) on scalar type S. Failure:
// |x| > fail.position_m (diverged).

#include <cmath>

#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/trace.hpp"
#include "scalar_plant.hpp"

namespace quadmc {

struct Smc2Plant : ScalarInputPlant {
  static constexpr PlantKind kKind = PlantKind::kSmc2;
  static constexpr const char* kName = "smc2";
  static constexpr const char* kDefaultVariant = "smc";
  static constexpr int kGainWidth = 1;  ///< one adaptive gain: gain_*_x only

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

  template <class S>
  struct On : Base<2, S> {
    using B = Base<2, S>;
    using typename B::Applied;
    using typename B::Command;
    using typename B::Input;
    using typename B::Output;
    using typename B::State;
    struct Model : B::BaseModel {
      S I;  ///< plant coefficient (scenario.smc2_I, true value)
      Model(const Lanes<S>& in, double h)
          : B::BaseModel(in, h),
            I(lanes::gather(in, [](const Scenario& s) { return s.sim.smc2_I; })) {}
    };
    struct Columns {
      int x, u;
    };

    static State initial_state(const Model&, const Lanes<S>& in) {
      return lanes::gather(in, [](const Scenario& s) {
        return Eigen::Vector2d(s.initial.x[0], s.initial.x[1]);
      });
    }
    static void advance(const Model& m, State& x, const std::array<Input, 3>& in,
                        double h) {
      const auto f = [&](int stage, const State& s) {
        const Input& i = in[static_cast<std::size_t>(stage)];
        return State(s[1], m.I * qm::sin(s[0]) + i.delta + i.u);
      };
      x = rk4_step_staged(f, x, h);
    }

    static void declare(TraceSink<S>& tr, const Model&, Columns& c) {
      c.x = tr.add_column("x", 2, "1");
      c.u = tr.add_column("u", 1, "1");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Model&, const Output& y,
                       const Output&, const Command&, const Applied& a, double) {
      tr.put(c.x, y.x);
      tr.put(c.u, a);
    }
  };
};

}  // namespace quadmc
