#pragma once
// The full rigid-body quadrotor (docs/design.md, "Plant"; dissertation (3.41)-(3.44))
// tracking a reference trajectory, as a plant of the closed loop
// (src/sim/closed_loop.hpp), on scalar type S (one sample for double, one per lane of a
// batch): quaternion attitude renormalised after every RK4 step, sinusoidal force and
// torque disturbances at the stage times, the rotor mixer as its actuator stage.
// Failures: |e_p| > fail.position_m or |w|_inf > fail.rate_rad_s (diverged), R33 <= 0
// (overturned, unless fail.overturn = false); with fail.oscillation, RMS |w| over the
// tail window above fail.oscillation_rate_rad_s (oscillating, src/sim/oscillation_check.hpp).
// The actuator stage (docs/design.md,
// "Actuators"): four actuator states after the rigid body's 13 (rotor thrusts with the
// mixer, else thrust and torques) follow their commands with the motor lag under RK4;
// with the lag off they are not integrated and the held command acts directly, so the
// body's states evolve bit for bit as without them. Sensors, wind and drag: "Sensors",
// "Wind and drag".

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../failure_message.hpp"
#include "../lanes.hpp"
#include "../rk4.hpp"
#include "../trace_sink.hpp"
#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/counter_normal.hpp"
#include "quadmc/math/lane_normal.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/gust_cache.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/model/rotor_mixer.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/trajectory.hpp"

namespace quadmc {

namespace lanes {
template <>
struct Gather<RotorMixer> {
  template <class S, class G>
  static RotorMixerT<S> to(const G& g) {
    return RotorMixerT<S>(g([](const RotorMixer& m) -> const auto& { return m.matrix(); }),
                          g([](const RotorMixer& m) -> const auto& { return m.inverse(); }),
                          g([](const RotorMixer& m) { return m.max_rotor_thrust_n(); }));
  }
};
}  // namespace lanes

struct QuadrotorPlant {
  static constexpr PlantKind kKind = PlantKind::kQuadrotor;
  static constexpr const char* kName = "quadrotor";
  static constexpr const char* kDefaultVariant = "rteel+asbs2";
  static constexpr int kGainWidth = 3;  ///< defined elements of the gain_* metrics

  /// m0 g: the hover thrust of the nominal mass [N] (thrust_l2's reference).
  static double hover_thrust(const Scenario& sc) { return sc.nominal.mass_kg * kGravity; }
  /// The rigid body's initial state (0..12: p, v, q, w as QuadrotorState).
  static QuadrotorState::Vector body_initial_state(const Scenario& sc);
  /// The failure checks on a sample's |e_p| [m], body rate [rad/s] and R33: records the
  /// failure in res and returns true when one fires (called for a lane that fails).
  static bool check_values(const FailureLimits& fail, double error,
                           const Eigen::Vector3d& w, double r33, double t,
                           SimulationResult& res);
  /// True when a and b (validated quadrotor scenarios) can share a batch: the settings
  /// that select the plant's code (the mixer, the lag, drag, turbulence, sensors and the
  /// overturn and oscillation checks as flags, the transport delay, the oscillation
  /// window) and the reference trajectory.
  static bool same_batch(const Scenario& a, const Scenario& b);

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

  /// The plant on scalar type S.
  template <class S>
  struct On;
};

template <class S>
struct QuadrotorPlant::On {
  using Mask = qm::Mask<S>;
  static constexpr int kWidth = qm::width<S>;
  /// Rigid body (0..12: p, v, q, w as QuadrotorState) and actuator states (13..16).
  using State = Eigen::Matrix<S, 17, 1>;
  using BodyState = Eigen::Matrix<S, 13, 1>;

  /// Commanded wrench.
  struct Command {
    S thrust_n{0.0};
    Vec3<S> torque_nm{Vec3<S>::Zero()};
  };
  /// Wrench after the rotor limits (the actuator command).
  struct Applied {
    S thrust_n;
    Vec3<S> torque_nm;
    Vec4<S> rotor_n;  ///< rotor thrusts (NaN without the mixer)
    Mask clipped;
    /// What the actuator states follow: rotor thrusts with the mixer, else (T, tau).
    Vec4<S> target;
  };

