#include "quadmc/math/quaternion.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace quadmc {

QuaternionT<double> eigen_from_two_vectors(const Eigen::Vector3d& u,
                                           const Eigen::Vector3d& v) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(u, v);
  return {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace quadmc
