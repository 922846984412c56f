#pragma once
/// @file
/// Closed loop of the triple integrator of dissertation 5.3 (`integrator3` plant):
///   x1' = x2, x2' = x3, x3' = u + delta(t),
/// with u = nu of the (robust) nested-saturation law on x = (chi, e_p, e_v) -- the same
/// code as one axis of the quadrotor's translational law (gains of axis x). delta is the
/// x component of `disturbance.force`.

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/nested_saturation.hpp"
#include "quadmc/sim/failure_message.hpp"
#include "quadmc/sim/metrics.hpp"
#include "quadmc/sim/rk4.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"

namespace quadmc {

/// Runs one triple-integrator simulation with law TL. Thread safe for distinct traces.
template <TranslationalLaw TL>
SimulationResult run_integrator3(const Scenario& sc, Trace* trace) {
  using V3 = Eigen::Vector3d;
  const double dt = sc.dt();
  const long n = sc.steps();
  const int sub = sc.sim.substeps;
  const double h = dt / sub;
  const NestedSaturationParams& p = sc.translational;
  const NestedSaturationAxis& g = p.axis[0];
  const SinusoidalDisturbance& dist = sc.disturbance.force;
  const DisturbanceStepper stepper(dist, h);

  V3 x = sc.initial.x;
  MetricAccumulator acc(sc.metrics, sc.sim.duration_s, 0.0);
  SimulationResult res;
  res.status = Status::kOk;
  int c_t = 0, c_x = 0, c_u = 0, c_y = 0, c_d = 0;
  if (trace) {
    c_t = trace->add_column("t", 1, "s");
    c_x = trace->add_column("x", 3, "1");
    c_u = trace->add_column("u", 1, "1");
    c_y = trace->add_column("y", 3, "1");
    c_d = trace->add_column("disturbance", 1, "1");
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
    const double y1 = x[0] + 2.0 * x[1] + x[2], y2 = x[1] + x[2], y3 = x[2];
    const NestedSaturationOutput o = nested_saturation<TL>(y1, y2, y3, g, p);
    const double u = o.nu;
    StepObservation ob;
    ob.t = t;
    ob.interval_s = k < n ? dt : 0.0;
    ob.error = std::fabs(x[0]);
    ob.torque = V3(u, 0.0, 0.0);
    ob.nu_saturated = o.outer_beyond_linear;
    acc.observe(ob);
    if (trace && (k % trace->stride == 0 || k == n)) {
      trace->put(c_t, t);
      trace->put(c_x, x);
      trace->put(c_u, u);
      trace->put(c_y, V3(y1, y2, y3));
      trace->put(c_d, dist.at(t).x());
    }
    if (k == n) break;
    for (int j = 0; j < sub; ++j) {
      const DisturbanceStages d = stepper.at(t + j * h);
      const double delta[3] = {d.start.x(), d.half.x(), d.end.x()};
      const auto f = [&](int stage, const V3& s) {
        return V3(s[1], s[2], u + delta[stage]);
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
