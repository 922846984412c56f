#pragma once
/// @file
/// Common part of the MIMO integral-backstepping attitude laws (docs/design.md,
/// "Attitude laws"; dissertation ch. 6-7).
///
/// Outputs eta = (rho13, rho23, psi) with rho_ij = R_IB(i, j); eta' = G(Theta) w_B with
///   G = [[-rho12, rho11, 0], [-rho22, rho21, 0], [0, s_phi/c_theta, c_phi/c_theta]],
///   det G = cos^2 phi.
/// The dissertation's per-channel design divides by rho21 (or rho12), zero at hover
/// (errata 4-5); tracking the three outputs jointly through G^-1 is regular whenever
/// |phi|, |theta| < 90 deg.
///
/// Common part (gains diagonal, per channel):
///   e = eta - eta_d (psi wrapped),  chi' = e,  z1 = e + L1 chi,
///   m = eta_d' - L1 e - chi - L2 z1,  alpha2 = G^-1 m,  z2 = w - alpha2,
///   alpha2' = G^-1 (m' - G' alpha2)  (exact, from the measured w),
///   u0 = alpha2' - G^T z1 - L3 z2.
/// The third step (command u = angular acceleration [rad/s^2], torque tau = J0 u) is a
/// law type of control/attitude/*.hpp with
///   static constexpr const char* kName;
///   template <class S> static Vec3<S> initial_gain(gains, a_nominal);
///   template <class S> static Vec3<S> command(terms, gains, a_nominal, gain);
///   template <class S> static void update(Vec3<S>& gain, terms, gains, dt);
/// where `gain` is the law's adaptive state (K^, a^, K or NaN).

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/attitude_gains.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Reference of the outputs and its first two derivatives.
template <class S = double>
struct AttitudeReferenceT {
  Vec3<S> eta{Vec3<S>::Zero()};       ///< (rho13d, rho23d, psi_d)
  Vec3<S> eta_dot{Vec3<S>::Zero()};   ///< its derivative [1/s]
  Vec3<S> eta_ddot{Vec3<S>::Zero()};  ///< second derivative [1/s^2]
};
using AttitudeReference = AttitudeReferenceT<double>;

/// Quantities of the common backstepping part at one instant.
template <class S = double>
struct BacksteppingTermsT {
  Vec3<S> eta, e, e_dot, z1, z2, alpha2, alpha2_dot, u0;
  Vec3<S> regressor;  ///< phi = (q r, p r, p q)
  Mat3<S> G;
  S det_G;
  qm::Mask<S> singular;  ///< G not invertible (|phi| or |theta| near 90 deg)
};
using BacksteppingTerms = BacksteppingTermsT<double>;

/// Coriolis coefficients a = ((Iyy-Izz)/Ixx, (Izz-Ixx)/Iyy, (Ixx-Iyy)/Izz) of a diagonal
/// inertia (Ixx, Iyy, Izz).
inline Eigen::Vector3d coriolis_coefficients(const Eigen::Vector3d& I) {
  return {(I.y() - I.z()) / I.x(), (I.z() - I.x()) / I.y(), (I.x() - I.y()) / I.z()};
}

/// Output map eta(R) = (R13, R23, psi) and G(R), G'(R, w); shared by laws and tests.
template <class S = double>
struct AttitudeKinematicsT {
  Vec3<S> eta;
  Mat3<S> G, G_dot;
  S det_G;
};
using AttitudeKinematics = AttitudeKinematicsT<double>;

/// Computes eta, G and G' from R_IB and w_B without trigonometry beyond psi's atan2:
/// s_phi/c_theta = R32/c^2, c_phi/c_theta = R33/c^2 with c^2 = R11^2 + R21^2.
template <class S>
inline AttitudeKinematicsT<S> attitude_kinematics(const Mat3<S>& R, const Vec3<S>& w) {
  AttitudeKinematicsT<S> k;
  const Mat3<S> Rd = R * hat(w);  // R' = R hat(w)
  const S c2 = R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0);
  const S c2d = 2.0 * (R(0, 0) * Rd(0, 0) + R(1, 0) * Rd(1, 0));
  k.eta = {R(0, 2), R(1, 2), qm::atan2(R(1, 0), R(0, 0))};
  const S g32 = R(2, 1) / c2, g33 = R(2, 2) / c2;
  k.G << -R(0, 1), R(0, 0), S(0.0),  //
      -R(1, 1), R(1, 0), S(0.0),     //
      S(0.0), g32, g33;
  k.G_dot << -Rd(0, 1), Rd(0, 0), S(0.0),  //
      -Rd(1, 1), Rd(1, 0), S(0.0),         //
      S(0.0), (Rd(2, 1) * c2 - R(2, 1) * c2d) / (c2 * c2),
      (Rd(2, 2) * c2 - R(2, 2) * c2d) / (c2 * c2);
  const S detA = R(0, 0) * R(1, 1) - R(0, 1) * R(1, 0);  // = R33
  k.det_G = detA * g33;
  return k;
}

