#include "quadmc/math/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace quadmc {
namespace {

Eigen::Vector3d random_euler(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ang(-3.1, 3.1), pitch(-1.5, 1.5);
  return {ang(rng), pitch(rng), ang(rng)};
}

TEST(Rotation, EulerMatrixEulerRoundTrip) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d e = random_euler(rng);
    const Eigen::Vector3d back = rotation_to_euler(euler_to_rotation(e));
    EXPECT_LT((back - e).cwiseAbs().maxCoeff(), 1e-9) << e.transpose();
  }
}

TEST(Rotation, MatrixIsOrthonormalWithUnitDeterminant) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = euler_to_rotation(random_euler(rng));
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
              1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

TEST(Rotation, MatchesPrintedZyxMatrixElements) {
  // (3.3): R31 = -sin(theta), R32 = cos(theta) sin(phi), R21 = sin(psi) cos(theta).
  const Eigen::Vector3d e(0.3, -0.2, 1.1);
  const Eigen::Matrix3d R = euler_to_rotation(e);
  EXPECT_NEAR(R(2, 0), -std::sin(e.y()), 1e-15);
  EXPECT_NEAR(R(2, 1), std::cos(e.y()) * std::sin(e.x()), 1e-15);
  EXPECT_NEAR(R(1, 0), std::sin(e.z()) * std::cos(e.y()), 1e-15);
}

TEST(Rotation, QuaternionRoundTripAndAgreement) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d e = random_euler(rng);
    const Eigen::Quaterniond q = euler_to_quaternion(e);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((q.toRotationMatrix() - euler_to_rotation(e)).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((quaternion_to_euler(q) - e).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Rotation, EulerRateMatrixMatchesFiniteDifferenceOfSpinningBody) {
  // A body spinning at constant w_B: R(t) = R0 exp(hat(w) t); Euler rate = Psi(Theta) w.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d e = random_euler(rng);
    e.y() = std::clamp(e.y(), -1.3, 1.3);
    const Eigen::Vector3d w(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d R0 = euler_to_rotation(e);
    const double h = 1e-6;
    auto at = [&](double t) {
      const Eigen::Matrix3d Rt =
          R0 * Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
      return rotation_to_euler(Rt);
    };
    Eigen::Vector3d fd = (at(h) - at(-h)) / (2.0 * h);
    for (int k = 0; k < 3; ++k)
      fd[k] = fd[k];  // no wrap issue for small h away from +-pi
    const Eigen::Vector3d an = euler_rate_matrix(e) * w;
    if (std::fabs(std::fabs(e.x()) - M_PI) < 0.05 ||
        std::fabs(std::fabs(e.z()) - M_PI) < 0.05)
      continue;
    EXPECT_LT((fd - an).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + an.norm())) << e.transpose();
  }
}

TEST(Rotation, HatVee) {
  const Eigen::Vector3d a(1.0, -2.0, 0.5), b(0.3, 0.7, -1.1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((vee(hat(a)) - a).norm(), 1e-15);
  EXPECT_LT((hat(a) + hat(a).transpose()).norm(), 1e-15);
}

TEST(Rotation, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_NEAR(wrap_angle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(2.0 * M_PI + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-2.0 * M_PI - 0.1), -0.1, 1e-12);
}

}  // namespace
}  // namespace quadmc
