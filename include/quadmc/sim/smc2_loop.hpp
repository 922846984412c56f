#pragma once
/// @file
/// Closed loop of the dissertation's second-order example (ch. 7, `smc2` plant):
///   x'' = I sin x + delta(t) + u,  delta = x component of `disturbance.force`,
/// with the sliding-mode laws of control/smc.hpp; zero-order hold, RK4 plant.

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/smc.hpp"
#include "quadmc/sim/failure_message.hpp"
#include "quadmc/sim/metrics.hpp"
#include "quadmc/sim/rk4.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"

namespace quadmc {

/// Runs one smc2 simulation with law L. Thread safe for distinct traces.
template <SmcLaw L>
SimulationResult run_smc2(const Scenario& sc, Trace* trace) {
  using V2 = Eigen::Vector2d;
  const double dt = sc.dt();
  const long n = sc.steps();
  const int sub = sc.sim.substeps;
  const double h = dt / sub;
  const SmcGains& g = sc.smc;
  const double I = sc.sim.smc2_I;
  const DisturbanceStepper stepper(sc.disturbance.force, h);

  V2 x(sc.initial.x[0], sc.initial.x[1]);
  SmcState st;
  st.gain = g.K;
  MetricAccumulator acc(sc.metrics, sc.sim.duration_s, 0.0);
  SimulationResult res;
  res.status = Status::kOk;
  int c_t = 0, c_x = 0, c_u = 0, c_g = 0, c_s = 0;
  if (trace) {
    c_t = trace->add_column("t", 1, "s");
    c_x = trace->add_column("x", 2, "1");
    c_u = trace->add_column("u", 1, "1");
    c_g = trace->add_column("gain", 1, "1");
    c_s = trace->add_column("s", 1, "1");
    trace->reserve(static_cast<std::size_t>(n / trace->stride + 2));
  }
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!x.allFinite()) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite plant state at t = %.6g s", t));
      break;
    }
    if (std::fabs(x[0]) > sc.fail.position_m) {
      res.fail(Status::kDiverged, t,
               failure_message("|x1| = %.6g > fail.position_m = %.6g at t = %.6g s",
                               std::fabs(x[0]), sc.fail.position_m, t));
      break;
    }
    const double u = smc_command<L>(g, st, x[0], x[1]);
    const double s = smc_surface<L>(g, x[0], x[1]);
    StepObservation ob;
    ob.t = t;
    ob.interval_s = k < n ? dt : 0.0;
    ob.error = std::fabs(x[0]);
    ob.torque = Eigen::Vector3d(u, 0.0, 0.0);
    ob.gain = Eigen::Vector3d(st.gain, NAN, NAN);
    acc.observe(ob);
    if (trace && (k % trace->stride == 0 || k == n)) {
      trace->put(c_t, t);
      trace->put(c_x, x);
      trace->put(c_u, u);
      trace->put(c_g, st.gain);
      trace->put(c_s, s);
    }
    if (k == n) break;
    smc_update<L>(st, g, s, dt);
    for (int j = 0; j < sub; ++j) {
      const DisturbanceStages d = stepper.at(t + j * h);
      const double delta[3] = {d.start.x(), d.half.x(), d.end.x()};
      const auto f = [&](int stage, const V2& y) {
        return V2(y[1], I * std::sin(y[0]) + delta[stage] + u);
      };
      x = rk4_step_staged(f, x, h);
    }
    ++res.steps;
  }
  res.simulated_s = static_cast<double>(res.steps) * dt;
  res.metrics = acc.finish(res.status, res.fail_time_s);
  return res;
}

}  // namespace quadmc
