#pragma once
/// @file
/// Rigid-body quadrotor dynamics of DESIGN section 2 (dissertation (3.41)-(3.44)):
///   p_dot = v,  v_dot = -(T/m) R e3 + g e3 + Delta_F,
///   q_dot = 1/2 q (x) (0, w),  J w_dot = -w x (J w) + tau + J Delta_tau.

#include <Eigen/Core>
#include <Eigen/LU>

#include "quadmc/model/quadrotor_state.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Constant data of the true plant, precomputed once per simulation.
struct QuadrotorModel {
  double mass_kg{1.0};
  Eigen::Matrix3d J{Eigen::Matrix3d::Identity()};      ///< Inertia [kg m^2].
  Eigen::Matrix3d J_inv{Eigen::Matrix3d::Identity()};  ///< Its inverse.

  QuadrotorModel() = default;
  explicit QuadrotorModel(const VehicleParams& v)
      : mass_kg(v.mass_kg), J(v.inertia()), J_inv(v.inertia().inverse()) {}
};

/// Applied inputs held over one integration step plus the disturbances at the stage time.
struct QuadrotorInput {
  double thrust_n{0.0};                        ///< Total thrust T [N] along -b3.
  Eigen::Vector3d torque_nm{0.0, 0.0, 0.0};    ///< Body torque tau [N m].
  Eigen::Vector3d force_dist{0.0, 0.0, 0.0};   ///< Delta_F [m/s^2], inertial.
  Eigen::Vector3d torque_dist{0.0, 0.0, 0.0};  ///< Delta_tau [rad/s^2], body.
};

/// Quaternion rate q' = 1/2 q (x) (0, w) for coefficients (x, y, z, w) at `q` [1/s],
/// written to `out` (4 values, same order). Allocation free.
inline void quaternion_rate(const double* q, const Eigen::Vector3d& w, double* out) {
  const Eigen::Vector3d qv(q[0], q[1], q[2]);
  const double qw = q[3];
  const Eigen::Vector3d dqv = 0.5 * (qw * w + qv.cross(w));
  out[0] = dqv.x();
  out[1] = dqv.y();
  out[2] = dqv.z();
  out[3] = -0.5 * qv.dot(w);
}

/// Body angular acceleration w' = J^-1 (tau - w x J w) + Delta_tau [rad/s^2].
inline Eigen::Vector3d angular_acceleration(const QuadrotorModel& m,
                                            const Eigen::Vector3d& w,
                                            const Eigen::Vector3d& tau,
                                            const Eigen::Vector3d& torque_dist) {
  return m.J_inv * (tau - w.cross(m.J * w)) + torque_dist;
}

/// Time derivative of the plant state. Allocation free; inline for the integrator.
inline QuadrotorState::Vector quadrotor_derivative(const QuadrotorModel& m,
                                                   const QuadrotorState::Vector& x,
                                                   const QuadrotorInput& u) {
  const double qx = x[6], qy = x[7], qz = x[8], qw = x[9];
  const Eigen::Vector3d w = x.segment<3>(10);
  // Third column of R(q) (unit quaternion): b3 = R e3.
  const Eigen::Vector3d b3(2.0 * (qx * qz + qw * qy), 2.0 * (qy * qz - qw * qx),
                           1.0 - 2.0 * (qx * qx + qy * qy));
  QuadrotorState::Vector xd;
  xd.segment<3>(0) = x.segment<3>(3);
  xd.segment<3>(3) = -(u.thrust_n / m.mass_kg) * b3 + u.force_dist;
  xd[5] += kGravity;
  quaternion_rate(x.data() + 6, w, xd.data() + 6);
  xd.segment<3>(10) = angular_acceleration(m, w, u.torque_nm, u.torque_dist);
  return xd;
}

/// State of the rotational dynamics alone (`attitude` plant): quaternion coefficients
/// (x, y, z, w) (0..3) and w_B [rad/s] (4..6).
using RotationalState = Eigen::Matrix<double, 7, 1>;

/// Time derivative of the rotational dynamics alone.
inline RotationalState rotational_derivative(const QuadrotorModel& m,
                                             const RotationalState& x,
                                             const Eigen::Vector3d& tau,
                                             const Eigen::Vector3d& torque_dist) {
  const Eigen::Vector3d w = x.segment<3>(4);
  RotationalState xd;
  quaternion_rate(x.data(), w, xd.data());
  xd.segment<3>(4) = angular_acceleration(m, w, tau, torque_dist);
  return xd;
}

}  // namespace quadmc
