#include "quadmc/model/rotor_mixer.hpp"

#include <gtest/gtest.h>

#include "quadmc/sim/simulate.hpp"

namespace quadmc {
namespace {

TEST(RotorMixer, WrenchWithinLimitsRoundTripsExactly) {
  const VehicleParams v;
  const RotorMixer m(v);
  const double T = v.mass_kg * kGravity;
  const Eigen::Vector3d tau(0.05, -0.03, 0.004);
  const MixedWrench w = m.apply(T, tau);
  EXPECT_FALSE(w.clipped);
  EXPECT_NEAR(w.thrust_n, T, 1e-12);
  EXPECT_LT((w.torque_nm - tau).norm(), 1e-12);
  EXPECT_NEAR(w.rotor_thrust_n.sum(), T, 1e-12);
  // (3.35), (3.36): tau_phi = l (T2 - T4), tau_theta = l (T3 - T1).
  EXPECT_NEAR(v.arm_m * (w.rotor_thrust_n[1] - w.rotor_thrust_n[3]), tau.x(), 1e-12);
  EXPECT_NEAR(v.arm_m * (w.rotor_thrust_n[2] - w.rotor_thrust_n[0]), tau.y(), 1e-12);
}

TEST(RotorMixer, YawTorqueLoadsRotorsOneAndThreeByHand) {
  // (3.40): tau_psi = c (T1 - T2 + T3 - T4). A pure yaw command tau_psi with total thrust
  // T gives T1 = T3 = T/4 + tau_psi/(4c) and T2 = T4 = T/4 - tau_psi/(4c); os4: c =
  // yaw_moment_ratio_m. With T = 4 N and tau_psi = 0.02 N m: 1 +- 0.005/c N.
  const VehicleParams v;
  const RotorMixer m(v);
  const double c = v.yaw_moment_ratio_m, d = 0.005 / c;
  const MixedWrench w = m.apply(4.0, Eigen::Vector3d(0.0, 0.0, 0.02));
  ASSERT_FALSE(w.clipped);
  EXPECT_NEAR(w.rotor_thrust_n[0], 1.0 + d, 1e-12);
  EXPECT_NEAR(w.rotor_thrust_n[1], 1.0 - d, 1e-12);
  EXPECT_NEAR(w.rotor_thrust_n[2], 1.0 + d, 1e-12);
  EXPECT_NEAR(w.rotor_thrust_n[3], 1.0 - d, 1e-12);
  EXPECT_NEAR(m.matrix()(3, 0), c, 0.0);
  EXPECT_NEAR(m.matrix()(3, 1), -c, 0.0);
}

TEST(RotorMixer, ExcessiveWrenchClipsEachRotor) {
  const VehicleParams v;
  const RotorMixer m(v);
  const MixedWrench w =
      m.apply(3.0 * v.mass_kg * kGravity, Eigen::Vector3d(2.0, 0.0, 0.0));
  EXPECT_TRUE(w.clipped);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(w.rotor_thrust_n[i], 0.0);
    EXPECT_LE(w.rotor_thrust_n[i], v.max_rotor_thrust_n());
  }
  EXPECT_LT(w.thrust_n, 3.0 * v.mass_kg * kGravity);
}

TEST(RotorMixer, SaturationIsCountedInClosedLoop) {
  Scenario sc;
  sc.sim.duration_s = 10.0;
  sc.vehicle.mixer = true;
  sc.vehicle.thrust_to_weight = 1.02;  // barely above hover: climbing transients clip
  sc.disturbance.force.amplitude = {1, 1, 1};
  Trace tr;
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "rteel+bs"), &tr);
  EXPECT_GT(r.metrics[metric_offset(Metric::kSatFraction)], 0.0);
  const auto* rot = tr.find("rotor_thrust");
  ASSERT_NE(rot, nullptr);
  const double tmax = sc.vehicle.max_rotor_thrust_n();
  for (double t : rot->data) EXPECT_LE(t, tmax + 1e-12);
  sc.vehicle.thrust_to_weight = 2.5;
  sc.disturbance.force.amplitude = {0, 0, 0};
  const SimulationResult ok =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "rteel+bs"));
  EXPECT_EQ(ok.metrics[metric_offset(Metric::kSatFraction)], 0.0);
}

}  // namespace
}  // namespace quadmc
