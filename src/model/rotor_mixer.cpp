#include "quadmc/model/rotor_mixer.hpp"

#include <Eigen/LU>

namespace quadmc {

template <>
RotorMixerT<double>::RotorMixerT(const VehicleParams& v) : t_max_(v.max_rotor_thrust_n()) {
  const double l = v.arm_m, c = v.yaw_moment_ratio_m;
  M_ << 1.0, 1.0, 1.0, 1.0,  //
      0.0, l, 0.0, -l,       //
      -l, 0.0, l, 0.0,       //
      c, -c, c, -c;
  M_inv_ = M_.inverse();
}

}  // namespace quadmc
