#pragma once
/// @file
/// Closed loop of the rotational dynamics alone (`attitude` plant, dissertation 6.5.3 and
/// 7.5.3): Euler references a sin(w t), the MIMO backstepping law AL with torque
/// tau = J0 u, zero-order hold, RK4 plant. Tracking error = |Theta - Theta_d| (wrapped).

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/sim/euler_reference.hpp"
#include "quadmc/sim/failure_message.hpp"
#include "quadmc/sim/metrics.hpp"
#include "quadmc/sim/rk4.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"

namespace quadmc {

/// Initial body rate of the attitude plant for `initial.omega` (zero, value, or the
/// reference rate G(R0)^-1 eta_d'(0)).
inline Eigen::Vector3d attitude_initial_rate(const Scenario& sc,
                                             const Eigen::Matrix3d& R0) {
  switch (sc.initial.omega_mode) {
    case OmegaInit::kValue:
      return sc.initial.omega_rad_s;
    case OmegaInit::kReference: {
      const EulerReference r0 = evaluate_euler_reference(sc.attitude_reference, 0.0);
      return solve_G(attitude_kinematics(R0, Eigen::Vector3d::Zero()).G, r0.eta.eta_dot);
    }
    case OmegaInit::kZero:
    default:
      return Eigen::Vector3d::Zero();
  }
}

/// Runs one attitude-plant simulation with law AL. Thread safe for distinct traces.
template <AttitudeLaw AL>
SimulationResult run_attitude(const Scenario& sc, Trace* trace) {
  const double dt = sc.dt();
  const long n = sc.steps();
  const int sub = sc.sim.substeps;
  const double h = dt / sub;
  const QuadrotorModel model(sc.vehicle);
  const Eigen::Vector3d J0 = sc.nominal.inertia_kgm2;
  const Eigen::Vector3d a0 = coriolis_coefficients(J0);
  const AttitudeGains& ag = sc.attitude;
  const DisturbanceStepper dT(sc.disturbance.torque, h);

  RotationalState x;
  Eigen::Map<Eigen::Quaterniond>(x.data()) = euler_to_quaternion(sc.initial.euler_rad);
  x.segment<3>(4) = attitude_initial_rate(sc, euler_to_rotation(sc.initial.euler_rad));

  AttitudeState as;
  as.gain = attitude_initial_gain<AL>(ag, a0);
  MetricAccumulator acc(sc.metrics, sc.sim.duration_s, 0.0);
  SimulationResult res;
  res.status = Status::kOk;
  int c_t = 0, c_eu = 0, c_eur = 0, c_w = 0, c_tau = 0, c_gain = 0, c_eta = 0, c_etar = 0,
      c_z2 = 0, c_z1 = 0, c_chi = 0;
  if (trace) {
    c_t = trace->add_column("t", 1, "s");
    c_eu = trace->add_column("euler", 3, "rad");
    c_eur = trace->add_column("euler_ref", 3, "rad");
    c_w = trace->add_column("omega", 3, "rad/s");
    c_tau = trace->add_column("torque", 3, "N m");
    c_gain = trace->add_column("gain", 3, "gain");
    c_eta = trace->add_column("eta", 3, "1");
    c_etar = trace->add_column("eta_ref", 3, "1");
    c_z2 = trace->add_column("z2", 3, "rad/s");
    c_z1 = trace->add_column("z1", 3, "1");
    c_chi = trace->add_column("chi", 3, "s");
    trace->reserve(static_cast<std::size_t>(n / trace->stride + 2));
  }
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!x.allFinite()) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite plant state at t = %.6g s", t));
      break;
    }
    const Eigen::Matrix3d R =
        Eigen::Map<const Eigen::Quaterniond>(x.data()).toRotationMatrix();
    const Eigen::Vector3d w = x.segment<3>(4);
    if (w.cwiseAbs().maxCoeff() > sc.fail.rate_rad_s) {
      res.fail(
          Status::kDiverged, t,
          failure_message("|w|_inf = %.6g rad/s > fail.rate_rad_s = %.6g at t = %.6g s",
                          w.cwiseAbs().maxCoeff(), sc.fail.rate_rad_s, t));
      break;
    }
    if (!(R(2, 2) > 0.0)) {
      res.fail(Status::kOverturned, t,
               failure_message("R33 = %.6g <= 0 at t = %.6g s", R(2, 2), t));
      break;
    }
    const EulerReference ref = evaluate_euler_reference(sc.attitude_reference, t);
    const BacksteppingTerms bt = backstepping_terms(R, w, as.chi, ref.eta, ag);
    if (bt.singular) {
      res.fail(Status::kSingular, t,
               "attitude map G singular (|phi| or |theta| at 90 deg)");
      break;
    }
    const Eigen::Vector3d u = attitude_command<AL>(bt, ag, a0, as);
    const Eigen::Vector3d tau = J0.cwiseProduct(u);
    if (!tau.allFinite()) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite command at t = %.6g s", t));
      break;
    }
    const Eigen::Vector3d euler = rotation_to_euler(R);
    Eigen::Vector3d de = euler - ref.euler;
    for (int i = 0; i < 3; ++i) de[i] = wrap_angle(de[i]);
    StepObservation ob;
    ob.t = t;
    ob.interval_s = k < n ? dt : 0.0;
    ob.error = de.norm();
    ob.yaw_error = bt.e.z();
    ob.att_error = (R.col(2) - euler_to_rotation(ref.euler).col(2)).norm();
    ob.torque = tau;
    ob.gain = as.gain;
    ob.r33 = R(2, 2);
    acc.observe(ob);
    if (trace && (k % trace->stride == 0 || k == n)) {
      trace->put(c_t, t);
      trace->put(c_eu, euler);
      trace->put(c_eur, ref.euler);
      trace->put(c_w, w);
      trace->put(c_tau, tau);
      trace->put(c_gain, as.gain);
      trace->put(c_eta, bt.eta);
      trace->put(c_etar, ref.eta.eta);
      trace->put(c_z2, bt.z2);
      trace->put(c_z1, bt.z1);
      trace->put(c_chi, as.chi);
    }
    if (k == n) break;
    attitude_update<AL>(as, bt, ag, dt);
    for (int j = 0; j < sub; ++j) {
      const DisturbanceStages d = dT.at(t + j * h);
      const Eigen::Vector3d* dist[3] = {&d.start, &d.half, &d.end};
      const auto f = [&](int stage, const RotationalState& s) {
        return rotational_derivative(model, s, tau, *dist[stage]);
      };
      x = rk4_step_staged(f, x, h);
      x.head<4>().normalize();
    }
    ++res.steps;
  }
  res.simulated_s = static_cast<double>(res.steps) * dt;
  res.metrics = acc.finish(res.status, res.fail_time_s);
  return res;
}

}  // namespace quadmc