  static Applied actuate_with(bool use_mixer, const RotorMixerT<S>& mixer,
                              const Command& c) {
    if (!use_mixer)
      return {c.thrust_n, c.torque_nm, Vec4<S>::Constant(S(NAN)), Mask(false),
              Vec4<S>(c.thrust_n, c.torque_nm.x(), c.torque_nm.y(), c.torque_nm.z())};
    const MixedWrenchT<S> mw = mixer.apply(c.thrust_n, c.torque_nm);
    return {mw.thrust_n, mw.torque_nm, mw.rotor_thrust_n, mw.clipped, mw.rotor_thrust_n};
  }

  /// Constants of one run: the true rigid body, mixer, disturbances, reference, failure
  /// limits, actuator stage, wind and sensors of each lane.
  struct Model {
    std::array<const Scenario*, kWidth> sc;
    QuadrotorModelT<S> body;
    bool use_mixer;
    RotorMixerT<S> mixer;  ///< identity matrix without the mixer
    DisturbanceStepperT<S> force, torque;
    const TrajectoryParams& trajectory;  ///< shared by the lanes
    S position_limit, rate_limit;        ///< fail.position_m, fail.rate_rad_s
    bool overturn;                       ///< fail.overturn
    bool lag;                            ///< motor lag on
    S motor_tau_s;                       ///< the lag [s]
    Applied trim;  ///< hover command of the nominal mass (before t = delay_s)
    bool drag;     ///< rotor drag on (then the wind acts)
    Vec3<S> drag_kg_s, wind_mean;
    double gust_h;  ///< spacing of `gust` [s] (the plant step)
    /// Dryden gust velocity (NED) at t = j gust_h, j = 0 .. steps substeps + 1, per lane:
    /// one realisation per case, from the case's noise_seed (empty without turbulence).
    /// Shared with the other variants of the case (model/gust_cache.hpp).
    std::array<GustSeries, kWidth> gust;
    bool turbulence;
    bool sensed;  ///< the controller sees measure(), not the true state
    Vec3<S> position_std, velocity_std, attitude_std, rate_std, gyro_bias;
    std::array<std::uint64_t, kWidth> sensor_seed;  ///< counter streams of the noise

    Model(const Lanes<S>& in, double h)
        : sc(in.sc),
          body(lanes::gather(in, [](const Scenario& s) { return QuadrotorModel(s.vehicle); })),
          use_mixer(lanes::uniform(in, [](const Scenario& s) { return s.vehicle.mixer; },
                                   "vehicle.mixer")),
          mixer(lanes::gather(in,
                              [&](const Scenario& s) {
                                return use_mixer ? RotorMixer(s.vehicle) : RotorMixer();
                              })),
          force(lanes::gather(in,
                              [h](const Scenario& s) {
                                return DisturbanceStepper(s.disturbance.force, h);
                              })),
          torque(lanes::gather(in,
                               [h](const Scenario& s) {
                                 return DisturbanceStepper(s.disturbance.torque, h);
                               })),
          trajectory(in[0].trajectory),
          position_limit(lanes::gather(in, [](const Scenario& s) { return s.fail.position_m; })),
          rate_limit(lanes::gather(in, [](const Scenario& s) { return s.fail.rate_rad_s; })),
          overturn(lanes::uniform(in, [](const Scenario& s) { return s.fail.overturn; },
                                  "fail.overturn")),
          lag(lanes::uniform(in, [](const Scenario& s) { return s.actuator.motor_tau_s > 0.0; },
                             "actuator.motor_tau_s (on or off)")),
          motor_tau_s(lanes::gather(in, [](const Scenario& s) { return s.actuator.motor_tau_s; })),
          trim(actuate_with(use_mixer, mixer,
                            Command{lanes::gather(in,
                                                  [](const Scenario& s) {
                                                    return QuadrotorPlant::hover_thrust(s);
                                                  }),
                                    Vec3<S>::Zero()})),
          drag(lanes::uniform(in, [](const Scenario& s) { return s.wind.drag(); },
                              "wind.drag_kg_s (on or off)")),
          drag_kg_s(lanes::gather(in, [](const Scenario& s) { return s.wind.drag_kg_s; })),
          wind_mean(lanes::gather(in, [](const Scenario& s) { return s.wind.mean_m_s; })),
          gust_h(h),
          sensed(lanes::uniform(in, [](const Scenario& s) { return s.sensor.active(); },
                                "sensor (on or off)")),
          position_std(lanes::gather(in, [](const Scenario& s) { return s.sensor.position_std_m; })),
          velocity_std(lanes::gather(in, [](const Scenario& s) { return s.sensor.velocity_std_m_s; })),
          attitude_std(lanes::gather(in, [](const Scenario& s) { return s.sensor.attitude_std_rad; })),
          rate_std(lanes::gather(in, [](const Scenario& s) { return s.sensor.rate_std_rad_s; })),
          gyro_bias(lanes::gather(in, [](const Scenario& s) { return s.sensor.gyro_bias_rad_s; })) {
      lanes::uniform(in, [](const Scenario& s) { return s.trajectory; },
                     "the reference trajectory");
      bool any_gust = false;
      for (int i = 0; i < kWidth; ++i) {
        const Scenario& s = in[i];
        const std::size_t n = static_cast<std::size_t>(s.steps()) *
                                  static_cast<std::size_t>(s.sim.substeps) +
                              2;
        auto& g = gust[static_cast<std::size_t>(i)];
        if (i > 0 && in.sc[static_cast<std::size_t>(i)] == in.sc[0])
          g = gust[0];  // a padding lane: lane 0's realisation
        else
          g = shared_wind_gusts(s.wind, h, n, s.noise_seed ^ 0x647279'64656eULL);
        if (i > 0 && g->empty() != gust[0]->empty())
          throw NotUniform("lanes of one batch differ in wind turbulence (on or off)");
        any_gust = any_gust || !g->empty();
        sensor_seed[static_cast<std::size_t>(i)] =
            splitmix_mix(s.noise_seed ^ 0x73656e736f72ULL);
      }
      turbulence = any_gust;
    }
    /// Air velocity (NED) at time t [s]: the mean wind plus the gust, linearly
    /// interpolated between its samples.
    Vec3<S> air(double t) const {
      if (!turbulence) return wind_mean;
      const std::size_t len = gust[0]->size();
      const double pos = std::max(0.0, t / gust_h);
      const std::size_t i = std::min(static_cast<std::size_t>(pos + 1e-9), len - 2);
      const double f = std::clamp(pos - static_cast<double>(i), 0.0, 1.0);
      Vec3<S> g0, g1;
      for (int k = 0; k < 3; ++k) {
        S a(0.0), b(0.0);
        for (int l = 0; l < kWidth; ++l) {
          const std::vector<Eigen::Vector3d>& g = *gust[static_cast<std::size_t>(l)];
          qm::set_lane(a, l, g[i][k]);
          qm::set_lane(b, l, g[i + 1][k]);
        }
        g0[k] = a;
        g1[k] = b;
      }
      return wind_mean + (1.0 - f) * g0 + f * g1;
    }
  };

