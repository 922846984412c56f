#pragma once
/// @file
/// Rotations: ZYX Euler angles <-> rotation matrix <-> unit quaternion, the Euler-rate
/// matrix Psi(Theta) of dissertation (3.17), hat/vee (angle wrapping, wrap_angle, is in
/// math/scalar.hpp with the other scalar functions).
///
/// Conventions: R = R_IB maps body (FRD) coordinates to inertial (NED) coordinates and
/// equals the ZYX matrix (3.3), R = Rz(psi) Ry(theta) Rx(phi). Euler angles are ordered
/// Theta = (phi, theta, psi) in rad. Quaternions are Hamilton, body -> inertial.
/// All functions are pure and thread safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Skew-symmetric matrix of w: hat(w) v = w x v (any scalar type).
template <class S>
inline Mat3<S> hat(const Vec3<S>& w) {
  Mat3<S> M;
  M << S(0.0), -w.z(), w.y(),  //
      w.z(), S(0.0), -w.x(),   //
      -w.y(), w.x(), S(0.0);
  return M;
}
/// Skew-symmetric matrix of w (doubles; accepts Eigen expressions).
inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) { return hat<double>(w); }

/// Inverse of hat for a skew-symmetric matrix (uses the antisymmetric part).
Eigen::Vector3d vee(const Eigen::Matrix3d& S);
/// vee in any scalar type (the same arithmetic).
template <class S>
inline Vec3<S> vee(const Mat3<S>& M) {
  return S(0.5) * Vec3<S>(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
}

/// Rotation matrix R_IB of ZYX Euler angles (phi, theta, psi) [rad], eq. (3.3).
Eigen::Matrix3d euler_to_rotation(const Eigen::Vector3d& euler);

/// ZYX Euler angles of R_IB: phi = atan2(R32, R33), theta = -asin(R31),
/// psi = atan2(R21, R11) (1-based). theta in [-pi/2, pi/2], phi, psi in (-pi, pi].
Eigen::Vector3d rotation_to_euler(const Eigen::Matrix3d& R);

/// Unit quaternion of ZYX Euler angles [rad].
Eigen::Quaterniond euler_to_quaternion(const Eigen::Vector3d& euler);

/// ZYX Euler angles [rad] of a unit quaternion.
Eigen::Vector3d quaternion_to_euler(const Eigen::Quaterniond& q);

/// Psi(Theta) of (3.17): Theta_dot = Psi(Theta) w_B. Singular at |theta| = pi/2.
Eigen::Matrix3d euler_rate_matrix(const Eigen::Vector3d& euler);

}  // namespace quadmc
