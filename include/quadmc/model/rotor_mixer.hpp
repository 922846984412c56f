#pragma once
/// @file
/// Rotor mixer of dissertation (3.40), + configuration:
///   [T, tau_phi, tau_theta, tau_psi]^T = M [T1, T2, T3, T4]^T,
///   M = [[1,1,1,1], [0,l,0,-l], [-l,0,l,0], [c,-c,c,-c]],  c = c_Q / c_T.
/// A commanded wrench maps to rotor thrusts, each clipped to [0, T_max], and back. In
/// scalar type S (double; a batch type holding each lane's mixer in the batched engine).

#include <Eigen/Core>

#include "quadmc/math/scalar.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Wrench actually applied after rotor limits.
template <class S = double>
struct MixedWrenchT {
  Vec4<S> rotor_thrust_n;  ///< T1..T4 after clipping [N].
  S thrust_n;              ///< Applied total thrust [N].
  Vec3<S> torque_nm;       ///< Applied body torque [N m].
  qm::Mask<S> clipped;     ///< True when any rotor hit 0 or T_max.
};
using MixedWrench = MixedWrenchT<double>;

/// Constant mixer data (built once per simulation, shared read-only).
template <class S = double>
class RotorMixerT {
 public:
  using Mat4 = Eigen::Matrix<S, 4, 4>;
  RotorMixerT() = default;
  /// The mixer of vehicle v (double mixers).
  explicit RotorMixerT(const VehicleParams& v);
  /// From its matrix, its inverse and the rotor limit [N].
  RotorMixerT(const Mat4& M, const Mat4& M_inv, const S& t_max)
      : M_(M), M_inv_(M_inv), t_max_(t_max) {}

  /// Maps the commanded wrench (T [N], tau [N m]) through the rotor limits.
  MixedWrenchT<S> apply(const S& thrust_n, const Vec3<S>& torque_nm) const {
    const Vec4<S> w(thrust_n, torque_nm.x(), torque_nm.y(), torque_nm.z());
    Vec4<S> t = M_inv_ * w;
    qm::Mask<S> clipped(false);
    for (int i = 0; i < 4; ++i) {
      const qm::Mask<S> lo = t[i] < 0.0;
      const qm::Mask<S> hi = !lo && t[i] > t_max_;
      t[i] = qm::select(lo, S(0.0), qm::select(hi, t_max_, t[i]));
      clipped = clipped || lo || hi;
    }
    const Vec4<S> a = M_ * t;
    return {t, a[0], a.template tail<3>(), clipped};
  }
  const Mat4& matrix() const { return M_; }
  const Mat4& inverse() const { return M_inv_; }
  const S& max_rotor_thrust_n() const { return t_max_; }

 private:
  Mat4 M_{Mat4::Identity()};
  Mat4 M_inv_{Mat4::Identity()};
  S t_max_{0.0};
};
template <>
RotorMixerT<double>::RotorMixerT(const VehicleParams& v);
using RotorMixer = RotorMixerT<double>;

}  // namespace quadmc
