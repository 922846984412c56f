#pragma once
/// @file
/// Plant state of the full quadrotor: position p_I [m], velocity v_I [m/s] (inertial
/// NED), attitude quaternion q_IB (body FRD -> inertial, unit) and body rates w_B
/// [rad/s].

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace quadmc {

/// Flat storage of the 13 plant states so the integrator works on one fixed-size vector:
/// p (0..2), v (3..5), quaternion coefficients (x, y, z, w) (6..9), w_B (10..12).
struct QuadrotorState {
  using Vector = Eigen::Matrix<double, 13, 1>;
  Vector x{Vector::Zero()};

  QuadrotorState() { x[9] = 1.0; }  // identity attitude

  auto p() { return x.segment<3>(0); }
  auto p() const { return x.segment<3>(0); }
  auto v() { return x.segment<3>(3); }
  auto v() const { return x.segment<3>(3); }
  auto w() { return x.segment<3>(10); }
  auto w() const { return x.segment<3>(10); }
  Eigen::Map<Eigen::Quaterniond> q() {
    return Eigen::Map<Eigen::Quaterniond>(x.data() + 6);
  }
  Eigen::Map<const Eigen::Quaterniond> q() const {
    return Eigen::Map<const Eigen::Quaterniond>(x.data() + 6);
  }
  /// Rotation matrix R_IB of the (unit) quaternion.
  Eigen::Matrix3d R() const { return q().toRotationMatrix(); }
  /// Re-normalises the quaternion (after every integration step).
  void normalize() { q().normalize(); }
};

}  // namespace quadmc
