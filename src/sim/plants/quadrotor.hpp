#pragma once
// The full rigid-body quadrotor (docs/design.md, "Plant"; dissertation (3.41)-(3.44))
// tracking a reference trajectory, as a plant of the closed-loop skeleton
// (src/sim/closed_loop.hpp): quaternion attitude renormalised after every RK4 step,
// sinusoidal force and torque disturbances at the stage times, the rotor mixer as its
// actuator stage. Failures: |e_p| > fail.position_m or |w|_inf > fail.rate_rad_s
// (diverged), R33 <= 0 (overturned,
// unless fail.overturn = false). The actuator stage (docs/design.md, "Actuators"): four
// actuator states after the rigid body's 13 (rotor thrusts with the mixer, else thrust
// and torques) follow their commands with the motor lag under RK4; with the lag off they
// are unused (derivative 0) and the held command acts directly, so the body's states
// evolve bit for bit as without them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "../failure_message.hpp"
#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/counter_normal.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/model/rotor_mixer.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/trajectory.hpp"

namespace quadmc {

struct QuadrotorPlant {
  static constexpr PlantKind kKind = PlantKind::kQuadrotor;
  static constexpr const char* kName = "quadrotor";
  static constexpr const char* kDefaultVariant = "rteel+asbs2";
  static constexpr int kGainWidth = 3;  ///< defined elements of the gain_* metrics
  /// Rigid body (0..12: p, v, q, w as QuadrotorState) and actuator states (13..16).
  using State = Eigen::Matrix<double, 17, 1>;

  /// Commanded wrench.
  struct Command {
    double thrust_n{0.0};
    Eigen::Vector3d torque_nm{Eigen::Vector3d::Zero()};
  };
  /// Wrench after the rotor limits (the actuator command).
  struct Applied {
    double thrust_n;
    Eigen::Vector3d torque_nm;
    Eigen::Vector4d rotor_n;  ///< rotor thrusts (NaN without the mixer)
    bool clipped;
    /// What the actuator states follow: rotor thrusts with the mixer, else (T, tau).
    Eigen::Vector4d target;
  };

