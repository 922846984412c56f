#pragma once
/// @file
/// Rigid-body quadrotor dynamics (docs/design.md, "Plant"; dissertation (3.41)-(3.44)):
///   p_dot = v,  v_dot = -(T/m) R e3 + g e3 + Delta_F,
///   q_dot = 1/2 q (x) (0, w),  J w_dot = -w x (J w) + tau + J Delta_tau.
/// The derivatives are templates on the scalar type of the state (instantiated for
/// double; a batch type runs several samples at once).

#include <Eigen/Core>
#include <Eigen/LU>
#include <type_traits>

#include "quadmc/math/scalar.hpp"
#include "quadmc/model/quadrotor_state.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Constant data of the true plant, precomputed once per simulation, in scalar type S
/// (double; a batch type holding each lane's sampled vehicle in the batched engine).
template <class S = double>
struct QuadrotorModelT {
  S mass_kg{1.0};                      ///< Mass [kg].
  Mat3<S> J{Mat3<S>::Identity()};      ///< Inertia [kg m^2], body axes.
  Mat3<S> J_inv{Mat3<S>::Identity()};  ///< Its inverse.

  QuadrotorModelT() = default;
  explicit QuadrotorModelT(const VehicleParams& v) requires std::is_same_v<S, double>
      : mass_kg(v.mass_kg), J(v.inertia()), J_inv(v.inertia().inverse()) {}
};
using QuadrotorModel = QuadrotorModelT<double>;

/// Applied inputs held over one integration step plus the disturbances at the stage time.
template <class S = double>
struct QuadrotorInputT {
  S thrust_n{0.0};                       ///< Total thrust T [N] along -b3.
  Vec3<S> torque_nm{Vec3<S>::Zero()};    ///< Body torque tau [N m].
  Vec3<S> force_dist{Vec3<S>::Zero()};   ///< Delta_F [m/s^2], inertial.
  Vec3<S> torque_dist{Vec3<S>::Zero()};  ///< Delta_tau [rad/s^2], body.
};
using QuadrotorInput = QuadrotorInputT<double>;

/// Quaternion rate q' = 1/2 q (x) (0, w) for coefficients (x, y, z, w) at `q` [1/s],
/// written to `out` (4 values, same order). Allocation free.
template <class S>
inline void quaternion_rate(const S* q, const Vec3<S>& w, S* out) {
  const Vec3<S> qv(q[0], q[1], q[2]);
  const S qw = q[3];
  const Vec3<S> dqv = 0.5 * (qw * w + qv.cross(w));
  out[0] = dqv.x();
  out[1] = dqv.y();
  out[2] = dqv.z();
  out[3] = -0.5 * qv.dot(w);
}

/// Body angular acceleration w' = J^-1 (tau - w x J w) + Delta_tau [rad/s^2].
template <class S>
inline Vec3<S> angular_acceleration(const QuadrotorModelT<S>& m, const Vec3<S>& w,
                                    const Vec3<S>& tau, const Vec3<S>& torque_dist) {
  return m.J_inv * (tau - w.cross(m.J * w)) + torque_dist;
}

/// State vector of the full quadrotor in scalar type S (see QuadrotorState).
template <class S>
using QuadrotorVector = Eigen::Matrix<S, 13, 1>;

/// Time derivative of the plant state. Allocation free; inline for the integrator.
template <class S>
inline QuadrotorVector<S> quadrotor_derivative(const QuadrotorModelT<S>& m,
                                               const QuadrotorVector<S>& x,
                                               const QuadrotorInputT<S>& u) {
  const S qx = x[6], qy = x[7], qz = x[8], qw = x[9];
  const Vec3<S> w = x.template segment<3>(10);
  // Third column of R(q) (unit quaternion): b3 = R e3.
  const Vec3<S> b3(2.0 * (qx * qz + qw * qy), 2.0 * (qy * qz - qw * qx),
                   1.0 - 2.0 * (qx * qx + qy * qy));
  QuadrotorVector<S> xd;
  xd.template segment<3>(0) = x.template segment<3>(3);
  xd.template segment<3>(3) = -(u.thrust_n / m.mass_kg) * b3 + u.force_dist;
  xd[5] += kGravity;
  quaternion_rate(x.data() + 6, w, xd.data() + 6);
  xd.template segment<3>(10) = angular_acceleration(m, w, u.torque_nm, u.torque_dist);
  return xd;
}

/// Normalises the quaternion coefficients q[0..3] as Eigen's normalize() does (divided by
/// the square root of their squared norm, left alone at norm 0), lane by lane.
template <class S>
inline void normalize_quaternion(S* q) {
  Eigen::Map<Eigen::Matrix<S, 4, 1>> c(q);
  const S z = c.squaredNorm();
  const qm::Mask<S> pos = z > 0.0;
  if (qm::any(pos)) {
    const S nz = qm::sqrt(z);
    for (int i = 0; i < 4; ++i) c[i] = qm::select(pos, S(c[i] / nz), c[i]);
  }
}

/// State of the rotational dynamics alone (`attitude` plant): quaternion coefficients
/// (x, y, z, w) (0..3) and w_B [rad/s] (4..6).
template <class S>
using RotationalVector = Eigen::Matrix<S, 7, 1>;
using RotationalState = RotationalVector<double>;

/// Time derivative of the rotational dynamics alone.
template <class S>
inline RotationalVector<S> rotational_derivative(const QuadrotorModelT<S>& m,
                                                 const RotationalVector<S>& x,
                                                 const Vec3<S>& tau,
                                                 const Vec3<S>& torque_dist) {
  const Vec3<S> w = x.template segment<3>(4);
  RotationalVector<S> xd;
  quaternion_rate(x.data(), w, xd.data());
  xd.template segment<3>(4) = angular_acceleration(m, w, tau, torque_dist);
  return xd;
}

}  // namespace quadmc