/// Solves G x = b using the block-triangular structure of G.
template <class S>
inline Vec3<S> solve_G(const Mat3<S>& G, const Vec3<S>& b) {
  const S detA = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
  const S x0 = (G(1, 1) * b.x() - G(0, 1) * b.y()) / detA;
  const S x1 = (-G(1, 0) * b.x() + G(0, 0) * b.y()) / detA;
  return {x0, x1, (b.z() - G(2, 1) * x1) / G(2, 2)};
}

/// Common part of every law at one instant. Pure; allocation free.
template <class S>
inline BacksteppingTermsT<S> backstepping_terms(const Mat3<S>& R, const Vec3<S>& w,
                                                const Vec3<S>& chi,
                                                const AttitudeReferenceT<S>& ref,
                                                const AttitudeGainsT<S>& g) {
  BacksteppingTermsT<S> t;
  const AttitudeKinematicsT<S> k = attitude_kinematics(R, w);
  t.eta = k.eta;
  t.G = k.G;
  t.det_G = k.det_G;
  t.singular = !(k.det_G > 1e-9) || !(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0) > 1e-12);
  t.e = k.eta - ref.eta;
  t.e.z() = wrap_angle(t.e.z());
  t.e_dot = k.G * w - ref.eta_dot;
  const Vec3<S>& L1 = g.lambda1;
  const Vec3<S>& L2 = g.lambda2;
  t.z1 = t.e + L1.cwiseProduct(chi);
  const Vec3<S> m = ref.eta_dot - L1.cwiseProduct(t.e) - chi - L2.cwiseProduct(t.z1);
  t.alpha2 = solve_G(k.G, m);
  t.z2 = w - t.alpha2;
  const Vec3<S> z1_dot = t.e_dot + L1.cwiseProduct(t.e);
  const Vec3<S> m_dot =
      ref.eta_ddot - L1.cwiseProduct(t.e_dot) - t.e - L2.cwiseProduct(z1_dot);
  t.alpha2_dot = solve_G(k.G, Vec3<S>(m_dot - k.G_dot * t.alpha2));
  t.u0 = t.alpha2_dot - k.G.transpose() * t.z1 - g.lambda3.cwiseProduct(t.z2);
  t.regressor = {w.y() * w.z(), w.x() * w.z(), w.x() * w.y()};
  return t;
}

/// Double versions of the kernels above that also accept Eigen expressions.
inline AttitudeKinematics attitude_kinematics(const Eigen::Matrix3d& R,
                                              const Eigen::Vector3d& w) {
  return attitude_kinematics<double>(R, w);
}
inline Eigen::Vector3d solve_G(const Eigen::Matrix3d& G, const Eigen::Vector3d& b) {
  return solve_G<double>(G, b);
}
inline BacksteppingTerms backstepping_terms(const Eigen::Matrix3d& R,
                                            const Eigen::Vector3d& w,
                                            const Eigen::Vector3d& chi,
                                            const AttitudeReference& ref,
                                            const AttitudeGains& g) {
  return backstepping_terms<double>(R, w, chi, ref, g);
}

/// Command of the sliding third steps (sbs, asbs1, asbs2):
///   u = u0 - K (.) sgn(z2)  [- f^(w) with model_compensation].
template <class S>
inline Vec3<S> sliding_attitude_command(const BacksteppingTermsT<S>& t,
                                        const AttitudeGainsT<S>& g,
                                        const Vec3<S>& a_nominal, const Vec3<S>& gain) {
  Vec3<S> u;
  for (int i = 0; i < 3; ++i) u[i] = t.u0[i] - gain[i] * g.switching(t.z2[i]);
  if (g.model_compensation) u -= a_nominal.cwiseProduct(t.regressor);
  return u;
}

}  // namespace quadmc