  /// Constants of one simulation: the true rigid body, mixer, disturbances, reference,
  /// actuator stage.
  struct Model {
    QuadrotorModel body;
    bool use_mixer;
    RotorMixer mixer;  ///< identity matrix without the mixer
    DisturbanceStepper force, torque;
    const TrajectoryParams& trajectory;
    const FailureLimits& fail;
    double motor_tau_s;  ///< 0: no lag
    Applied trim;        ///< hover command of the nominal mass (before t = delay_s)
    bool drag;           ///< rotor drag on (then the wind acts)
    Eigen::Vector3d drag_kg_s, wind_mean;
    double gust_h;  ///< spacing of `gust` [s] (the plant step)
    /// Dryden gust velocity (NED) at t = j gust_h, j = 0 .. steps substeps + 1: one
    /// realisation per case, from the case's noise_seed (empty without turbulence).
    std::vector<Eigen::Vector3d> gust;
    SensorParams sensor;        ///< measurement noise and gyro bias
    bool sensed;                ///< the controller sees measure(), not the true state
    std::uint64_t sensor_seed;  ///< counter stream of the measurement noise
    Model(const Scenario& sc, double h)
        : body(sc.vehicle),
          use_mixer(sc.vehicle.mixer),
          mixer(use_mixer ? RotorMixer(sc.vehicle) : RotorMixer()),
          force(sc.disturbance.force, h),
          torque(sc.disturbance.torque, h),
          trajectory(sc.trajectory),
          fail(sc.fail),
          motor_tau_s(sc.actuator.motor_tau_s),
          trim(actuate_with(use_mixer, mixer,
                            Command{hover_thrust(sc), Eigen::Vector3d::Zero()})),
          drag(sc.wind.drag()),
          drag_kg_s(sc.wind.drag_kg_s),
          wind_mean(sc.wind.mean_m_s),
          gust_h(h),
          gust(wind_gusts(sc.wind, h,
                          static_cast<std::size_t>(sc.steps()) *
                                  static_cast<std::size_t>(sc.sim.substeps) +
                              2,
                          sc.noise_seed ^ 0x647279'64656eULL)),
          sensor(sc.sensor),
          sensed(sc.sensor.active()),
          sensor_seed(splitmix_mix(sc.noise_seed ^ 0x73656e736f72ULL)) {}
    /// Air velocity (NED) at time t [s]: the mean wind plus the gust, linearly
    /// interpolated between its samples.
    Eigen::Vector3d air(double t) const {
      if (gust.empty()) return wind_mean;
      const double pos = std::max(0.0, t / gust_h);
      const std::size_t i =
          std::min(static_cast<std::size_t>(pos + 1e-9), gust.size() - 2);
      const double f = std::clamp(pos - static_cast<double>(i), 0.0, 1.0);
      return wind_mean + (1.0 - f) * gust[i] + f * gust[i + 1];
    }
  };

  /// What the loop, the metrics and the controller see at a control sample.
  struct Output {
    Eigen::Vector3d p, v, w;   ///< position, velocity (inertial), body rate
    Eigen::Matrix3d R;         ///< R_IB
    ReferencePoint ref;        ///< reference trajectory at t
    Eigen::Vector3d e_p, e_v;  ///< tracking errors p - p_d, v - p_d'
    double error;              ///< |e_p| [m]
    Eigen::Vector4d act;       ///< actuator states (used with the motor lag)
    /// Heading error: ZYX yaw of R minus psi_d, wrapped to (-pi, pi] [rad].
    double yaw_error() const { return wrap_angle(qm::atan2(R(1, 0), R(0, 0)) - ref.yaw); }
  };
  /// Input at an RK4 stage: the rigid body's (wrench and disturbances), the actuator
  /// target and the air velocity (with drag).
  struct Input {
    QuadrotorInput body;
    Eigen::Vector4d target;
    Eigen::Vector3d air;
  };
  struct Columns {
    int p, pr, v, eu, w, T, tau, rot;
  };

  static double hover_thrust(const Scenario& sc) { return sc.nominal.mass_kg * kGravity; }

  static State initial_state(const Model& m, const Scenario& sc) {
    State x;
    x.head<13>() = body_initial_state(sc);
    x.tail<4>() = m.trim.target;  // motors at the hover command
    return x;
  }

  static QuadrotorState::Vector body_initial_state(const Scenario& sc) {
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
    return s.x;
  }

  static Output output(const Model& m, const State& x, double t) {
    Output y;
    y.p = x.segment<3>(0);
    y.v = x.segment<3>(3);
    y.w = x.segment<3>(10);
    y.R = Eigen::Map<const Eigen::Quaterniond>(x.data() + 6).toRotationMatrix();
    y.ref = evaluate_trajectory(m.trajectory, t);
    y.e_p = y.p - y.ref.p;
    y.e_v = y.v - y.ref.v;
    y.error = y.e_p.norm();
    y.act = x.tail<4>();
    return y;
  }

  /// What the controller sees at sample k (docs/design.md, "Sensors"): the true output
  /// with white Gaussian noise on p, v and w, a constant gyro bias, the attitude rotated
  /// by a small random rotation about the body axes, and the tracking errors of the
  /// measured p and v. Deviates 12 k .. 12 k + 11 of the case's sensor stream.
  static Output measure(const Model& m, const Output& y, long k) {
    Output z = y;
    const std::uint64_t base = static_cast<std::uint64_t>(k) * 12;
    const auto n = [&](int j) { return counter_normal(m.sensor_seed, base + j); };
    const SensorParams& s = m.sensor;
    Eigen::Vector3d th;
    for (int i = 0; i < 3; ++i) {
      z.p[i] += s.position_std_m[i] * n(i);
      z.v[i] += s.velocity_std_m_s[i] * n(3 + i);
      th[i] = s.attitude_std_rad[i] * n(6 + i);
      z.w[i] += s.gyro_bias_rad_s[i] + s.rate_std_rad_s[i] * n(9 + i);
    }
    const double angle = th.norm();
    if (angle > 0.0) z.R = y.R * Eigen::AngleAxisd(angle, th / angle).toRotationMatrix();
    z.e_p = z.p - z.ref.p;
    z.e_v = z.v - z.ref.v;
    z.error = z.e_p.norm();
    return z;
  }

  static bool check(const Model& m, const Output& y, double t, SimulationResult& res) {
    return check_values(m.fail, y.error, y.w, y.R(2, 2), t, res);
  }
  /// The failure checks on a sample's |e_p| [m], body rate [rad/s] and R33 (shared with
  /// the batched engine, which calls it for a lane that fails).
  static bool check_values(const FailureLimits& fail, double error,
                           const Eigen::Vector3d& w, double r33, double t,
                           SimulationResult& res) {
    const double rate = w.cwiseAbs().maxCoeff();
    if (error > fail.position_m || rate > fail.rate_rad_s) {
      res.fail(
          Status::kDiverged, t,
          error > fail.position_m
              ? failure_message("|e_p| = %.6g m > fail.position_m = %.6g at t = %.6g s",
                                error, fail.position_m, t)
              : failure_message(
                    "|w|_inf = %.6g rad/s > fail.rate_rad_s = %.6g at t = %.6g s", rate,
                    fail.rate_rad_s, t));
      return true;
    }
    if (fail.overturn && !(r33 > 0.0)) {
      res.fail(Status::kOverturned, t,
               failure_message("R33 = %.6g <= 0 at t = %.6g s", r33, t));
      return true;
    }
    return false;
  }

  static Applied actuate(const Model& m, const Command& c) {
    return actuate_with(m.use_mixer, m.mixer, c);
  }
  static Applied actuate_with(bool use_mixer, const RotorMixer& mixer, const Command& c) {
    if (!use_mixer)
      return {
          c.thrust_n, c.torque_nm, Eigen::Vector4d::Constant(NAN), false,
          Eigen::Vector4d(c.thrust_n, c.torque_nm.x(), c.torque_nm.y(), c.torque_nm.z())};
    const MixedWrench mw = mixer.apply(c.thrust_n, c.torque_nm);
    return {mw.thrust_n, mw.torque_nm, mw.rotor_thrust_n, mw.clipped, mw.rotor_thrust_n};
  }
  static bool finite(const Applied& a) {
    return std::isfinite(a.thrust_n) && qm::all_finite(a.torque_nm);
  }

  static std::array<Input, 3> stage_inputs(const Model& m, const Applied& a, double t) {
    return inputs_of(m, a, m.force.at(t), m.torque.at(t), t, m.gust_h);
  }
  /// Stage inputs of a step of any length hh (split at an actuator switching instant).
  static std::array<Input, 3> stage_inputs_span(const Model& m, const Applied& a,
                                                double t, double hh) {
    return inputs_of(m, a, m.force.at_span(t, hh), m.torque.at_span(t, hh), t, hh);
  }
  static std::array<Input, 3> inputs_of(const Model& m, const Applied& a,
                                        const DisturbanceStages& f,
                                        const DisturbanceStages& q, double t, double hh) {
    std::array<Input, 3> in{
        Input{{a.thrust_n, a.torque_nm, f.start, q.start}, a.target, {}},
        Input{{a.thrust_n, a.torque_nm, f.half, q.half}, a.target, {}},
        Input{{a.thrust_n, a.torque_nm, f.end, q.end}, a.target, {}}};
    if (m.drag) {
      in[0].air = m.air(t);
      in[1].air = m.air(t + 0.5 * hh);
      in[2].air = m.air(t + hh);
    }
    return in;
  }
  static State derivative(const Model& m, const State& x, const Input& in) {
    const QuadrotorState::Vector xb = x.head<13>();
    State xd;
    if (m.motor_tau_s > 0.0 || m.drag) {
      QuadrotorInput u = in.body;
      if (m.motor_tau_s > 0.0) {
        // The wrench of the actuator states (rotor thrusts through the mixer matrix, or
        // thrust and torques themselves), each state lagging toward its target.
        const Eigen::Vector4d a = x.tail<4>();
        const Eigen::Vector4d wrench = m.mixer.matrix() * a;
        u.thrust_n = wrench[0];
        u.torque_nm = wrench.tail<3>();
        xd.tail<4>() = (in.target - a) / m.motor_tau_s;
      } else {
        xd.tail<4>().setZero();
      }
      if (m.drag) {
        // Rotor drag F = -R D R^T (v - w) on the airspeed (docs/design.md, "Wind and
        // drag"), as an acceleration of the true mass.
        const Eigen::Matrix3d R =
            Eigen::Map<const Eigen::Quaterniond>(x.data() + 6).toRotationMatrix();
        const Eigen::Vector3d vb = R.transpose() * (x.segment<3>(3) - in.air);
        u.force_dist += -(R * m.drag_kg_s.cwiseProduct(vb)) / m.body.mass_kg;
      }
      xd.head<13>() = quadrotor_derivative(m.body, xb, u);
    } else {
      xd.head<13>() = quadrotor_derivative(m.body, xb, in.body);
      xd.tail<4>().setZero();
    }
    return xd;
  }
  /// The wrench acting at a sample: the actuator states' with the lag, else the
  /// (delayed) command's.
  static void acting(const Model& m, const Output& y, const Applied& a, double& thrust,
                     Eigen::Vector3d& torque, Eigen::Vector4d& rotor) {
    if (m.motor_tau_s > 0.0) {
      const Eigen::Vector4d w = m.mixer.matrix() * y.act;
      thrust = w[0];
      torque = w.tail<3>();
      rotor = m.use_mixer ? y.act : Eigen::Vector4d::Constant(NAN);
    } else {
      thrust = a.thrust_n;
      torque = a.torque_nm;
      rotor = a.rotor_n;
    }
  }
  static void project(State& x) {
    Eigen::Map<Eigen::Quaterniond>(x.data() + 6).normalize();
  }

  static void observe(const Model& m, const Output& y, const Applied& a,
                      StepObservation& ob) {
    ob.error = y.error;
    Eigen::Vector4d rotor;
    acting(m, y, a, ob.thrust, ob.torque, rotor);
    ob.rotor_clipped = a.clipped;
    ob.r33 = y.R(2, 2);
  }

  static void declare(Trace& tr, const Model& m, Columns& c) {
    c.p = tr.add_column("position", 3, "m");
    c.pr = tr.add_column("position_ref", 3, "m");
    c.v = tr.add_column("velocity", 3, "m/s");
    c.eu = tr.add_column("euler", 3, "rad");
    c.w = tr.add_column("omega", 3, "rad/s");
    c.T = tr.add_column("thrust", 1, "N");
    c.tau = tr.add_column("torque", 3, "N m");
    if (m.use_mixer) c.rot = tr.add_column("rotor_thrust", 4, "N");
  }
  static void record(Trace& tr, const Columns& c, const Model& m, const Output& y,
                     const Applied& a, double) {
    tr.put(c.p, y.p);
    tr.put(c.pr, y.ref.p);
    tr.put(c.v, y.v);
    tr.put(c.eu, rotation_to_euler(y.R));
    tr.put(c.w, y.w);
    double thrust;
    Eigen::Vector3d torque;
    Eigen::Vector4d rotor;
    acting(m, y, a, thrust, torque, rotor);
    tr.put(c.T, thrust);
    tr.put(c.tau, torque);
    if (m.use_mixer) tr.put(c.rot, rotor);
  }

  static bool metric_applies(Metric) { return true; }
  static const char* metric_unit(Metric m) { return metric_info(m).unit; }
  /// Translational conditions on the three axes, the no-overturn proposition, the
  /// discrete loop gains of the translational and attitude sliding terms.
  static void theory_checks(const Scenario& sc, std::vector<TheoryCheck>& out) {
    translational_theory_checks(sc, 3, out);
    overturn_theory_check(sc, out);
    translational_discrete_check(sc, 3, out);
    attitude_discrete_check(sc, out);
  }
};

}  // namespace quadmc
