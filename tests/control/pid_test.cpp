// The PX4-style cascade `pid` (docs/design.md, "Baseline laws"): anti-windup of the
// velocity and rate integrators, the yaw-weighted quaternion attitude error, and the
// closed-loop step responses docs/explanation/controllers.md quotes.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "quadmc/control/px4/px4_cascade.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/variant.hpp"
#include "sim/controllers/pid.hpp"

namespace quadmc {
namespace {

px4::ThrustLimits limits(double m0 = 0.65, double ttw = 2.5) {
  const PidGains g;
  const double full = ttw * m0 * kGravity;
  return {g.thrust_min * full, g.thrust_max * full, g.thrust_xy_margin * full, m0};
}

TEST(Pid, VerticalAntiWindupStopsIntegratingIntoAThrustLimit) {
  const PidGains g;
  const px4::ThrustLimits lim = limits();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // Unsaturated: the integrator integrates the velocity error.
  const Eigen::Vector3d v_sp(0.1, -0.2, -0.3);
  const auto free = px4::velocity_control(g, lim, v_sp, zero, zero, zero, zero);
  EXPECT_LT(-free.thrust.z(), lim.max_n);
  EXPECT_LT((free.int_error - v_sp).norm(), 1e-15);
  // A large climb demand saturates the thrust: the upward error is not integrated.
  const auto up =
      px4::velocity_control(g, lim, Eigen::Vector3d(0, 0, -5), zero, zero, zero, zero);
  EXPECT_NEAR(up.thrust.norm(), lim.max_n, 1e-12);
  EXPECT_EQ(up.int_error.z(), 0.0);
  // A large descent demand hits the minimum thrust: the downward error is not integrated.
  const auto down =
      px4::velocity_control(g, lim, Eigen::Vector3d(0, 0, 3), zero, zero, zero, zero);
  EXPECT_NEAR(-down.thrust.z(), lim.min_n, 1e-12);
  EXPECT_EQ(down.int_error.z(), 0.0);
  // ... but an error pulling out of the limit still is.
  const auto back = px4::velocity_control(g, lim, Eigen::Vector3d(0, 0, -0.1), zero, zero,
                                          Eigen::Vector3d(0, 0, 9.0), zero);
  EXPECT_NEAR(-back.thrust.z(), lim.min_n, 1e-12);
  EXPECT_EQ(back.int_error.z(), -0.1);
}

TEST(Pid, HorizontalTrackingAntiWindupRemovesTheUnproducedAcceleration) {
  const PidGains g;
  const px4::ThrustLimits lim = limits();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // 10 m/s velocity error asks for 18 m/s^2: the 45 deg tilt limit produces g.
  const auto s =
      px4::velocity_control(g, lim, Eigen::Vector3d(10, 0, 0), zero, zero, zero, zero);
  const double produced = s.thrust.x() / lim.m0;
  EXPECT_NEAR(std::atan2(s.thrust.head<2>().norm(), -s.thrust.z()), g.tilt_max_rad,
              1e-12);
  EXPECT_NEAR(produced, kGravity, 1e-9);  // tan(45 deg) g with vertical balance
  EXPECT_NEAR(s.int_error.x(), 10.0 - 2.0 / g.vel_p.x() * (s.acc_sp.x() - produced),
              1e-12);
  EXPECT_LT(s.int_error.x(), 0.1 * 10.0);  // integrates a tenth of the raw error
}

TEST(Pid, RateIntegratorFreezesInTheSaturatedDirectionAndIsClamped) {
  const PidGains g;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // 10 rad/s roll error: P alone gives 1.5 > 1, saturated; the integrator does not grow.
  const auto sat = px4::rate_control(g, Eigen::Vector3d(10, 0, 0), zero, zero,
                                     Eigen::Vector3d(0.1, 0, 0), 1e-3);
  EXPECT_EQ(sat.torque_n.x(), 1.0);
  EXPECT_EQ(sat.integral.x(), 0.1);
  // Unsaturated: I += (1 - (e/400 deg/s)^2) Ki e dt, clamped to the limit.
  const double e = 1.0, fade = 1.0 - std::pow(e / (400.0 * M_PI / 180.0), 2);
  const auto lin = px4::rate_control(g, Eigen::Vector3d(0, e, 0), zero, zero, zero, 1e-3);
  EXPECT_NEAR(lin.integral.y(), fade * g.rate_i.y() * e * 1e-3, 1e-17);
  const auto clamp = px4::rate_control(g, Eigen::Vector3d(0, 0, 1), zero, zero,
                                       Eigen::Vector3d(0, 0, 0.3), 1.0);
  EXPECT_EQ(clamp.integral.z(), g.rate_int_lim.z());
}

TEST(Pid, AttitudeErrorIsReducedFirstAndYawWeighted) {
  const PidGains g;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Pure tilt: the reduced attitude is the whole error, rate = Kp 2 sin(phi/2).
  const Eigen::Matrix3d roll =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d r = px4::attitude_control(g, I, roll, 0.0);
  EXPECT_NEAR(r.x(), g.att_p.x() * 2 * std::sin(0.15), 1e-12);
  EXPECT_NEAR(r.y(), 0.0, 1e-12);
  // Pure yaw: weighted by MC_YAW_WEIGHT, gain MC_YAW_P / weight:
  // rate_z = (Kp_yaw / w) 2 sin(w psi / 2).
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d y = px4::attitude_control(g, I, yaw, 0.0);
  EXPECT_NEAR(y.z(), g.att_p.z() / g.yaw_weight * 2 * std::sin(g.yaw_weight * 0.1),
              1e-12);
  EXPECT_NEAR(y.head<2>().norm(), 0.0, 1e-12);
  // Rate limits.
  const Eigen::Matrix3d big =
      Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_EQ(px4::attitude_control(g, I, big, 0.0).y(), g.rate_max.y());
}

struct Step {
  double overshoot, settle_s, final_error, max_integral_z, thrust_limited_s;
};
// Hover at the origin from an initial offset; overshoot and 2 % settling of one axis.
Step step_response(int axis, double offset, double ttw = 2.5, double T = 20.0) {
  Scenario sc;
  sc.trajectory.climb_m = 0.0;
  sc.initial.position_m[axis] = offset;
  sc.vehicle.thrust_to_weight = ttw;
  sc.sim.duration_s = T;
  Trace tr;
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "pid"), &tr);
  EXPECT_EQ(r.status, Status::kOk);
  const auto& t = tr.find("t")->data;
  const auto& p = tr.find("position")->data;
  const auto& vi = tr.find("velocity_integral")->data;
  const auto& thrust = tr.find("thrust")->data;
  Step s{0, 0, 0, 0, 0};
  const double full = ttw * sc.nominal.mass_kg * kGravity;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double x = p[3 * k + axis] / offset;  // 1 -> 0
    s.overshoot = std::max(s.overshoot, -x);
    if (std::abs(x) > 0.02) s.settle_s = t[k] + 1e-3;
    s.max_integral_z = std::max(s.max_integral_z, std::abs(vi[3 * k + 2]));
    if (thrust[k] > full - 1e-9) s.thrust_limited_s += 1e-3;
  }
  s.final_error = std::abs(p[p.size() - 3 + axis]);
  return s;
}