  /// What the loop, the metrics and the controller see at a control sample.
  struct Output {
    Vec3<S> p, v, w;       ///< position, velocity (inertial), body rate
    Mat3<S> R;             ///< R_IB
    ReferencePoint ref;    ///< reference trajectory at t (shared by the lanes)
    Vec3<S> e_p, e_v;      ///< tracking errors p - p_d, v - p_d'
    S error;               ///< |e_p| [m]
    Vec4<S> act;           ///< actuator states (used with the motor lag)
    /// Heading error: ZYX yaw of R minus psi_d, wrapped to (-pi, pi] [rad].
    S yaw_error() const { return wrap_angle(S(qm::atan2(R(1, 0), R(0, 0)) - ref.yaw)); }
  };
  /// The inputs of one RK4 step at its three stage times (start, half, end): the
  /// applied command held over the step (its wrench, the actuator target), the
  /// disturbances and (with drag) the air velocity. A view of the applied command, which
  /// outlives the step: the loop copies nothing per stage.
  struct Stages {
    const Applied* applied;
    DisturbanceStagesT<S> force, torque;
    std::array<Vec3<S>, 3> air;  ///< with drag only
  };
  struct Columns {
    int p, pr, v, eu, w, T, tau, rot;
    int wind{-1};                          ///< air velocity (drag on)
    int pm{-1}, vm{-1}, eum{-1}, wm{-1};   ///< what the controller received (sensors on)
    int Tc{-1}, tauc{-1}, rotc{-1};        ///< the command (an actuator stage on)
  };

  static State initial_state(const Model& m, const Lanes<S>& in) {
    State x;
    x.template head<13>() = lanes::gather(in, [](const Scenario& s) {
      return QuadrotorPlant::body_initial_state(s);
    });
    x.template tail<4>() = m.trim.target;  // motors at the hover command
    return x;
  }

