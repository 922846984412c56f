#pragma once
/// @file
/// Sensor stage of the quadrotor (`[sensor]`; docs/design.md, "Sensors"): the
/// controller sees measured position, velocity, attitude and body rate, sampled at the
/// control rate with additive white Gaussian noise and a constant gyro bias; metrics and
/// traces stay on the true state.

#include <Eigen/Core>

namespace quadmc {

/// Standard deviations per axis of the white measurement noise, and the gyro bias. All
/// zero (off) by default.
struct SensorParams {
  Eigen::Vector3d position_std_m{0.0, 0.0, 0.0};    ///< on p [m], inertial
  Eigen::Vector3d velocity_std_m_s{0.0, 0.0, 0.0};  ///< on v [m/s], inertial
  /// Attitude noise [rad]: the measured R is R exp([n]x), n ~ N(0, diag(std^2)) a small
  /// rotation about the body axes.
  Eigen::Vector3d attitude_std_rad{0.0, 0.0, 0.0};
  Eigen::Vector3d rate_std_rad_s{0.0, 0.0, 0.0};   ///< on w [rad/s], body
  Eigen::Vector3d gyro_bias_rad_s{0.0, 0.0, 0.0};  ///< constant bias added to w, body

  bool active() const {
    return (position_std_m.array() != 0.0).any() ||
           (velocity_std_m_s.array() != 0.0).any() ||
           (attitude_std_rad.array() != 0.0).any() ||
           (rate_std_rad_s.array() != 0.0).any() ||
           (gyro_bias_rad_s.array() != 0.0).any();
  }
  /// Throws std::invalid_argument naming `sensor.<key>`: finite, std >= 0, attitude std
  /// <= 0.5 rad (a small rotation).
  void validate() const;
};

}  // namespace quadmc
