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

/// Time derivative of the plant state. Allocation free; inline for the integrator.
inline QuadrotorState::Vector quadrotor_derivative(const QuadrotorModel& m,
                                                   const QuadrotorState::Vector& x,
                                                   const QuadrotorInput& u) {
  const Eigen::Map<const Eigen::Quaterniond> q(x.data() + 6);
  const Eigen::Vector3d w = x.segment<3>(10);
  // Third column of R(q) (unit quaternion): b3 = R e3.
  const double qx = q.x(), qy = q.y(), qz = q.z(), qw = q.w();
  const Eigen::Vector3d b3(2.0 * (qx * qz + qw * qy), 2.0 * (qy * qz - qw * qx),
                           1.0 - 2.0 * (qx * qx + qy * qy));
  QuadrotorState::Vector xd;
  xd.segment<3>(0) = x.segment<3>(3);
  xd.segment<3>(3) = -(u.thrust_n / m.mass_kg) * b3 + u.force_dist;
  xd[5] += kGravity;
  // q_dot = 1/2 q (x) (0, w): vector part 1/2 (qw w + qv x w), scalar -1/2 qv . w.
  const Eigen::Vector3d qv(qx, qy, qz);
  const Eigen::Vector3d dqv = 0.5 * (qw * w + qv.cross(w));
  xd[6] = dqv.x();
  xd[7] = dqv.y();
  xd[8] = dqv.z();
  xd[9] = -0.5 * qv.dot(w);
  xd.segment<3>(10) = m.J_inv * (u.torque_nm - w.cross(m.J * w)) + u.torque_dist;
  return xd;
}

}  // namespace quadmc