  static Output output(const Model& m, const State& x, double t) {
    Output y;
    y.p = x.template segment<3>(0);
    y.v = x.template segment<3>(3);
    y.w = x.template segment<3>(10);
    y.R = Eigen::Map<const Eigen::Quaternion<S>>(x.data() + 6).toRotationMatrix();
    y.ref = evaluate_trajectory(m.trajectory, t);
    y.e_p = y.p - y.ref.p.template cast<S>();
    y.e_v = y.v - y.ref.v.template cast<S>();
    y.error = y.e_p.norm();
    y.act = x.template tail<4>();
    return y;
  }

  /// What the controller sees at sample k (docs/design.md, "Sensors"): the true output
  /// with white Gaussian noise on p, v and w, a constant gyro bias, the attitude rotated
  /// by a small random rotation about the body axes, and the tracking errors of the
  /// measured p and v. Deviates 12 k .. 12 k + 11 of each lane's sensor stream.
  static Output measure(const Model& m, const Output& y, long k) {
    Output z = y;
    const std::uint64_t base = static_cast<std::uint64_t>(k) * 12;
    const std::uint64_t* seed = m.sensor_seed.data();
    Vec3<S> th;
    for (int i = 0; i < 3; ++i) {
      z.p[i] += m.position_std[i] * qm::lane_normal<S>(seed, base + i);
      z.v[i] += m.velocity_std[i] * qm::lane_normal<S>(seed, base + 3 + i);
      th[i] = m.attitude_std[i] * qm::lane_normal<S>(seed, base + 6 + i);
      z.w[i] += m.gyro_bias[i] + m.rate_std[i] * qm::lane_normal<S>(seed, base + 9 + i);
    }
    const S angle = th.norm();
    const Mask turned = angle > 0.0;
    if (qm::any(turned)) {
      // exp([theta]x) by Eigen's AngleAxis formula, on S: axis = theta / angle (lanes at
      // angle 0 keep the true attitude below).
      const Vec3<S> axis = th / qm::select(turned, angle, S(1.0));
      const Vec3<S> sin_axis = qm::sin(angle) * axis;
      const S c = qm::cos(angle);
      const Vec3<S> cos1_axis = (1.0 - c) * axis;
      Mat3<S> Rn;
      S t = cos1_axis.x() * axis.y();
      Rn(0, 1) = t - sin_axis.z();
      Rn(1, 0) = t + sin_axis.z();
      t = cos1_axis.x() * axis.z();
      Rn(0, 2) = t + sin_axis.y();
      Rn(2, 0) = t - sin_axis.y();
      t = cos1_axis.y() * axis.z();
      Rn(1, 2) = t - sin_axis.x();
      Rn(2, 1) = t + sin_axis.x();
      for (int i = 0; i < 3; ++i) Rn(i, i) = cos1_axis[i] * axis[i] + c;
      z.R = qm::select(turned, Mat3<S>(y.R * Rn), y.R);
    }
    z.e_p = z.p - z.ref.p.template cast<S>();
    z.e_v = z.v - z.ref.v.template cast<S>();
    z.error = z.e_p.norm();
    return z;
  }

  /// The lanes where a failure check fires (QuadrotorPlant::check_values).
  static Mask failing(const Model& m, const Output& y) {
    const S rate = qm::max(qm::max(qm::abs(y.w[0]), qm::abs(y.w[1])), qm::abs(y.w[2]));
    Mask f = (y.error > m.position_limit) || (rate > m.rate_limit);
    if (m.overturn) f = f || !(y.R(2, 2) > 0.0);
    return f;
  }
  /// |w|^2 of the true body rate (the sustained-oscillation check).
  static S oscillation_sq(const Output& y) {
    return y.w[0] * y.w[0] + y.w[1] * y.w[1] + y.w[2] * y.w[2];
  }
  /// The failure of lane i (one where failing() holds), recorded in res.
  static bool check_lane(const Model& m, const Output& y, int i, double t,
                         SimulationResult& res) {
    return check_values(m.sc[static_cast<std::size_t>(i)]->fail, qm::lane(y.error, i),
                        qm::lane_of(y.w, i), qm::lane(y.R(2, 2), i), t, res);
  }

  static Applied actuate(const Model& m, const Command& c) {
    return actuate_with(m.use_mixer, m.mixer, c);
  }
  static Mask finite(const Applied& a) {
    return qm::isfinite(a.thrust_n) && qm::all_finite(a.torque_nm);
  }

  static Stages stage_inputs(const Model& m, const Applied& a, double t) {
    return inputs_of(m, a, m.force.at(t), m.torque.at(t), t, m.gust_h);
  }
  /// Stage inputs of a step of any length hh (split at an actuator switching instant).
  static Stages stage_inputs_span(const Model& m, const Applied& a, double t, double hh) {
    return inputs_of(m, a, m.force.at_span(t, hh), m.torque.at_span(t, hh), t, hh);
  }
  static Stages inputs_of(const Model& m, const Applied& a, const DisturbanceStagesT<S>& f,
                          const DisturbanceStagesT<S>& q, double t, double hh) {
    Stages in{&a, f, q, {}};
    if (m.drag) in.air = {m.air(t), m.air(t + 0.5 * hh), m.air(t + hh)};
    return in;
  }
  /// The body's input at stage 0 (start), 1 (half) or 2 (end) under the wrench of thrust
  /// and torque.
  static QuadrotorInputT<S> body_input(const Stages& in, int stage, const S& thrust,
                                       const Vec3<S>& torque) {
    QuadrotorInputT<S> u;
    u.thrust_n = thrust;
    u.torque_nm = torque;
    u.force_dist = stage == 0 ? in.force.start : stage == 1 ? in.force.half : in.force.end;
    u.torque_dist =
        stage == 0 ? in.torque.start : stage == 1 ? in.torque.half : in.torque.end;
    return u;
  }
  /// The rigid body's derivative under input `in` and the wrench `u` (rotor drag added
  /// when on: F = -R D R^T (v - w) on the airspeed, docs/design.md, "Wind and drag", as
  /// an acceleration of the true mass).
  static BodyState body_derivative(const Model& m, const BodyState& xb, const Stages& in,
                                   int stage, QuadrotorInputT<S> u) {
    if (m.drag) {
      const Mat3<S> R =
          Eigen::Map<const Eigen::Quaternion<S>>(xb.data() + 6).toRotationMatrix();
      const Vec3<S> vb = R.transpose() * (xb.template segment<3>(3) -
                                          in.air[static_cast<std::size_t>(stage)]);
      u.force_dist += -(R * m.drag_kg_s.cwiseProduct(vb)) / m.body.mass_kg;
    }
    return quadrotor_derivative(m.body, xb, u);
  }
  /// One RK4 step of length hh under the stage inputs, then the quaternion normalised:
  /// with the lag, of all 17 states (the body feels the wrench M a of the actuator states
  /// a, M the mixer matrix, the identity without the mixer; each state lags toward its
  /// target); without it, of the 13 body states under the held wrench (the actuator
  /// states, whose derivative would be 0, are left as they are).
  static void advance(const Model& m, State& x, const Stages& in, double hh) {
    if (m.lag) {
      const auto f = [&](int stage, const State& s) {
        const Vec4<S> a = s.template tail<4>();
        const Vec4<S> wrench = m.mixer.matrix() * a;
        State xd;
        xd.template head<13>() =
            body_derivative(m, s.template head<13>(), in, stage,
                            body_input(in, stage, wrench[0], wrench.template tail<3>()));
        xd.template tail<4>() = (in.applied->target - a) / m.motor_tau_s;
        return xd;
      };
      x = rk4_step_staged(f, x, hh);
    } else {
      const Applied& a = *in.applied;
      const auto f = [&](int stage, const BodyState& s) {
        return body_derivative(m, s, in, stage,
                               body_input(in, stage, a.thrust_n, a.torque_nm));
      };
      x.template head<13>() = rk4_step_staged(f, BodyState(x.template head<13>()), hh);
    }
    project(x);
  }
  /// The quaternion normalised as Eigen's normalize() (left alone at norm 0).
  static void project(State& x) { normalize_quaternion(x.data() + 6); }
  /// The wrench acting at a sample: the actuator states' with the lag, else the
  /// (delayed) command's.
  static void acting(const Model& m, const Output& y, const Applied& a, S& thrust,
                     Vec3<S>& torque, Vec4<S>& rotor) {
    if (m.lag) {
      const Vec4<S> w = m.mixer.matrix() * y.act;
      thrust = w[0];
      torque = w.template tail<3>();
      rotor = m.use_mixer ? y.act : Vec4<S>::Constant(S(NAN));
    } else {
      thrust = a.thrust_n;
      torque = a.torque_nm;
      rotor = a.rotor_n;
    }
  }

  static void observe(const Model& m, const Output& y, const Applied& a,
                      StepObservationT<S>& ob) {
    ob.error = y.error;
    Vec4<S> rotor;
    acting(m, y, a, ob.thrust, ob.torque, rotor);
    ob.rotor_clipped = a.clipped;
    ob.r33 = y.R(2, 2);
  }

