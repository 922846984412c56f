#pragma once
/// @file
/// Rotor mixer of dissertation (3.40), + configuration:
///   [T, tau_phi, tau_theta, tau_psi]^T = M [T1, T2, T3, T4]^T,
///   M = [[1,1,1,1], [0,l,0,-l], [-l,0,l,0], [c,-c,c,-c]],  c = c_Q / c_T.
/// A commanded wrench maps to rotor thrusts, each clipped to [0, T_max], and back.

#include <Eigen/Core>

#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Wrench actually applied after rotor limits.
struct MixedWrench {
  Eigen::Vector4d rotor_thrust_n;  ///< T1..T4 after clipping [N].
  double thrust_n;                 ///< Applied total thrust [N].
  Eigen::Vector3d torque_nm;       ///< Applied body torque [N m].
  bool clipped;                    ///< True when any rotor hit 0 or T_max.
};

/// Constant mixer data (built once per simulation, shared read-only).
class RotorMixer {
 public:
  RotorMixer() = default;
  explicit RotorMixer(const VehicleParams& v);

  /// Maps the commanded wrench (T [N], tau [N m]) through the rotor limits.
  MixedWrench apply(double thrust_n, const Eigen::Vector3d& torque_nm) const {
    Eigen::Vector4d w(thrust_n, torque_nm.x(), torque_nm.y(), torque_nm.z());
    Eigen::Vector4d t = M_inv_ * w;
    bool clipped = false;
    for (int i = 0; i < 4; ++i) {
      if (t[i] < 0.0) {
        t[i] = 0.0;
        clipped = true;
      } else if (t[i] > t_max_) {
        t[i] = t_max_;
        clipped = true;
      }
    }
    const Eigen::Vector4d a = M_ * t;
    return {t, a[0], a.tail<3>(), clipped};
  }
  const Eigen::Matrix4d& matrix() const { return M_; }
  double max_rotor_thrust_n() const { return t_max_; }

 private:
  Eigen::Matrix4d M_{Eigen::Matrix4d::Identity()};
  Eigen::Matrix4d M_inv_{Eigen::Matrix4d::Identity()};
  double t_max_{0.0};
};

}  // namespace quadmc
