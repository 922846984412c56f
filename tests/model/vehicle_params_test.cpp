#include "quadmc/model/vehicle_params.hpp"

#include <gtest/gtest.h>

#include "quadmc/model/disturbance.hpp"

namespace quadmc {
namespace {

TEST(VehicleParams, PresetsMatchDesignTable) {
  EXPECT_DOUBLE_EQ(vehicle_preset("os4").mass_kg, 0.65);
  EXPECT_DOUBLE_EQ(vehicle_preset("os4").inertia_kgm2.z(), 1.3e-2);
  EXPECT_NEAR(vehicle_preset("os4").yaw_moment_ratio_m, 0.024, 1e-3);
  EXPECT_DOUBLE_EQ(vehicle_preset("hummingbird").inertia_kgm2.y(), 3.68e-3);
  EXPECT_DOUBLE_EQ(vehicle_preset("crazyflie").mass_kg, 0.027);
  EXPECT_DOUBLE_EQ(vehicle_preset("unit").arm_m, 1.0);
  for (const auto& n : vehicle_preset_names())
    EXPECT_NO_THROW(vehicle_preset(n).validate());
  EXPECT_THROW(vehicle_preset("os5"), std::invalid_argument);
}

TEST(VehicleParams, ValidateNamesTheField) {
  VehicleParams v;
  v.mass_kg = -1.0;
  try {
    v.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.mass"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos);
  }
  v = VehicleParams{};
  v.products_kgm2 = {0.01, 0.0, 0.0};  // |Ixy| > Ixx: not positive definite
  EXPECT_THROW(v.validate(), std::invalid_argument);
}

TEST(VehicleParams, RotorLimitIsThrustToWeightShare) {
  VehicleParams v;
  EXPECT_DOUBLE_EQ(v.max_rotor_thrust_n(), 2.5 * 0.65 * kGravity / 4.0);
}

TEST(Disturbance, SinusoidPlusBias) {
  SinusoidalDisturbance d;
  d.amplitude = {1.0, 2.0, 0.0};
  d.frequency_rad_s = {2.0, 1.0, 1.0};
  d.phase_rad = {0.5, 0.0, 0.0};
  d.bias = {0.0, 0.1, -0.3};
  const Eigen::Vector3d v = d.at(0.7);
  EXPECT_DOUBLE_EQ(v.x(), std::sin(2.0 * 0.7 + 0.5));
  EXPECT_DOUBLE_EQ(v.y(), 2.0 * std::sin(0.7) + 0.1);
  EXPECT_DOUBLE_EQ(v.z(), -0.3);
  d.frequency_rad_s.x() = -1.0;
  EXPECT_THROW(d.validate("disturbance.force"), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc
