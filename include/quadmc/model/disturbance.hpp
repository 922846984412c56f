#pragma once
/// @file
/// Per-axis sinusoid-plus-bias disturbances a_i sin(w_i t + phi_i) + b_i, in acceleration
/// units as the dissertation's Delta(t) (force, m/s^2, inertial frame) and delta(t)
/// (torque, rad/s^2, body frame).

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace quadmc {

/// One three-axis sinusoidal disturbance. Plain data, thread safe to share.
struct SinusoidalDisturbance {
  Eigen::Vector3d amplitude{0.0, 0.0, 0.0};        ///< a_i (units of the channel).
  Eigen::Vector3d frequency_rad_s{1.0, 1.0, 1.0};  ///< w_i [rad/s].
  Eigen::Vector3d phase_rad{0.0, 0.0, 0.0};        ///< phi_i [rad].
  Eigen::Vector3d bias{0.0, 0.0, 0.0};             ///< b_i (units of the channel).

  /// Value at time t [s].
  Eigen::Vector3d at(double t) const {
    Eigen::Vector3d d = bias;
    for (int i = 0; i < 3; ++i) {
      if (amplitude[i] != 0.0)
        d[i] += amplitude[i] * std::sin(frequency_rad_s[i] * t + phase_rad[i]);
    }
    return d;
  }
  /// Upper bound of |d_i(t)| over all t, per axis.
  Eigen::Vector3d bound() const { return amplitude.cwiseAbs() + bias.cwiseAbs(); }
  /// Throws std::invalid_argument naming `prefix`.field on non-finite or negative values.
  void validate(const std::string& prefix) const;
};

/// Force and torque disturbances of one scenario.
struct Disturbances {
  SinusoidalDisturbance
      force;  ///< Delta_F [m/s^2], inertial; small plants: input channel.
  SinusoidalDisturbance torque;  ///< Delta_tau [rad/s^2], body.
  void validate() const {
    force.validate("disturbance.force");
    torque.validate("disturbance.torque");
  }
};

}  // namespace quadmc
