#include "quadmc/math/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadmc {

Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

Eigen::Matrix3d euler_to_rotation(const Eigen::Vector3d& euler) {
  const double cf = std::cos(euler.x()), sf = std::sin(euler.x());
  const double ct = std::cos(euler.y()), st = std::sin(euler.y());
  const double cp = std::cos(euler.z()), sp = std::sin(euler.z());
  Eigen::Matrix3d R;
  R << cp * ct, cp * st * sf - sp * cf, sp * sf + cp * st * cf,  //
      sp * ct, cp * cf + sp * st * sf, sp * st * cf - sf * cp,   //
      -st, ct * sf, ct * cf;
  return R;
}

Eigen::Vector3d rotation_to_euler(const Eigen::Matrix3d& R) {
  const double s = std::clamp(-R(2, 0), -1.0, 1.0);
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(s), std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Quaterniond euler_to_quaternion(const Eigen::Vector3d& euler) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(euler.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(euler.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(euler.x(), Eigen::Vector3d::UnitX());
  return q.normalized();
}

Eigen::Vector3d quaternion_to_euler(const Eigen::Quaterniond& q) {
  return rotation_to_euler(q.toRotationMatrix());
}

Eigen::Matrix3d euler_rate_matrix(const Eigen::Vector3d& euler) {
  const double cf = std::cos(euler.x()), sf = std::sin(euler.x());
  const double ct = std::cos(euler.y()), tt = std::tan(euler.y());
  Eigen::Matrix3d P;
  P << 1.0, sf * tt, cf * tt,  //
      0.0, cf, -sf,            //
      0.0, sf / ct, cf / ct;
  return P;
}

}  // namespace quadmc
