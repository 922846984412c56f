#pragma once
/// @file
/// MIMO integral-backstepping attitude laws (DESIGN section 5, dissertation ch. 6-7).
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
/// Third steps (command u = angular acceleration [rad/s^2], torque tau = J0 u):
///   bs    : u = u0 - f^(w)                       (f = (a_phi qr, a_theta pr, a_psi pq))
///   abs   : u = u0 - a^ (.) phi - K (.) z2,       a^' = gamma z2 (.) phi
///   sbs   : u = u0 - K (.) sgn(z2)
///   asbs1 : u = u0 - K^ (.) sgn(z2),              K^' = gamma |z2|
///   asbs2 : u = u0 - K^ (.) sgn(z2),  K^' = gamma |z2| sign(|z2| - eps) if K^ > mu, else
///   mu
/// The sliding variants subtract f^ only with model_compensation = true.

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "quadmc/math/rotation.hpp"
#include "quadmc/math/switching.hpp"

namespace quadmc {

/// Third step of the attitude backstepping design (contract names in comments).
enum class AttitudeLaw {
  kBs,     ///< `bs`: backstepping with nominal model compensation (6.2)
  kAbs,    ///< `abs`: adaptive backstepping + nonlinear damping (6.5, (6.80))
  kSbs,    ///< `sbs`: sliding backstepping, fixed gain (7.4, 7.5)
  kAsbs1,  ///< `asbs1`: adaptive sliding, Huang law (7.3.1, (7.18))
  kAsbs2,  ///< `asbs2`: adaptive sliding, Plestan law (7.3.2, (7.20))
};

/// Contract name of a law (`bs`, `abs`, ...).
std::string attitude_law_name(AttitudeLaw l);

/// Gains of the attitude laws, per output channel (rho13, rho23, psi) / body axis.
/// Defaults: dissertation ch. 8 (gamma not given there: 5).
struct AttitudeGains {
  Eigen::Vector3d lambda1{3.0, 12.0, 3.0};  ///< L1 (integral) [1/s]
  Eigen::Vector3d lambda2{2.0, 6.0, 2.0};   ///< L2 [1/s]
  Eigen::Vector3d lambda3{1.0, 6.0, 1.0};   ///< L3 [1/s] (may be 0)
  Eigen::Vector3d K{5.0, 5.0, 5.0};  ///< K: damping (abs), gain (sbs), K^(0) (asbs)
  double gamma{5.0};                 ///< adaptation rate
  double mu{0.01};                   ///< asbs2 lower bound of K^
  double epsilon{0.1};               ///< asbs2 boundary |z2| = eps [rad/s]
  Switching switching{SwitchingKind::kTanh, 0.05};  ///< sgn of the sliding terms
  bool model_compensation{false};  ///< sliding variants: also subtract f^(w)
  /// Throws std::invalid_argument naming `gains.attitude.<key>`.
  void validate() const;
};

/// Reference of the outputs and its first two derivatives.
struct AttitudeReference {
  Eigen::Vector3d eta{0.0, 0.0, 0.0};       ///< (rho13d, rho23d, psi_d)
  Eigen::Vector3d eta_dot{0.0, 0.0, 0.0};   ///< its derivative [1/s]
  Eigen::Vector3d eta_ddot{0.0, 0.0, 0.0};  ///< second derivative [1/s^2]
};

/// Quantities of the common backstepping part at one instant.
struct BacksteppingTerms {
  Eigen::Vector3d eta, e, e_dot, z1, z2, alpha2, alpha2_dot, u0;
  Eigen::Vector3d regressor;  ///< phi = (q r, p r, p q)
  Eigen::Matrix3d G;
  double det_G;
  bool singular;  ///< G not invertible (|phi| or |theta| near 90 deg)
};

/// Per-simulation mutable state of an attitude law.
struct AttitudeState {
  Eigen::Vector3d chi{0.0, 0.0, 0.0};   ///< integral of e
  Eigen::Vector3d gain{NAN, NAN, NAN};  ///< K^ (sliding), a^ (abs), K (sbs), NaN (bs)
};

/// Coriolis coefficients a = ((Iyy-Izz)/Ixx, (Izz-Ixx)/Iyy, (Ixx-Iyy)/Izz) of a diagonal
/// inertia (Ixx, Iyy, Izz).
inline Eigen::Vector3d coriolis_coefficients(const Eigen::Vector3d& I) {
  return {(I.y() - I.z()) / I.x(), (I.z() - I.x()) / I.y(), (I.x() - I.y()) / I.z()};
}

/// Output map eta(R) = (R13, R23, psi) and G(R), G'(R, w); shared by laws and tests.
struct AttitudeKinematics {
  Eigen::Vector3d eta;
  Eigen::Matrix3d G, G_dot;
  double det_G;
};

/// Computes eta, G and G' from R_IB and w_B without trigonometry beyond psi's atan2:
/// s_phi/c_theta = R32/c^2, c_phi/c_theta = R33/c^2 with c^2 = R11^2 + R21^2.
inline AttitudeKinematics attitude_kinematics(const Eigen::Matrix3d& R,
                                              const Eigen::Vector3d& w) {
  AttitudeKinematics k;
  const Eigen::Matrix3d Rd = R * hat(w);  // R' = R hat(w)
  const double c2 = R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0);
  const double c2d = 2.0 * (R(0, 0) * Rd(0, 0) + R(1, 0) * Rd(1, 0));
  k.eta = {R(0, 2), R(1, 2), std::atan2(R(1, 0), R(0, 0))};
  const double g32 = R(2, 1) / c2, g33 = R(2, 2) / c2;
  k.G << -R(0, 1), R(0, 0), 0.0,  //
      -R(1, 1), R(1, 0), 0.0,     //
      0.0, g32, g33;
  k.G_dot << -Rd(0, 1), Rd(0, 0), 0.0,  //
      -Rd(1, 1), Rd(1, 0), 0.0,         //
      0.0, (Rd(2, 1) * c2 - R(2, 1) * c2d) / (c2 * c2),
      (Rd(2, 2) * c2 - R(2, 2) * c2d) / (c2 * c2);
  const double detA = R(0, 0) * R(1, 1) - R(0, 1) * R(1, 0);  // = R33
  k.det_G = detA * g33;
  return k;
}

