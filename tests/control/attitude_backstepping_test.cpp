#include "quadmc/control/attitude_backstepping.hpp"

#include <gtest/gtest.h>

#include <random>

#include "quadmc/math/rotation.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "sim/rk4.hpp"

namespace quadmc {
namespace {

// A smooth analytic output reference eta_d(t) with exact derivatives.
AttitudeReference reference_at(double t) {
  AttitudeReference r;
  const Eigen::Vector3d a(0.2, -0.15, 0.6), w(1.3, 0.7, 2.1), p(0.1, 0.4, -0.3);
  for (int i = 0; i < 3; ++i) {
    r.eta[i] = a[i] * std::sin(w[i] * t + p[i]);
    r.eta_dot[i] = a[i] * w[i] * std::cos(w[i] * t + p[i]);
    r.eta_ddot[i] = -a[i] * w[i] * w[i] * std::sin(w[i] * t + p[i]);
  }
  return r;
}

// Checks alpha2' against a central difference of alpha2 along the motion
// R(t) = R0 exp(hat(w) t), chi(t) = chi0 + e0 t, eta_d(t) analytic.
void check_alpha2_dot(const Eigen::Matrix3d& R0, const Eigen::Vector3d& w,
                      const Eigen::Vector3d& chi0, double t0, const AttitudeGains& g) {
  const BacksteppingTerms c = backstepping_terms(R0, w, chi0, reference_at(t0), g);
  ASSERT_FALSE(c.singular);
  auto alpha_at = [&](double s) {
    const Eigen::Matrix3d Rs =
        R0 * Eigen::AngleAxisd(w.norm() * s, w.normalized()).toRotationMatrix();
    return backstepping_terms(Rs, w, chi0 + s * c.e, reference_at(t0 + s), g).alpha2;
  };
  const double h = 1e-5;
  const Eigen::Vector3d fd = (alpha_at(h) - alpha_at(-h)) / (2.0 * h);
  EXPECT_LT((fd - c.alpha2_dot).norm(), 1e-7 * (1.0 + c.alpha2_dot.norm()))
      << "fd " << fd.transpose() << " analytic " << c.alpha2_dot.transpose();
}

TEST(AttitudeBackstepping, DeterminantOfGIsCosSquaredPhi) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-1.4, 1.4), yaw(-3.1, 3.1), u(-3, 3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d e(ang(rng), ang(rng), yaw(rng));
    const Eigen::Matrix3d R = euler_to_rotation(e);
    const AttitudeKinematics k =
        attitude_kinematics(R, Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const double c2 = std::cos(e.x()) * std::cos(e.x());
    EXPECT_NEAR(k.G.determinant(), c2, 1e-12);
    EXPECT_NEAR(k.det_G, c2, 1e-12);
    // G agrees with the Euler-angle form of docs/design.md, "Attitude laws".
    EXPECT_NEAR(k.G(2, 1), std::sin(e.x()) / std::cos(e.y()), 1e-12);
    EXPECT_NEAR(k.G(2, 2), std::cos(e.x()) / std::cos(e.y()), 1e-12);
  }
}

TEST(AttitudeBackstepping, OutputRateIsGTimesOmega) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ang(-1.2, 1.2), u(-2, 2);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R0 =
        euler_to_rotation(Eigen::Vector3d(ang(rng), ang(rng), ang(rng)));
    const Eigen::Vector3d w(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    auto eta = [&](double s) {
      return attitude_kinematics(
                 R0 * Eigen::AngleAxisd(w.norm() * s, w.normalized()).toRotationMatrix(),
                 w)
          .eta;
    };
    const AttitudeKinematics k = attitude_kinematics(R0, w);
    EXPECT_LT(((eta(h) - eta(-h)) / (2 * h) - k.G * w).norm(), 1e-7);
    auto G = [&](double s) {
      return attitude_kinematics(
                 R0 * Eigen::AngleAxisd(w.norm() * s, w.normalized()).toRotationMatrix(),
                 w)
          .G;
    };
    EXPECT_LT(((G(h) - G(-h)) / (2 * h) - k.G_dot).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(AttitudeBackstepping, SolveGMatchesInverse) {
  const Eigen::Matrix3d R = euler_to_rotation(Eigen::Vector3d(0.4, -0.3, 2.0));
  const AttitudeKinematics k = attitude_kinematics(R, Eigen::Vector3d::Zero());
  const Eigen::Vector3d b(0.3, -1.2, 0.8);
  EXPECT_LT((solve_G(k.G, b) - k.G.inverse() * b).norm(), 1e-13);
}

TEST(AttitudeBackstepping, Alpha2DotMatchesFiniteDifferenceAtRandomStates) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ang(-1.0, 1.0), yaw(-3.0, 3.0), u(-2, 2);
  AttitudeGains g;
  g.lambda1 = {5, 10, 4};
  g.lambda2 = {10, 9, 8};
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R0 =
        euler_to_rotation(Eigen::Vector3d(ang(rng), ang(rng), yaw(rng)));
    check_alpha2_dot(R0, Eigen::Vector3d(u(rng), u(rng), u(rng)),
                     Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1, u(rng) + 3.0, g);
  }
}

TEST(AttitudeBackstepping, Alpha2DotMatchesFiniteDifferenceAlongSimulatedTrajectory) {
  // States taken along a simulated tumbling motion of the rigid body.
  VehicleParams v;
  const QuadrotorModel m(v);
  QuadrotorState s;
  s.q() = euler_to_quaternion(Eigen::Vector3d(0.1, -0.2, 0.3));
  s.w() = Eigen::Vector3d(0.8, -0.5, 0.4);
  QuadrotorInput in;
  in.torque_nm = Eigen::Vector3d(1e-3, 2e-3, -1e-3);
  const auto f = [&](double, const QuadrotorState::Vector& x) {
    return quadrotor_derivative(m, x, in);
  };
  Eigen::Vector3d chi(0.01, -0.02, 0.03);
  const AttitudeGains g;
  for (int k = 0; k < 1000; ++k) {
    if (k % 100 == 0) check_alpha2_dot(s.R(), s.w(), chi, k * 1e-3, g);
    s.x = rk4_step(f, k * 1e-3, s.x, 1e-3);
    s.normalize();
  }
}

TEST(AttitudeBackstepping, LyapunovDerivativeIdentityOfCommonPart) {
  // With u = u0 - f + (true f) and d = 0, z2' = u0 + f - alpha2' and
  // V' = -chi'L1 chi - z1'L2 z1 - z2'L3 z2 holds exactly (continuous time).
  const Eigen::Matrix3d R = euler_to_rotation(Eigen::Vector3d(0.3, -0.4, 0.9));
  const Eigen::Vector3d w(0.5, -0.7, 0.2), chi(0.02, -0.01, 0.05);
  const AttitudeGains g;
  const AttitudeReference ref = reference_at(1.3);
  const BacksteppingTerms t = backstepping_terms(R, w, chi, ref, g);
  const Eigen::Vector3d z1_dot = t.e_dot + g.lambda1.cwiseProduct(t.e);
  const Eigen::Vector3d z2_dot = t.u0 - t.alpha2_dot;  // u = u0 exactly cancels f
  const double Vdot = chi.dot(t.e) + t.z1.dot(z1_dot) + t.z2.dot(z2_dot);
  const double expect = -chi.dot(g.lambda1.cwiseProduct(chi)) -
                        t.z1.dot(g.lambda2.cwiseProduct(t.z1)) -
                        t.z2.dot(g.lambda3.cwiseProduct(t.z2));
  EXPECT_NEAR(Vdot, expect, 1e-12);
}

TEST(AttitudeBackstepping, SingularAtNinetyDegreesRoll) {
  const Eigen::Matrix3d R = euler_to_rotation(Eigen::Vector3d(M_PI / 2, 0.1, 0.0));
  const BacksteppingTerms t =
      backstepping_terms(R, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {}, {});
  EXPECT_TRUE(t.singular);
}

}  // namespace
}  // namespace quadmc
