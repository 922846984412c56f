// Quaternion arithmetic in scalar type S (math/quaternion.hpp): for double each function
// gives Eigen::Quaterniond's bits in every one of Eigen's branches, and each lane of a
// batch whose lanes take different branches gives the double's bits.
#include "quadmc/math/batch.hpp"
// (clang-format off keeps the batch type first)
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cstdint>
#include <random>

#include "quadmc/math/quaternion.hpp"
#include "quadmc/math/rotation.hpp"

namespace quadmc {
namespace {

constexpr int W = 4;
using B = qm::Batch<W>;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
#define EXPECT_QUAT_EQ(q, e)                                              \
  do {                                                                    \
    EXPECT_TRUE(same_bits((q).w, (e).w())) << (q).w << " vs " << (e).w(); \
    EXPECT_TRUE(same_bits((q).x, (e).x())) << (q).x << " vs " << (e).x(); \
    EXPECT_TRUE(same_bits((q).y, (e).y())) << (q).y << " vs " << (e).y(); \
    EXPECT_TRUE(same_bits((q).z, (e).z())) << (q).z << " vs " << (e).z(); \
  } while (0)

QuaternionT<double> ours(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

// Rotations that take each of Eigen's four branches of the matrix conversion: a small
// rotation (trace > 0) and rotations by nearly pi about x, y and z (largest diagonal
// entry 0, 1, 2).
std::array<Eigen::Matrix3d, 4> branch_rotations(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const auto about = [&](const Eigen::Vector3d& axis, double angle) {
    const Eigen::Vector3d a =
        (axis + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1).normalized();
    return Eigen::AngleAxisd(angle, a).toRotationMatrix();
  };
  return {about(Eigen::Vector3d(u(rng), u(rng), 1.0), 0.3 + u(rng)),
          about(Eigen::Vector3d::UnitX(), 3.0 + u(rng)),
          about(Eigen::Vector3d::UnitY(), 3.0 + u(rng)),
          about(Eigen::Vector3d::UnitZ(), 3.0 + u(rng))};
}

TEST(Quaternion, DoubleFunctionsGiveEigensBitsInEveryBranch) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int branch_hits[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 200; ++trial) {
    const std::array<Eigen::Matrix3d, 4> Rs = branch_rotations(rng);
    for (int b = 0; b < 4; ++b) {
      const Eigen::Matrix3d& R = Rs[b];
      const Eigen::Quaterniond e(R);
      EXPECT_QUAT_EQ(quaternion_from_rotation<double>(R), e);
      if (b == 0) branch_hits[0] += R.trace() > 0.0;
      if (b > 0) {
        Eigen::Index i;
        R.diagonal().maxCoeff(&i);
        branch_hits[b] += R.trace() <= 0.0 && i == b - 1;
      }
    }
    const Eigen::Quaterniond a(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)));
    const Eigen::Quaterniond c(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)));
    EXPECT_QUAT_EQ(ours(a) * ours(c), a * c);
    EXPECT_QUAT_EQ(inverse(ours(a)), a.inverse());
    const Eigen::Vector3d v0(u(rng), u(rng), u(rng)), v1(u(rng), u(rng), u(rng));
    EXPECT_QUAT_EQ(quaternion_from_two_vectors<double>(v0, v1),
                   Eigen::Quaterniond::FromTwoVectors(v0, v1));
    // Opposite vectors: Eigen's SVD construction.
    const Eigen::Vector3d opp = -2.5 * v0;
    EXPECT_QUAT_EQ(quaternion_from_two_vectors<double>(v0, opp),
                   Eigen::Quaterniond::FromTwoVectors(v0, opp));
  }
  for (int b = 0; b < 4; ++b) EXPECT_EQ(branch_hits[b], 200) << "branch " << b;
  const Eigen::Quaterniond zero(0.0, 0.0, 0.0, 0.0);
  EXPECT_QUAT_EQ(inverse(ours(zero)), zero.inverse());
}

TEST(Quaternion, BatchLanesInDifferentBranchesGiveTheDoublesBits) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // Lane i takes matrix branch i; lane 1 also has opposite vectors.
    const std::array<Eigen::Matrix3d, 4> Rs = branch_rotations(rng);
    Mat3<B> R;
    std::array<Eigen::Vector3d, W> as, bs;
    Vec3<B> a, b;
    for (int i = 0; i < W; ++i) {
      for (int k = 0; k < 9; ++k) R.coeffRef(k).set(i, Rs[i].coeff(k));
      as[i] = Eigen::Vector3d(u(rng), u(rng), u(rng));
      bs[i] = i == 1 ? Eigen::Vector3d(-3.0 * as[i])
                     : Eigen::Vector3d(u(rng), u(rng), u(rng));
      if (i == 3) bs[i].setZero();  // a zero vector, which normalized() leaves alone
      for (int k = 0; k < 3; ++k) {
        a[k].set(i, as[i][k]);
        b[k].set(i, bs[i][k]);
      }
    }
    const QuaternionT<B> qr = quaternion_from_rotation<B>(R);
    const QuaternionT<B> qv = quaternion_from_two_vectors<B>(a, b);
    const QuaternionT<B> prod = qr * qv, inv = inverse(qv);
    for (int i = 0; i < W; ++i) {
      const QuaternionT<double> er = quaternion_from_rotation<double>(Rs[i]);
      const QuaternionT<double> ev = quaternion_from_two_vectors<double>(as[i], bs[i]);
      const QuaternionT<double> ep = er * ev, ei = inverse(ev);
      const auto lane = [i](const QuaternionT<B>& q) {
        return Eigen::Quaterniond(q.w[i], q.x[i], q.y[i], q.z[i]);
      };
      EXPECT_QUAT_EQ(er, lane(qr));
      EXPECT_QUAT_EQ(ev, lane(qv));
      EXPECT_QUAT_EQ(ep, lane(prod));
      EXPECT_QUAT_EQ(ei, lane(inv));
    }
  }
}

TEST(Quaternion, FirstCaseTakesTheFirstMatchingCasePerLane) {
  B x;
  for (int i = 0; i < W; ++i) x.set(i, i);  // 0 1 2 3
  int evaluated = 0;
  const B r = qm::FirstCase<B, B>(B(-1.0))
                  .when(x > 1.5,
                        [&] {
                          ++evaluated;
                          return B(10.0);
                        })
                  .when(x > 0.5,
                        [&] {
                          ++evaluated;
                          return B(20.0);
                        })
                  .when(x > 5.0,
                        [&] {
                          ++evaluated;
                          return B(30.0);
                        })  // no lane
                  .otherwise([&] {
                    ++evaluated;
                    return B(40.0);
                  });
  EXPECT_EQ(r[0], 40.0);
  EXPECT_EQ(r[1], 20.0);
  EXPECT_EQ(r[2], 10.0);
  EXPECT_EQ(r[3], 10.0);
  EXPECT_EQ(evaluated, 3);  // the case no lane takes is not evaluated
  int d = 0;
  const double s = qm::FirstCase<double, double>(0.0)
                       .when(true,
                             [&] {
                               ++d;
                               return 1.0;
                             })
                       .when(true,
                             [&] {
                               ++d;
                               return 2.0;
                             })
                       .otherwise([&] {
                         ++d;
                         return 3.0;
                       });
  EXPECT_EQ(s, 1.0);
  EXPECT_EQ(d, 1);  // double: only the taken case
}

}  // namespace
}  // namespace quadmc
