#pragma once
/// @file
/// Rigid-body parameters of a quadrotor and the named presets (docs/design.md, "Plant").

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace quadmc {

/// Gravitational acceleration [m/s^2], along +z of the NED inertial frame.
inline constexpr double kGravity = 9.81;

/// Physical parameters of one quadrotor (the true plant, or the controller's nominal
/// model). Plain data: copy freely, share read-only between threads.
struct VehicleParams {
  double mass_kg{0.65};  ///< Total mass m [kg].
  Eigen::Vector3d inertia_kgm2{7.5e-3, 7.5e-3,
                               1.3e-2};  ///< (Ixx, Iyy, Izz) [kg m^2], body.
  /// Products of inertia (Ixy, Ixz, Iyz) [kg m^2] entering (3.22) as -Ixy etc.
  /// Non-zero only as an uncertainty of the true plant; controllers assume zero.
  Eigen::Vector3d products_kgm2{0.0, 0.0, 0.0};
  double arm_m{0.23};                ///< Rotor arm length l [m].
  double yaw_moment_ratio_m{0.024};  ///< c_Q / c_T [m] of the mixer (3.40).
  double thrust_to_weight{2.5};      ///< Rotor limit: T_max = ratio * m g / 4 per rotor.
  bool mixer{false};                 ///< Map the wrench through rotor thrusts (3.40).
  /// Factor on the whole inertia matrix (principal moments and products) of the true
  /// plant: an inertia error of the vehicle as a whole, convenient to sweep.
  double inertia_scale{1.0};

  /// Full inertia matrix J of (3.22) [kg m^2] (diagonal plus products, times
  /// inertia_scale).
  Eigen::Matrix3d inertia() const;
  /// Per-rotor thrust limit T_max [N].
  double max_rotor_thrust_n() const {
    return thrust_to_weight * mass_kg * kGravity / 4.0;
  }
  /// Throws std::invalid_argument naming the field, the value and the constraint.
  void validate() const;
};

/// Names of the presets, in the order `quadmc list` shows them.
const std::vector<std::string>& vehicle_preset_names();

/// Preset by name (`os4`, `hummingbird`, `crazyflie`, `unit`, `lee2010`); throws
/// std::invalid_argument for an unknown name.
VehicleParams vehicle_preset(std::string_view name);

}  // namespace quadmc
