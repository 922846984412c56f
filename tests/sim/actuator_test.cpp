// The actuator stage (docs/design.md, "Actuators"): the motor lag's step response is
// 1 - exp(-t / tau) to RK4 accuracy, and the transport delay applies the command
// sequence shifted by exactly d, a switching instant inside a plant step splitting it
// (checked against the closed-form vertical velocity of a level vehicle under a
// piecewise-constant thrust).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sim/plants/quadrotor.hpp"
#include "sim/rk4.hpp"

namespace quadmc {
namespace {

using Plant = QuadrotorPlant::On<double>;

// The plant of scenario sc (one lane).
struct OneModel {
  SimulationResult unused;
  Lanes<double> in;
  Plant::Model m;
  OneModel(const Scenario& sc, double h) : in(sc, nullptr, unused), m(in, h) {}
};

// Integrates the quadrotor plant for `steps` steps of length h with the command held.
Plant::State hold(const Plant::Model& m, Plant::State x, const Plant::Applied& a, double h,
                  int steps) {
  for (int k = 0; k < steps; ++k) Plant::advance(m, x, Plant::stage_inputs(m, a, k * h), h);
  return x;
}

TEST(MotorLag, StepResponseIsFirstOrderForWrenchAndRotorStates) {
  for (bool mixer : {false, true}) {
    Scenario sc;
    sc.vehicle.mixer = mixer;
    sc.actuator.motor_tau_s = 0.04;
    sc.validate();
    const double h = 1e-3, tau = sc.actuator.motor_tau_s;
    const OneModel one(sc, h);
    const Plant::Model& m = one.m;
    const Plant::State x0 = Plant::initial_state(m, one.in);
    // The actuator starts at the hover command of the nominal mass.
    EXPECT_NEAR(m.mixer.matrix().row(0).dot(x0.tail<4>()), sc.nominal.mass_kg * kGravity,
                1e-12);
    // Step to 1.3 x hover thrust with a small roll torque.
    const Plant::Applied step = Plant::actuate(
        m, {1.3 * sc.nominal.mass_kg * kGravity, Eigen::Vector3d(0.01, 0.0, 0.0)});
    for (int steps : {10, 40, 200}) {
      const Plant::State x = hold(m, x0, step, h, steps);
      const double t = steps * h, e = 1.0 - std::exp(-t / tau);
      for (int i = 0; i < 4; ++i) {
        const double expect = x0[13 + i] + (step.target[i] - x0[13 + i]) * e;
        EXPECT_NEAR(x[13 + i], expect, 1e-9 * std::max(1.0, std::fabs(expect)))
            << "mixer " << mixer << " state " << i << " t " << t;
      }
    }
  }
}

TEST(MotorLag, OffLeavesTheActuatorStatesAndTheBodyAsWithout) {
  Scenario sc;
  sc.validate();
  const double h = 1e-3;
  const OneModel one(sc, h);
  const Plant::Model& m = one.m;
  const Plant::State x0 = Plant::initial_state(m, one.in);
  const Plant::Applied a = Plant::actuate(m, {7.0, {0.01, 0.0, 0.0}});
  const Plant::State x = hold(m, x0, a, h, 100);
  EXPECT_EQ(x.tail<4>(), x0.tail<4>());  // unused
  // The body feels the command at once: roll rate after 0.1 s = tau / Ixx * t.
  EXPECT_NEAR(x[10], 0.01 / sc.vehicle.inertia_kgm2.x() * 0.1, 1e-9);
}

// A test controller: zero torque, thrust T_k of sample k from a fixed pseudo-random
// schedule around hover; records its command.
struct ThrustSchedule {
  using Plant = QuadrotorPlant;
  static std::string name() { return "thrust_schedule"; }
  static const char* gain_unit() { return "1"; }
  static bool same_batch(const Scenario&, const Scenario&) { return true; }
  static double thrust(long k, double m0) {
    return m0 * kGravity * (1.0 + 0.05 * static_cast<double>((k * 7) % 5 - 2));
  }
  template <class S>
  struct On {
    using PlantOut = QuadrotorPlant::On<S>::Output;
    struct Params {
      double m0;
      explicit Params(const Lanes<S>& in) : m0(in[0].nominal.mass_kg) {}
    };
    struct State {
      long k{0};
    };
    struct Output {
      typename QuadrotorPlant::On<S>::Command command;
    };
    struct Columns {
      int cmd;
    };
    static State initial_state(const Params&, const Lanes<S>&) { return {}; }
    static void start(const Params&, State&, const PlantOut&) {}
    static void command(const Params& p, const State& s, const PlantOut&, Output& o) {
      o.command = {S(thrust(s.k, p.m0)), Vec3<S>::Zero()};
    }
    template <class F>
    static void singular(const Output&, F&&) {}
    static void observe(const Params&, const State&, const PlantOut&, const Output&,
                        StepObservationT<S>&) {}
    static void update(const Params&, State& s, const PlantOut&, const Output&) { ++s.k; }
    static void declare(TraceSink<S>& tr, const Params&, Columns& c) {
      c.cmd = tr.add_column("thrust_cmd", 1, "N");
    }
    static void record(TraceSink<S>& tr, const Columns& c, const Params&, const State&,
                       const PlantOut&, const Output& o) {
      tr.put(c.cmd, o.command.thrust_n);
    }
  };
};

struct DelayRun {
  SimulationResult r;
  Trace tr;
};

DelayRun run_schedule(double delay_s, int substeps) {
  Scenario sc;
  sc.sim.duration_s = 0.2;
  sc.sim.controller_rate_hz = 1000.0;
  sc.sim.substeps = substeps;
  sc.actuator.delay_s = delay_s;
  sc.validate();
  DelayRun out;
  out.r = run_one<QuadrotorPlant, ThrustSchedule>(sc, &out.tr);
  return out;
}

// v_z at the end of the run from the closed form: v_z' = g - T(t) / m with T the
// command of sample k from t_k + d on (the hover trim before d).
double closed_form_vz(double d, const Scenario& sc) {
  const double dt = sc.dt(), end = sc.sim.duration_s, m = sc.vehicle.mass_kg;
  const double m0 = sc.nominal.mass_kg;
  double vz = 0.0, t = 0.0, T = m0 * kGravity;
  for (long k = 0;; ++k) {
    const double on = k * dt + d;  // the command of sample k acts from here
    if (on >= end) break;
    vz += (kGravity - T / m) * (on - t);
    t = on;
    T = ThrustSchedule::thrust(k, m0);
  }
  return vz + (kGravity - T / m) * (end - t);
}

TEST(TransportDelay, AppliedSequenceIsTheCommandsShiftedByExactlyD) {
  Scenario sc;
  sc.sim.duration_s = 0.2;
  sc.validate();
  const double dt = sc.dt();
  // 3 whole periods, 2.4 periods (the switch inside the period), 0.4 periods, 0.
  for (double d : {3 * dt, 2.4 * dt, 0.4 * dt, 0.0}) {
    for (int sub : {1, 3}) {
      const DelayRun run = run_schedule(d, sub);
      ASSERT_EQ(run.r.status, Status::kOk) << run.r.message;
      const auto& acting = run.tr.find("thrust")->data;
      const auto& cmd = run.tr.find("thrust_cmd")->data;
      ASSERT_EQ(acting.size(), cmd.size());
      // The trace's command column is what the controller sent (issue 36.7), present
      // whenever a delay can make it differ from the acting thrust.
      const TraceColumn* traced = run.tr.find("thrust_command");
      ASSERT_EQ(traced != nullptr, d > 0.0) << "d = " << d;
      if (traced) {
        EXPECT_EQ(traced->data, cmd) << "d = " << d;
        EXPECT_EQ(traced->unit, "N");
      }
      // The wrench acting at t_k is the command of sample k - m - (1 if r > 0).
      const long m = static_cast<long>(std::floor(d / dt + 1e-9));
      const bool rest = std::fabs(d - m * dt) > 1e-12;
      const long lag = m + (rest ? 1 : 0);
      for (long k = 0; k < static_cast<long>(acting.size()); ++k) {
        const double expect = k - lag < 0 ? sc.nominal.mass_kg * kGravity
                                          : cmd[static_cast<std::size_t>(k - lag)];
        ASSERT_EQ(acting[static_cast<std::size_t>(k)], expect)
            << "d = " << d << " sub " << sub << " k " << k;
      }
      // Between the samples the switch happens at t_k + d exactly: the vertical velocity
      // is the closed form's to rounding (not splitting the step misses it by ~1e-4).
      const double vz = run.tr.find("velocity")->data.back();
      EXPECT_NEAR(vz, closed_form_vz(d, sc), 1e-12) << "d = " << d << " sub " << sub;
    }
  }
}

// Rotor drag with a mean wind: a level vehicle (any yaw) with zero torque feels
// v' = -(1/m) R D R^T (v - w) horizontally, so v(t) = w + R exp(-D t / m) R^T (v0 - w).
TEST(RotorDrag, HorizontalVelocityRelaxesToTheWindAsTheClosedForm) {
  Scenario sc;
  sc.sim.duration_s = 3.0;
  sc.initial.euler_rad = {0.0, 0.0, 0.5};  // yawed: R D R^T is not diagonal in NED
  sc.wind.mean_m_s = {4.0, -2.0, 0.0};
  sc.wind.drag_kg_s = {0.2, 0.6, 0.1};  // anisotropic (body axes)
  sc.validate();
  Trace tr;
  const SimulationResult r = run_one<QuadrotorPlant, ThrustSchedule>(sc, &tr);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  const auto& v = tr.find("velocity")->data;
  const Eigen::Vector3d vt(v[v.size() - 3], v[v.size() - 2], v[v.size() - 1]);
  const Eigen::Matrix3d R = euler_to_quaternion(sc.initial.euler_rad).toRotationMatrix();
  const double t = sc.sim.duration_s, m = sc.vehicle.mass_kg;
  const Eigen::Vector3d decay = (-sc.wind.drag_kg_s * t / m).array().exp().matrix();
  const Eigen::Vector3d expect =
      sc.wind.mean_m_s + R * decay.asDiagonal() * R.transpose() * (-sc.wind.mean_m_s);
  EXPECT_NEAR(vt.x(), expect.x(), 1e-9);
  EXPECT_NEAR(vt.y(), expect.y(), 1e-9);
  EXPECT_GT((vt.head<2>() - sc.wind.mean_m_s.head<2>()).norm(), 0.1);  // not settled yet
  // The trace's wind column is the air velocity the drag acted with: the mean wind.
  const TraceColumn* wind = tr.find("wind");
  ASSERT_NE(wind, nullptr);
  EXPECT_EQ(wind->unit, "m/s");
  ASSERT_EQ(wind->data.size(), v.size());
  for (std::size_t i = 0; i < wind->data.size(); ++i)
    ASSERT_EQ(wind->data[i], sc.wind.mean_m_s[static_cast<int>(i % 3)]) << i;
}

// The measured state in the trace (issue 36.7) is the truth plus the sensor model: white
// noise of the configured standard deviation on p and v, and on w a constant bias plus
// white noise (sample moments over 2000 samples, 4 standard errors).
TEST(SensorTrace, MeasuredColumnsAreTheTruthPlusTheConfiguredNoise) {
  Scenario sc;
  sc.sim.duration_s = 2.0;
  sc.sensor.position_std_m = {0.1, 0.2, 0.05};
  sc.sensor.velocity_std_m_s = {0.03, 0.03, 0.03};
  sc.sensor.rate_std_rad_s = {0.01, 0.01, 0.02};
  sc.sensor.gyro_bias_rad_s = {0.005, -0.01, 0.0};
  sc.validate();
  Trace tr;
  const SimulationResult r = run_one<QuadrotorPlant, ThrustSchedule>(sc, &tr);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  const auto check = [&](const char* truth, const char* measured, const Eigen::Vector3d& sd,
                         const Eigen::Vector3d& bias) {
    const auto& x = tr.find(truth)->data;
    const TraceColumn* z = tr.find(measured);
    ASSERT_NE(z, nullptr) << measured;
    EXPECT_EQ(z->unit, tr.find(truth)->unit);
    ASSERT_EQ(z->data.size(), x.size());
    const double n = static_cast<double>(x.size() / 3);
    ASSERT_GT(n, 1000.0);
    for (int a = 0; a < 3; ++a) {
      double sum = 0.0, sq = 0.0;
      for (std::size_t i = static_cast<std::size_t>(a); i < x.size(); i += 3) {
        const double e = z->data[i] - x[i];
        sum += e;
        sq += e * e;
      }
      const double mean = sum / n, var = sq / n - mean * mean;
      EXPECT_NEAR(mean, bias[a], 4.0 * sd[a] / std::sqrt(n)) << measured << " axis " << a;
      EXPECT_NEAR(std::sqrt(var), sd[a], 4.0 * sd[a] / std::sqrt(2.0 * n))
          << measured << " axis " << a;
    }
  };
  check("position", "position_measured", sc.sensor.position_std_m, Eigen::Vector3d::Zero());
  check("velocity", "velocity_measured", sc.sensor.velocity_std_m_s, Eigen::Vector3d::Zero());
  check("omega", "omega_measured", sc.sensor.rate_std_rad_s, sc.sensor.gyro_bias_rad_s);
  // Without sensors no measured column.
  Scenario clean;
  clean.sim.duration_s = 0.1;
  clean.validate();
  Trace t2;
  run_one<QuadrotorPlant, ThrustSchedule>(clean, &t2);
  EXPECT_EQ(t2.find("position_measured"), nullptr);
  EXPECT_EQ(t2.find("wind"), nullptr);
  EXPECT_EQ(t2.find("thrust_command"), nullptr);
}

TEST(TransportDelay, RefusedOnPlantsWithoutActuatorsAndOutOfRange) {
  Scenario sc;
  sc.actuator.delay_s = -1e-3;
  EXPECT_THROW(sc.validate(), std::invalid_argument);
  sc.actuator.delay_s = 0.01;
  sc.plant = PlantKind::kAttitude;
  EXPECT_THROW(sc.validate(), std::invalid_argument);
  sc.plant = PlantKind::kQuadrotor;
  sc.actuator.motor_tau_s = std::nan("");
  EXPECT_THROW(sc.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc
