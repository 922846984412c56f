#pragma once
// The rotational dynamics alone (`attitude` plant; dissertation 6.5.3, 7.5.3) tracking
// Euler references a sin(w t), as a plant of the closed loop (src/sim/closed_loop.hpp)
// on scalar type S. Tracking error = |Theta - Theta_d| (wrapped). Failures:
// |w|_inf > fail.rate_rad_s (diverged), R33 <= 0 (overturned,
// unless fail.overturn = false).

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "../failure_message.hpp"
#include "../lanes.hpp"
#include "../rk4.hpp"
#include "../trace_sink.hpp"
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

  static double hover_thrust(const Scenario&) { return 0.0; }
  /// The reference and the overturn check select code.
  static bool same_batch(const Scenario& a, const Scenario& b) {
    return lanes::same(a.attitude_reference.amplitude_rad, b.attitude_reference.amplitude_rad) &&
           lanes::same(a.attitude_reference.frequency_rad_s,
                       b.attitude_reference.frequency_rad_s) &&
           a.fail.overturn == b.fail.overturn;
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

  template <class S>
  struct On;
};

template <class S>
struct AttitudePlant::On {
  using Mask = qm::Mask<S>;
  using State = RotationalVector<S>;

  struct Model {
    std::array<const Scenario*, qm::width<S>> sc;
    QuadrotorModelT<S> body;
    DisturbanceStepperT<S> torque;
    const AttitudeReferenceParams& reference;  ///< shared by the lanes
    S rate_limit;                              ///< fail.rate_rad_s
    bool overturn;                             ///< fail.overturn
    Model(const Lanes<S>& in, double h)
        : sc(in.sc),
          body(lanes::gather(in, [](const Scenario& s) { return QuadrotorModel(s.vehicle); })),
          torque(lanes::gather(in,
                               [h](const Scenario& s) {
                                 return DisturbanceStepper(s.disturbance.torque, h);
                               })),
          reference(in[0].attitude_reference),
          rate_limit(lanes::gather(in, [](const Scenario& s) { return s.fail.rate_rad_s; })),
          overturn(lanes::uniform(in, [](const Scenario& s) { return s.fail.overturn; },
                                  "fail.overturn")) {
      lanes::uniform(in, [](const Scenario& s) { return s.attitude_reference.amplitude_rad; },
                     "the attitude reference");
      lanes::uniform(in, [](const Scenario& s) { return s.attitude_reference.frequency_rad_s; },
                     "the attitude reference");
    }
  };
  struct Output {
    Mat3<S> R;
    Vec3<S> w, euler;
    EulerReference ref;  ///< Euler reference and the outputs eta_d at t (shared)
    S error;             ///< |Theta - Theta_d| (wrapped) [rad]
  };
  using Command = Vec3<S>;  ///< torque [N m]
  using Applied = Vec3<S>;  ///< torque [N m] (no actuator model)
  struct Input {
    Vec3<S> torque_nm, torque_dist;
  };
  struct Columns {
    int eu, eur, w, tau;
  };

  static State initial_state(const Model&, const Lanes<S>& in) {
    return lanes::gather(in, [](const Scenario& s) {
      RotationalState x;
      Eigen::Map<Eigen::Quaterniond>(x.data()) = euler_to_quaternion(s.initial.euler_rad);
      x.segment<3>(4) = attitude_initial_rate(s, euler_to_rotation(s.initial.euler_rad));
      return x;
    });
  }

  static Output output(const Model& m, const State& x, double t) {
    Output y;
    y.R = Eigen::Map<const Eigen::Quaternion<S>>(x.data()).toRotationMatrix();
    y.w = x.template segment<3>(4);
    y.ref = evaluate_euler_reference(m.reference, t);
    // ZYX Euler angles lane by lane in double (rotation_to_euler, as traces).
    for (int l = 0; l < qm::width<S>; ++l) {
      const Eigen::Vector3d e = rotation_to_euler(qm::lane_of(y.R, l));
      for (int i = 0; i < 3; ++i) qm::set_lane(y.euler[i], l, e[i]);
    }
    Vec3<S> de = y.euler - y.ref.euler.template cast<S>();
    for (int i = 0; i < 3; ++i) de[i] = wrap_angle(de[i]);
    y.error = de.norm();
    return y;
  }

  static Mask failing(const Model& m, const Output& y) {
    const S rate = qm::max(qm::max(qm::abs(y.w[0]), qm::abs(y.w[1])), qm::abs(y.w[2]));
    Mask f = rate > m.rate_limit;
    if (m.overturn) f = f || !(y.R(2, 2) > 0.0);
    return f;
  }
  static bool check_lane(const Model& m, const Output& y, int i, double t,
                         SimulationResult& res) {
    const FailureLimits& fail = m.sc[static_cast<std::size_t>(i)]->fail;
    const double rate = qm::lane_of(y.w, i).cwiseAbs().maxCoeff();
    const double r33 = qm::lane(y.R(2, 2), i);
    if (rate > fail.rate_rad_s) {
      res.fail(
          Status::kDiverged, t,
          failure_message("|w|_inf = %.6g rad/s > fail.rate_rad_s = %.6g at t = %.6g s",
                          rate, fail.rate_rad_s, t));
      return true;
    }
    if (fail.overturn && !(r33 > 0.0)) {
      res.fail(Status::kOverturned, t,
               failure_message("R33 = %.6g <= 0 at t = %.6g s", r33, t));
      return true;
    }
    return false;
  }

  static Applied actuate(const Model&, const Command& c) { return c; }
  static Mask finite(const Applied& a) { return qm::all_finite(a); }

  static std::array<Input, 3> stage_inputs(const Model& m, const Applied& a, double t) {
    const DisturbanceStagesT<S> d = m.torque.at(t);
    return {Input{a, d.start}, Input{a, d.half}, Input{a, d.end}};
  }
  static void advance(const Model& m, State& x, const std::array<Input, 3>& in, double h) {
    const auto f = [&](int stage, const State& s) {
      const Input& i = in[static_cast<std::size_t>(stage)];
      return rotational_derivative(m.body, s, i.torque_nm, i.torque_dist);
    };
    x = rk4_step_staged(f, x, h);
    normalize_quaternion(x.data());
  }

  static void observe(const Model&, const Output& y, const Applied& a,
                      StepObservationT<S>& ob) {
    ob.error = y.error;
    const Eigen::Vector3d b3_ref = euler_to_rotation(y.ref.euler).col(2);
    ob.att_error = (y.R.col(2) - b3_ref.cast<S>()).norm();
    ob.torque = a;
    ob.r33 = y.R(2, 2);
  }

  static void declare(TraceSink<S>& tr, const Model&, Columns& c) {
    c.eu = tr.add_column("euler", 3, "rad");
    c.eur = tr.add_column("euler_ref", 3, "rad");
    c.w = tr.add_column("omega", 3, "rad/s");
    c.tau = tr.add_column("torque", 3, "N m");
  }
  static void record(TraceSink<S>& tr, const Columns& c, const Model&, const Output& y,
                     const Output&, const Command&, const Applied& a, double) {
    tr.put(c.eu, y.euler);
    tr.put(c.eur, y.ref.euler);
    tr.put(c.w, y.w);
    tr.put(c.tau, a);
  }
};

}  // namespace quadmc
