#pragma once
// Shared part of the dissertation's small example plants (integrator3, smc2): state x
// with tracked output x1, one scalar input u, delta(t) = the x component of
// `disturbance.force`, failure |x1| > fail.position_m (diverged). A plant type derives
// from ScalarInputPlant and its On<S> from ScalarInputPlant::Base<N, S>, adding its
// Model, initial state, derivative, trace columns and metric applicability
// (src/sim/closed_loop.hpp lists the plant concept).

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "../failure_message.hpp"
#include "../lanes.hpp"
#include "../rk4.hpp"
#include "../trace_sink.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"

namespace quadmc {

struct ScalarInputPlant {
  static double hover_thrust(const Scenario&) { return 0.0; }
  /// The state and the input are dimensionless.
  static const char* metric_unit(Metric m) {
    const bool pos =
        m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax;
    if (pos || m == Metric::kTorqueMax || m == Metric::kGainFinal ||
        m == Metric::kGainMax || m == Metric::kGainMean || m == Metric::kNuSatFraction)
      return "1";
    if (m == Metric::kEffortL2) return "s";
    if (m == Metric::kTorqueTv) return "1/s";
    return metric_info(m).unit;
  }
  /// Only the time grid selects code.
  static bool same_batch(const Scenario&, const Scenario&) { return true; }

  /// The common part on scalar type S of a plant with N states.
  template <int N, class S>
  struct Base {
    using Mask = qm::Mask<S>;
    using State = Eigen::Matrix<S, N, 1>;
    /// Constants shared by the small plants.
    struct BaseModel {
      std::array<const Scenario*, qm::width<S>> sc;
      DisturbanceStepperT<S> stepper;  ///< delta at the RK4 stage times
      S position_limit;                ///< fail.position_m
      BaseModel(const Lanes<S>& in, double h)
          : sc(in.sc),
            stepper(lanes::gather(in,
                                  [h](const Scenario& s) {
                                    return DisturbanceStepper(s.disturbance.force, h);
                                  })),
            position_limit(
                lanes::gather(in, [](const Scenario& s) { return s.fail.position_m; })) {}
    };
    struct Output {
      State x;
    };
    using Command = S;  ///< u
    using Applied = S;  ///< u (no actuator model)
    struct Input {
      S u, delta;
    };

    static Output output(const BaseModel&, const State& x, double) { return {x}; }
    static Mask failing(const BaseModel& m, const Output& y) {
      return qm::abs(y.x[0]) > m.position_limit;
    }
    static bool check_lane(const BaseModel& m, const Output& y, int i, double t,
                           SimulationResult& res) {
      const double x1 = qm::lane(y.x[0], i);
      const double limit = m.sc[static_cast<std::size_t>(i)]->fail.position_m;
      if (!(std::fabs(x1) > limit)) return false;
      res.fail(Status::kDiverged, t,
               failure_message("|x1| = %.6g > fail.position_m = %.6g at t = %.6g s",
                               std::fabs(x1), limit, t));
      return true;
    }
    static Applied actuate(const BaseModel&, const Command& u) { return u; }
    static Mask finite(const Applied& u) { return qm::isfinite(u); }
    static std::array<Input, 3> stage_inputs(const BaseModel& m, const Applied& u,
                                             double t) {
      const DisturbanceStagesT<S> d = m.stepper.at(t);
      return {Input{u, d.start.x()}, Input{u, d.half.x()}, Input{u, d.end.x()}};
    }
    static void observe(const BaseModel&, const Output& y, const Applied& u,
                        StepObservationT<S>& ob) {
      ob.error = qm::abs(y.x[0]);
      ob.torque = Vec3<S>(u, S(0.0), S(0.0));
    }
  };
};

}  // namespace quadmc