  /// Whether the input acting on the body can differ from the controller's command: a
  /// mixer (clipping), a motor lag or a transport delay.
  static bool staged(const Model& m) {
    return m.use_mixer || m.lag || m.sc[0]->actuator.delay_s > 0.0;
  }
  /// The columns: the true state and reference; thrust, torque (and rotor thrusts) acting
  /// on the body (after the mixer, the delay and the lag); with drag the air velocity;
  /// with sensors what the controller received; with an actuator stage the command.
  static void declare(TraceSink<S>& tr, const Model& m, Columns& c) {
    c.p = tr.add_column("position", 3, "m");
    c.pr = tr.add_column("position_ref", 3, "m");
    c.v = tr.add_column("velocity", 3, "m/s");
    c.eu = tr.add_column("euler", 3, "rad");
    c.w = tr.add_column("omega", 3, "rad/s");
    c.T = tr.add_column("thrust", 1, "N");
    c.tau = tr.add_column("torque", 3, "N m");
    if (m.use_mixer) c.rot = tr.add_column("rotor_thrust", 4, "N");
    if (m.drag) c.wind = tr.add_column("wind", 3, "m/s");
    if (m.sensed) {
      c.pm = tr.add_column("position_measured", 3, "m");
      c.vm = tr.add_column("velocity_measured", 3, "m/s");
      c.eum = tr.add_column("euler_measured", 3, "rad");
      c.wm = tr.add_column("omega_measured", 3, "rad/s");
    }
    if (staged(m)) {
      c.Tc = tr.add_column("thrust_command", 1, "N");
      c.tauc = tr.add_column("torque_command", 3, "N m");
      if (m.use_mixer) c.rotc = tr.add_column("rotor_thrust_command", 4, "N");
    }
  }
  static void record(TraceSink<S>& tr, const Columns& c, const Model& m, const Output& y,
                     const Output& seen, const Command& command, const Applied& a,
                     double t) {
    tr.put(c.p, y.p);
    tr.put(c.pr, y.ref.p);
    tr.put(c.v, y.v);
    tr.put_each(c.eu, [&](int i) { return rotation_to_euler(qm::lane_of(y.R, i)); });
    tr.put(c.w, y.w);
    S thrust;
    Vec3<S> torque;
    Vec4<S> rotor;
    acting(m, y, a, thrust, torque, rotor);
    tr.put(c.T, thrust);
    tr.put(c.tau, torque);
    if (m.use_mixer) tr.put(c.rot, rotor);
    if (m.drag) tr.put(c.wind, m.air(t));
    if (m.sensed) {
      tr.put(c.pm, seen.p);
      tr.put(c.vm, seen.v);
      tr.put_each(c.eum, [&](int i) { return rotation_to_euler(qm::lane_of(seen.R, i)); });
      tr.put(c.wm, seen.w);
    }
    if (staged(m)) {
      tr.put(c.Tc, command.thrust_n);
      tr.put(c.tauc, command.torque_nm);
      if (m.use_mixer) tr.put(c.rotc, actuate(m, command).rotor_n);  // the rotor setpoints
    }
  }
};

inline QuadrotorState::Vector QuadrotorPlant::body_initial_state(const Scenario& sc) {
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

inline bool QuadrotorPlant::check_values(const FailureLimits& fail, double error,
                                         const Eigen::Vector3d& w, double r33, double t,
                                         SimulationResult& res) {
  const double rate = w.cwiseAbs().maxCoeff();
  if (error > fail.position_m || rate > fail.rate_rad_s) {
    res.fail(Status::kDiverged, t,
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

inline bool QuadrotorPlant::same_batch(const Scenario& a, const Scenario& b) {
  using lanes::same;
  return same(a.trajectory, b.trajectory) && a.fail.overturn == b.fail.overturn &&
         a.fail.oscillation == b.fail.oscillation &&
         (!a.fail.oscillation ||
          a.fail.oscillation_samples(a.sim.controller_rate_hz) ==
              b.fail.oscillation_samples(b.sim.controller_rate_hz)) &&
         a.vehicle.mixer == b.vehicle.mixer &&
         (a.actuator.motor_tau_s > 0.0) == (b.actuator.motor_tau_s > 0.0) &&
         same(a.actuator.delay_s, b.actuator.delay_s) && a.wind.drag() == b.wind.drag() &&
         a.wind.turbulence() == b.wind.turbulence() &&
         a.sensor.active() == b.sensor.active();
}

}  // namespace quadmc
