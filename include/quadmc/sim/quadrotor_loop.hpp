#pragma once
/// @file
/// Closed loop of the full quadrotor: translational law -> command filter -> attitude
/// law, zero-order hold at the controller rate, RK4 plant with `substeps` per period. The
/// loop is a template on both laws, so it is monomorphic: no virtual call, no
/// std::function and no heap allocation per step (traces are reserved up front).

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/control/command_filter.hpp"
#include "quadmc/control/nested_saturation.hpp"
#include "quadmc/control/translational_controller.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/model/rotor_mixer.hpp"
#include "quadmc/sim/failure_message.hpp"
#include "quadmc/sim/metrics.hpp"
#include "quadmc/sim/rk4.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/trajectory.hpp"

namespace quadmc {

/// Runs one quadrotor simulation of the scenario with laws (TL, AL).
/// `trace` (optional) receives the time series. Thread safe for distinct traces.
template <TranslationalLaw TL, AttitudeLaw AL>
SimulationResult run_quadrotor(const Scenario& sc, Trace* trace) {
  const double dt = sc.dt();
  const long n = sc.steps();
  const int sub = sc.sim.substeps;
  const double h = dt / sub;
  const QuadrotorModel model(sc.vehicle);
  const bool use_mixer = sc.vehicle.mixer;
  const RotorMixer mixer = use_mixer ? RotorMixer(sc.vehicle) : RotorMixer();
  const double m0 = sc.nominal.mass_kg;
  const Eigen::Vector3d J0 = sc.nominal.inertia_kgm2;
  const Eigen::Vector3d a0 = coriolis_coefficients(J0);
  const CommandFilter filter(sc.filter, dt);
  const AttitudeGains& ag = sc.attitude;
  const DisturbanceStepper dF(sc.disturbance.force, h);
  const DisturbanceStepper dT(sc.disturbance.torque, h);

  QuadrotorState s;
  s.p() = sc.initial.position_m;
  s.v() = sc.initial.velocity_m_s;
  s.q() = euler_to_quaternion(sc.initial.euler_rad);
  s.w() = sc.initial.omega_mode == OmegaInit::kValue ? sc.initial.omega_rad_s
                                                     : Eigen::Vector3d::Zero();
  if (sc.initial.omega_mode == OmegaInit::kReference) {
    // Start on the reference rate: eta' = (0, 0, psi_d') with the filter at rest.
    const ReferencePoint r0 = evaluate_trajectory(sc.trajectory, 0.0);
    const AttitudeKinematics k0 = attitude_kinematics(s.R(), Eigen::Vector3d::Zero());
    s.w() = solve_G(k0.G, Eigen::Vector3d(0.0, 0.0, r0.yaw_rate));
  }

  Eigen::Vector3d chi = Eigen::Vector3d::Zero();
  AttitudeState as;
  as.gain = attitude_initial_gain<AL>(ag, a0);
  CommandFilter::State fs;

  MetricAccumulator acc(sc.metrics, sc.sim.duration_s, m0 * kGravity);
  SimulationResult res;
  res.status = Status::kOk;

  int c_t = 0, c_p = 0, c_pr = 0, c_v = 0, c_eu = 0, c_eur = 0, c_b3d = 0, c_T = 0,
      c_tau = 0, c_gain = 0, c_rot = 0, c_nu = 0, c_w = 0;
  if (trace) {
    c_t = trace->add_column("t", 1, "s");
    c_p = trace->add_column("position", 3, "m");
    c_pr = trace->add_column("position_ref", 3, "m");
    c_v = trace->add_column("velocity", 3, "m/s");
    c_eu = trace->add_column("euler", 3, "rad");
    c_eur = trace->add_column("euler_ref", 3, "rad");
    c_b3d = trace->add_column("b3d", 3, "1");
    c_w = trace->add_column("omega", 3, "rad/s");
    c_T = trace->add_column("thrust", 1, "N");
    c_tau = trace->add_column("torque", 3, "N m");
    c_gain = trace->add_column("gain", 3, "gain");
    c_nu = trace->add_column("nu", 3, "m/s^2");
    if (use_mixer) c_rot = trace->add_column("rotor_thrust", 4, "N");
    trace->reserve(static_cast<std::size_t>(n / trace->stride + 2));
  }

  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!s.x.allFinite()) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite plant state at t = %.6g s", t));
      break;
    }
    const Eigen::Matrix3d R = s.R();
    const Eigen::Vector3d w = s.w();
    const ReferencePoint ref = evaluate_trajectory(sc.trajectory, t);
    const Eigen::Vector3d e_p = s.p() - ref.p;
    const Eigen::Vector3d e_v = s.v() - ref.v;
    const double err = e_p.norm();
    if (err > sc.fail.position_m || w.cwiseAbs().maxCoeff() > sc.fail.rate_rad_s) {
      res.fail(
          Status::kDiverged, t,
          err > sc.fail.position_m
              ? failure_message("|e_p| = %.6g m > fail.position_m = %.6g at t = %.6g s",
                                err, sc.fail.position_m, t)
              : failure_message(
                    "|w|_inf = %.6g rad/s > fail.rate_rad_s = %.6g at t = %.6g s",
                    w.cwiseAbs().maxCoeff(), sc.fail.rate_rad_s, t));
      break;
    }
    if (!(R(2, 2) > 0.0)) {
      res.fail(Status::kOverturned, t,
               failure_message("R33 = %.6g <= 0 at t = %.6g s", R(2, 2), t));
      break;
    }
    const TranslationalCommand tc =
        translational_command<TL>(sc.translational, m0, chi, e_p, e_v, ref.a);
    if (tc.singular) {
      res.fail(Status::kSingular, t, "b3d undefined: |g e3 - a_d - nu| = 0");
      break;
    }
    const Eigen::Vector2d b3d_xy = tc.b3d.head<2>();
    if (k == 0) fs.x = b3d_xy;
    const Eigen::Vector2d xdd = filter.acceleration(fs, b3d_xy);
    AttitudeReference aref;
    aref.eta << fs.x, ref.yaw;
    aref.eta_dot << fs.xd, ref.yaw_rate;
    aref.eta_ddot << xdd, ref.yaw_acc;
    const BacksteppingTerms bt = backstepping_terms(R, w, as.chi, aref, ag);
    if (bt.singular) {
      res.fail(Status::kSingular, t,
               "attitude map G singular (|phi| or |theta| at 90 deg)");
      break;
    }
    const Eigen::Vector3d u = attitude_command<AL>(bt, ag, a0, as);
    double thrust = tc.thrust_n;
    Eigen::Vector3d tau = J0.cwiseProduct(u);
    bool clipped = false;
    Eigen::Vector4d rotor = Eigen::Vector4d::Constant(NAN);
    if (use_mixer) {
      const MixedWrench mw = mixer.apply(thrust, tau);
      thrust = mw.thrust_n;
      tau = mw.torque_nm;
      clipped = mw.clipped;
      rotor = mw.rotor_thrust_n;
    }
    if (!std::isfinite(thrust) || !tau.allFinite()) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite command at t = %.6g s", t));
      break;
    }

    StepObservation ob;
    ob.t = t;
    ob.interval_s = k < n ? dt : 0.0;
    ob.error = err;
    ob.yaw_error = bt.e.z();
    ob.att_error = (R.col(2) - tc.b3d).norm();
    ob.thrust = thrust;
    ob.torque = tau;
    ob.rotor_clipped = clipped;
    ob.nu_saturated = tc.outer_saturated;
    ob.gain = as.gain;
    ob.r33 = R(2, 2);
    acc.observe(ob);

    if (trace && (k % trace->stride == 0 || k == n)) {
      trace->put(c_t, t);
      trace->put(c_p, Eigen::Vector3d(s.p()));
      trace->put(c_pr, ref.p);
      trace->put(c_v, Eigen::Vector3d(s.v()));
      trace->put(c_eu, rotation_to_euler(R));
      const Eigen::Vector2d rp = roll_pitch_of_b3(tc.b3d, ref.yaw);
      trace->put(c_eur, Eigen::Vector3d(rp.x(), rp.y(), ref.yaw));
      trace->put(c_b3d, tc.b3d);
      trace->put(c_w, w);
      trace->put(c_T, thrust);
      trace->put(c_tau, tau);
      trace->put(c_gain, as.gain);
      trace->put(c_nu, tc.nu);
      if (use_mixer) trace->put(c_rot, rotor);
    }
    if (k == n) break;

    // Controller states advance once per control period.
    chi += dt * e_p;
    filter.step(fs, b3d_xy);
    attitude_update<AL>(as, bt, ag, dt);

    // Plant: RK4 with the command held, disturbances at the stage times.
    QuadrotorInput in[3];
    for (int j = 0; j < sub; ++j) {
      const DisturbanceStages f_s = dF.at(t + j * h), t_s = dT.at(t + j * h);
      in[0] = {thrust, tau, f_s.start, t_s.start};
      in[1] = {thrust, tau, f_s.half, t_s.half};
      in[2] = {thrust, tau, f_s.end, t_s.end};
      const auto f = [&](int stage, const QuadrotorState::Vector& x) {
        return quadrotor_derivative(model, x, in[stage]);
      };
      s.x = rk4_step_staged(f, s.x, h);
      s.normalize();
    }
    ++res.steps;
  }
  res.simulated_s = static_cast<double>(res.steps) * dt;
  res.metrics = acc.finish(res.status, res.fail_time_s);
  return res;
}

}  // namespace quadmc