/// Solves G x = b using the block-triangular structure of G.
inline Eigen::Vector3d solve_G(const Eigen::Matrix3d& G, const Eigen::Vector3d& b) {
  const double detA = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
  const double x0 = (G(1, 1) * b.x() - G(0, 1) * b.y()) / detA;
  const double x1 = (-G(1, 0) * b.x() + G(0, 0) * b.y()) / detA;
  return {x0, x1, (b.z() - G(2, 1) * x1) / G(2, 2)};
}

/// Common part of every law at one instant. Pure; allocation free.
inline BacksteppingTerms backstepping_terms(const Eigen::Matrix3d& R,
                                            const Eigen::Vector3d& w,
                                            const Eigen::Vector3d& chi,
                                            const AttitudeReference& ref,
                                            const AttitudeGains& g) {
  BacksteppingTerms t;
  const AttitudeKinematics k = attitude_kinematics(R, w);
  t.eta = k.eta;
  t.G = k.G;
  t.det_G = k.det_G;
  t.singular = !(k.det_G > 1e-9) || !(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0) > 1e-12);
  t.e = k.eta - ref.eta;
  t.e.z() = wrap_angle(t.e.z());
  t.e_dot = k.G * w - ref.eta_dot;
  const Eigen::Vector3d& L1 = g.lambda1;
  const Eigen::Vector3d& L2 = g.lambda2;
  t.z1 = t.e + L1.cwiseProduct(chi);
  const Eigen::Vector3d m =
      ref.eta_dot - L1.cwiseProduct(t.e) - chi - L2.cwiseProduct(t.z1);
  t.alpha2 = solve_G(k.G, m);
  t.z2 = w - t.alpha2;
  const Eigen::Vector3d z1_dot = t.e_dot + L1.cwiseProduct(t.e);
  const Eigen::Vector3d m_dot =
      ref.eta_ddot - L1.cwiseProduct(t.e_dot) - t.e - L2.cwiseProduct(z1_dot);
  t.alpha2_dot = solve_G(k.G, m_dot - k.G_dot * t.alpha2);
  t.u0 = t.alpha2_dot - k.G.transpose() * t.z1 - g.lambda3.cwiseProduct(t.z2);
  t.regressor = {w.y() * w.z(), w.x() * w.z(), w.x() * w.y()};
  return t;
}

/// Initial gain state of law L: a^(0) = nominal a for abs, K for the sliding laws.
template <AttitudeLaw L>
inline Eigen::Vector3d attitude_initial_gain(const AttitudeGains& g,
                                             const Eigen::Vector3d& a_nominal) {
  if constexpr (L == AttitudeLaw::kBs) {
    return Eigen::Vector3d::Constant(NAN);
  } else if constexpr (L == AttitudeLaw::kAbs) {
    return a_nominal;
  } else {
    return g.K;
  }
}

/// Command u [rad/s^2] of law L from the common terms and the law's state.
template <AttitudeLaw L>
inline Eigen::Vector3d attitude_command(const BacksteppingTerms& t,
                                        const AttitudeGains& g,
                                        const Eigen::Vector3d& a_nominal,
                                        const AttitudeState& s) {
  if constexpr (L == AttitudeLaw::kBs) {
    return t.u0 - a_nominal.cwiseProduct(t.regressor);
  } else if constexpr (L == AttitudeLaw::kAbs) {
    return t.u0 - s.gain.cwiseProduct(t.regressor) - g.K.cwiseProduct(t.z2);
  } else {
    Eigen::Vector3d u;
    for (int i = 0; i < 3; ++i) u[i] = t.u0[i] - s.gain[i] * g.switching(t.z2[i]);
    if (g.model_compensation) u -= a_nominal.cwiseProduct(t.regressor);
    return u;
  }
}

/// Advances the law's state by one control period dt [s] (explicit Euler).
/// asbs2 is projected onto K^ >= mu, the invariant of its continuous-time law.
template <AttitudeLaw L>
inline void attitude_update(AttitudeState& s, const BacksteppingTerms& t,
                            const AttitudeGains& g, double dt) {
  s.chi += dt * t.e;
  if constexpr (L == AttitudeLaw::kAbs) {
    s.gain += (dt * g.gamma) * t.z2.cwiseProduct(t.regressor);
  } else if constexpr (L == AttitudeLaw::kAsbs1) {
    s.gain += (dt * g.gamma) * t.z2.cwiseAbs();
  } else if constexpr (L == AttitudeLaw::kAsbs2) {
    for (int i = 0; i < 3; ++i) {
      const double a = std::fabs(t.z2[i]);
      const double rate =
          s.gain[i] > g.mu
              ? g.gamma * a * (a > g.epsilon ? 1.0 : (a < g.epsilon ? -1.0 : 0.0))
              : g.mu;
      s.gain[i] = std::fmax(s.gain[i] + dt * rate, g.mu);
    }
  }
}

}  // namespace quadmc