TEST(Pid, HoverStepResponsesHaveTheDocumentedOvershootAndSettling) {
  // Horizontal 1 m step: the outer loops alone (ideal attitude; characteristic
  // 1.2 s^3 + 1.8 s^2 + 2.11 s + 0.38) overshoot by 11.1 %; the attitude and rate loops
  // add lag. docs/explanation/controllers.md: 13 % overshoot, 2 % settling in about 7 s.
  const Step x = step_response(0, 1.0);
  EXPECT_GT(x.overshoot, 0.111);
  EXPECT_LT(x.overshoot, 0.16);
  EXPECT_LT(x.settle_s, 8.0);
  EXPECT_LT(x.final_error, 0.01);
  // Vertical 1 m step: no overshoot, 2 % settling within 5 s.
  const Step z = step_response(2, 1.0);
  EXPECT_LT(z.overshoot, 0.005);
  EXPECT_LT(z.settle_s, 5.0);
}

TEST(Pid, AntiWindupKeepsTheVelocityIntegratorBoundedUnderSaturatedThrust) {
  // A 5 m climb with thrust-to-weight 1.15: the thrust sits at its limit for over a
  // second; the vertical integrator stays far below its clamp g and the climb ends
  // without overshoot.
  const Step s = step_response(2, 5.0, 1.15, 30.0);
  EXPECT_GT(s.thrust_limited_s, 1.0);
  EXPECT_LT(s.max_integral_z, 1.0);
  EXPECT_LT(s.overshoot, 0.002);
  EXPECT_LT(s.final_error, 1e-3);
}

