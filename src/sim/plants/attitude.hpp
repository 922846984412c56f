#pragma once
// The rotational dynamics alone (`attitude` plant; dissertation 6.5.3, 7.5.3) tracking
// Euler references a sin(w t), as a plant of the closed-loop skeleton
// (src/sim/closed_loop.hpp). Tracking error = |Theta - Theta_d| (wrapped). Failures:
// |w|_inf > fail.rate_rad_s (diverged), R33 <= 0 (overturned,
// unless fail.overturn = false).

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "../failure_message.hpp"
#include "euler_reference.hpp"
#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/theory_checks.hpp"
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

struct AttitudePlant {
  static constexpr PlantKind kKind = PlantKind::kAttitude;
  static constexpr const char* kName = "attitude";
  static constexpr const char* kDefaultVariant = "asbs2";
  static constexpr int kGainWidth = 3;  ///< defined elements of the gain_* metrics
  using State = RotationalState;

  struct Model {
    QuadrotorModel body;
    DisturbanceStepper torque;
    const AttitudeReferenceParams& reference;
    const FailureLimits& fail;
    Model(const Scenario& sc, double h)
        : body(sc.vehicle),
          torque(sc.disturbance.torque, h),
          reference(sc.attitude_reference),
          fail(sc.fail) {}
  };
  struct Output {
    Eigen::Matrix3d R;
    Eigen::Vector3d w, euler;
    EulerReference ref;  ///< Euler reference and the outputs eta_d at t
    double error;        ///< |Theta - Theta_d| (wrapped) [rad]
  };
  using Command = Eigen::Vector3d;  ///< torque [N m]
  using Applied = Eigen::Vector3d;  ///< torque [N m] (no actuator model)
  struct Input {
    Eigen::Vector3d torque_nm, torque_dist;
  };
  struct Columns {
    int eu, eur, w, tau;
  };

  static double hover_thrust(const Scenario&) { return 0.0; }

  static State initial_state(const Model&, const Scenario& sc) {
    State x;
    Eigen::Map<Eigen::Quaterniond>(x.data()) = euler_to_quaternion(sc.initial.euler_rad);
    x.segment<3>(4) = attitude_initial_rate(sc, euler_to_rotation(sc.initial.euler_rad));
    return x;
  }

  static Output output(const Model& m, const State& x, double t) {
    Output y;
    y.R = Eigen::Map<const Eigen::Quaterniond>(x.data()).toRotationMatrix();
    y.w = x.segment<3>(4);
    y.ref = evaluate_euler_reference(m.reference, t);
    y.euler = rotation_to_euler(y.R);
    Eigen::Vector3d de = y.euler - y.ref.euler;
    for (int i = 0; i < 3; ++i) de[i] = wrap_angle(de[i]);
    y.error = de.norm();
    return y;
  }

  static bool check(const Model& m, const Output& y, double t, SimulationResult& res) {
    const double rate = y.w.cwiseAbs().maxCoeff();
    if (rate > m.fail.rate_rad_s) {
      res.fail(
          Status::kDiverged, t,
          failure_message("|w|_inf = %.6g rad/s > fail.rate_rad_s = %.6g at t = %.6g s",
                          rate, m.fail.rate_rad_s, t));
      return true;
    }
    if (m.fail.overturn && !(y.R(2, 2) > 0.0)) {
      res.fail(Status::kOverturned, t,
               failure_message("R33 = %.6g <= 0 at t = %.6g s", y.R(2, 2), t));
      return true;
    }
    return false;
  }

  static Applied actuate(const Model&, const Command& c) { return c; }
  static bool finite(const Applied& a) { return qm::all_finite(a); }

  static std::array<Input, 3> stage_inputs(const Model& m, const Applied& a, double t) {
    const DisturbanceStages d = m.torque.at(t);
    return {Input{a, d.start}, Input{a, d.half}, Input{a, d.end}};
  }
  static State derivative(const Model& m, const State& x, const Input& in) {
    return rotational_derivative(m.body, x, in.torque_nm, in.torque_dist);
  }
  static void project(State& x) { x.head<4>().normalize(); }

  static void observe(const Model&, const Output& y, const Applied& a,
                      StepObservation& ob) {
    ob.error = y.error;
    ob.att_error = (y.R.col(2) - euler_to_rotation(y.ref.euler).col(2)).norm();
    ob.torque = a;
    ob.r33 = y.R(2, 2);
  }

  static void declare(Trace& tr, const Model&, Columns& c) {
    c.eu = tr.add_column("euler", 3, "rad");
    c.eur = tr.add_column("euler_ref", 3, "rad");
    c.w = tr.add_column("omega", 3, "rad/s");
    c.tau = tr.add_column("torque", 3, "N m");
  }
  static void record(Trace& tr, const Columns& c, const Model&, const Output& y,
                     const Applied& a, double) {
    tr.put(c.eu, y.euler);
    tr.put(c.eur, y.ref.euler);
    tr.put(c.w, y.w);
    tr.put(c.tau, a);
  }

  /// Tracking error |Theta - Theta_d| [rad] in the pos_* metrics; no thrust, no
  /// translational law.
  static bool metric_applies(Metric m) {
    return m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax ||
           m == Metric::kSettleTime || m == Metric::kYawRms || m == Metric::kAttRms ||
           m == Metric::kTorqueMax || m == Metric::kEffortL2 || m == Metric::kTorqueTv ||
           m == Metric::kGainFinal || m == Metric::kGainMax || m == Metric::kGainMean ||
           m == Metric::kR33Min || m == Metric::kFailTime;
  }
  static const char* metric_unit(Metric m) {
    const bool pos =
        m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax;
    return pos ? "rad" : metric_info(m).unit;
  }
  static void theory_checks(const Scenario& sc, std::vector<TheoryCheck>& out) {
    attitude_discrete_check(sc, out);
  }
};

}  // namespace quadmc
