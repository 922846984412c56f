#pragma once
// Shared part of the dissertation's small example plants (integrator3, smc2): state x
// with tracked output x1, one scalar input u, delta(t) = the x component of
// `disturbance.force`, failure |x1| > fail.position_m (diverged). A plant type derives
// from ScalarInputPlant<N> and adds its Model, initial state, derivative, trace columns
// and metric applicability (src/sim/closed_loop.hpp lists the plant concept).

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "../failure_message.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"

namespace quadmc {

template <int N>
struct ScalarInputPlant {
  using State = Eigen::Matrix<double, N, 1>;
  /// Constants shared by the small plants.
  struct BaseModel {
    DisturbanceStepper stepper;                ///< delta at the RK4 stage times
    const SinusoidalDisturbance& disturbance;  ///< delta itself (for traces)
    const FailureLimits& fail;
    BaseModel(const Scenario& sc, double h)
        : stepper(sc.disturbance.force, h),
          disturbance(sc.disturbance.force),
          fail(sc.fail) {}
  };
  struct Output {
    State x;
  };
  using Command = double;  ///< u
  using Applied = double;  ///< u (no actuator model)
  struct Input {
    double u, delta;
  };

  static double hover_thrust(const Scenario&) { return 0.0; }
  static Output output(const BaseModel&, const State& x, double) { return {x}; }
  static bool check(const BaseModel& m, const Output& y, double t,
                    SimulationResult& res) {
    if (std::fabs(y.x[0]) > m.fail.position_m) {
      res.fail(Status::kDiverged, t,
               failure_message("|x1| = %.6g > fail.position_m = %.6g at t = %.6g s",
                               std::fabs(y.x[0]), m.fail.position_m, t));
      return true;
    }
    return false;
  }
  static Applied actuate(const BaseModel&, Command u) { return u; }
  static bool finite(Applied u) { return std::isfinite(u); }
  static std::array<Input, 3> stage_inputs(const BaseModel& m, Applied u, double t) {
    const DisturbanceStages d = m.stepper.at(t);
    return {Input{u, d.start.x()}, Input{u, d.half.x()}, Input{u, d.end.x()}};
  }
  static void project(State&) {}
  static void observe(const BaseModel&, const Output& y, Applied u, StepObservation& ob) {
    ob.error = std::fabs(y.x[0]);
    ob.torque = Eigen::Vector3d(u, 0.0, 0.0);
  }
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
};

}  // namespace quadmc