// PX4 filters the velocity derivative at MPC_VELD_LP = 5 Hz and the rate derivative (the
// D term) at IMU_DGYRO_CUTOFF = 30 Hz. From rest, a velocity and a rate ramping at a
// constant slope give finite differences equal to the slope, so the filtered derivatives
// follow the first-order step response slope (1 - (1 - alpha)^k), alpha = 1 - e^{-2 pi f dt}.
TEST(Pid, DerivativesAreLowPassedAtPx4sCutoffs) {
  const PidGains g;
  EXPECT_EQ(g.veld_lp_hz, 5.0);
  EXPECT_EQ(g.dterm_cutoff_hz, 30.0);
  Scenario sc;
  const double dt = sc.dt();
  // The run's constants carry each cutoff to its own filter.
  const px4::PidConstantsT<double> c = Pid::constants(sc);
  EXPECT_DOUBLE_EQ(c.alpha_v, 1.0 - std::exp(-2.0 * M_PI * 5.0 * dt));
  EXPECT_DOUBLE_EQ(c.alpha_w, 1.0 - std::exp(-2.0 * M_PI * 30.0 * dt));
  px4::PidStateT<double> s;
  s.v_prev = s.w_prev = Eigen::Vector3d::Zero();
  const Eigen::Vector3d av(0.3, -0.2, 0.1), aw(1.0, 2.0, -0.5);  // slopes [m/s^2], [rad/s^2]
  for (int k = 1; k <= 100; ++k) {
    const Eigen::Vector3d v = av * (k * dt), w = aw * (k * dt);  // ramps from rest
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    const px4::PidStepT<double> o =
        px4::pid_step<double>(g, c, s, dt, zero, v, w, R, zero, zero, zero, 0.0, 0.0);
    const double fv = 1.0 - std::pow(std::exp(-2.0 * M_PI * 5.0 * dt), k);
    const double fw = 1.0 - std::pow(std::exp(-2.0 * M_PI * 30.0 * dt), k);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(o.v_dot[i], av[i] * fv, 1e-12) << k;
      EXPECT_NEAR(o.w_dot[i], aw[i] * fw, 1e-12) << k;
    }
    px4::pid_update(g, dt, v, w, o, s);
  }
}

TEST(PidGains, ForEachFieldVisitsEveryField) {
  // The batched engine sets each lane's gains through for_each_field: a field it missed
  // would keep its default in every lane.
  // Each field is paired with the same field of the other (the same offset) and every
  // byte of the struct is visited once.
  PidGains g;
  const PidGains o;
  std::size_t bytes = 0;
  int fields = 0;
  g.for_each_field(o, [&](auto& a, const auto& b) {
    const auto offset = [](const void* field, const void* base) {
      return static_cast<const char*>(field) - static_cast<const char*>(base);
    };
    EXPECT_EQ(offset(&a, &g), offset(&b, &o)) << "field " << fields;
    EXPECT_EQ(offset(&a, &g), static_cast<std::ptrdiff_t>(bytes)) << "field " << fields;
    bytes += sizeof(a);
    ++fields;
  });
  EXPECT_EQ(bytes, sizeof(PidGains));
  EXPECT_EQ(fields, 20);
}

}  // namespace
}  // namespace quadmc
