#include "quadmc/model/quadrotor_dynamics.hpp"

#include <gtest/gtest.h>

#include "quadmc/math/rotation.hpp"
#include "sim/rk4.hpp"

namespace quadmc {
namespace {

QuadrotorState::Vector integrate(const QuadrotorModel& m, QuadrotorState s,
                                 const QuadrotorInput& in, double T, double h) {
  const auto f = [&](double, const QuadrotorState::Vector& x) {
    return quadrotor_derivative(m, x, in);
  };
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) {
    s.x = rk4_step(f, k * h, s.x, h);
    s.normalize();
  }
  return s.x;
}

TEST(QuadrotorDynamics, FreeFallMatchesHalfGTSquared) {
  const QuadrotorModel m(VehicleParams{});
  QuadrotorState s;
  s.q() = euler_to_quaternion(Eigen::Vector3d(0.3, -0.2, 1.0));
  QuadrotorInput in;  // T = 0
  const double T = 3.0;
  QuadrotorState e;
  e.x = integrate(m, s, in, T, 1e-3);
  EXPECT_NEAR(e.p().z(), 0.5 * kGravity * T * T, 1e-9);
  EXPECT_NEAR(e.v().z(), kGravity * T, 1e-9);
  EXPECT_NEAR(e.p().head<2>().norm(), 0.0, 1e-12);
}

TEST(QuadrotorDynamics, HoverThrustHoldsPosition) {
  VehicleParams v;
  const QuadrotorModel m(v);
  QuadrotorState s;
  s.p() = Eigen::Vector3d(1.0, -2.0, -3.0);
  QuadrotorInput in;
  in.thrust_n = v.mass_kg * kGravity;
  QuadrotorState e;
  e.x = integrate(m, s, in, 10.0, 1e-3);
  EXPECT_LT((e.p() - s.p()).norm(), 1e-10);
  EXPECT_LT(e.v().norm(), 1e-10);
  EXPECT_LT(e.w().norm(), 1e-15);
}

TEST(QuadrotorDynamics, TorqueFreeBodyConservesEnergyAndMomentum) {
  VehicleParams v;
  v.inertia_kgm2 = {0.011, 0.019, 0.027};
  v.products_kgm2 = {0.001, -0.0005, 0.0008};
  const QuadrotorModel m(v);
  QuadrotorState s;
  s.q() = euler_to_quaternion(Eigen::Vector3d(0.2, 0.4, -0.7));
  s.w() = Eigen::Vector3d(2.0, -1.0, 3.0);
  QuadrotorInput in;
  auto energy = [&](const QuadrotorState& st) {
    const Eigen::Vector3d w = st.w();
    return 0.5 * w.dot(m.J * w);
  };
  auto momentum = [&](const QuadrotorState& st) -> Eigen::Vector3d {
    const Eigen::Vector3d w = st.w();
    return st.R() * (m.J * w);
  };
  const double E0 = energy(s);
  const Eigen::Vector3d H0 = momentum(s);
  QuadrotorState e;
  e.x = integrate(m, s, in, 10.0, 1e-3);
  EXPECT_LT(std::fabs(energy(e) - E0) / E0, 1e-8);
  EXPECT_LT((momentum(e) - H0).norm() / H0.norm(), 1e-8);
}

TEST(QuadrotorDynamics, QuaternionStaysUnitWithoutRenormalisationDrift) {
  const QuadrotorModel m(VehicleParams{});
  QuadrotorState s;
  s.w() = Eigen::Vector3d(5.0, -3.0, 4.0);
  QuadrotorInput in;
  const auto f = [&](double, const QuadrotorState::Vector& x) {
    return quadrotor_derivative(m, x, in);
  };
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    s.x = rk4_step(f, k * 1e-3, s.x, 1e-3);
    worst = std::max(worst, std::fabs(s.q().norm() - 1.0));  // before normalising
    s.normalize();
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(s.q().norm(), 1.0, 1e-15);
}

TEST(QuadrotorDynamics, TiltedThrustAcceleratesAlongMinusB3) {
  VehicleParams v;
  const QuadrotorModel m(v);
  QuadrotorState s;
  s.q() = euler_to_quaternion(Eigen::Vector3d(0.0, 0.2, 0.0));  // pitch up
  QuadrotorInput in;
  in.thrust_n = 2.0;
  const QuadrotorState::Vector xd = quadrotor_derivative(m, s.x, in);
  const Eigen::Vector3d b3 = s.R().col(2);
  const Eigen::Vector3d expect =
      -(2.0 / v.mass_kg) * b3 + Eigen::Vector3d(0, 0, kGravity);
  EXPECT_LT((xd.segment<3>(3) - expect).norm(), 1e-14);
}

TEST(QuadrotorDynamics, TorqueDisturbanceIsAnAngularAcceleration) {
  const QuadrotorModel m(VehicleParams{});
  QuadrotorState s;
  QuadrotorInput in;
  in.torque_dist = Eigen::Vector3d(1.0, -2.0, 0.5);
  const QuadrotorState::Vector xd = quadrotor_derivative(m, s.x, in);
  EXPECT_LT((xd.segment<3>(10) - in.torque_dist).norm(), 1e-14);
}

}  // namespace
}  // namespace quadmc
