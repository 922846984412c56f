#pragma once
/// @file
/// Euler-angle references of the attitude-only plant (dissertation 6.5.3, 7.5.3):
/// Theta_d(t) = a (.) sin(w t) per angle, and the attitude-law outputs
/// eta_d = (rho13d, rho23d, psi_d) with exact first and second derivatives (jets).

#include <Eigen/Core>

#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/jet.hpp"
#include "quadmc/sim/scenario.hpp"

namespace quadmc {

/// Reference at one instant.
struct EulerReference {
  Eigen::Vector3d euler, euler_rate;  ///< Theta_d [rad], Theta_d' [rad/s]
  AttitudeReference eta;              ///< outputs and derivatives
};

/// Evaluates the reference at t [s]. Pure.
inline EulerReference evaluate_euler_reference(const AttitudeReferenceParams& p,
                                               double t) {
  Jet2 th[3];
  EulerReference r;
  for (int i = 0; i < 3; ++i) {
    const double a = p.amplitude_rad[i], w = p.frequency_rad_s[i];
    const double s = std::sin(w * t), c = std::cos(w * t);
    th[i] = {a * s, a * w * c, -a * w * w * s};
    r.euler[i] = th[i].v;
    r.euler_rate[i] = th[i].d1;
  }
  const Jet2 sf = sin(th[0]), cf = cos(th[0]), st = sin(th[1]), sp = sin(th[2]),
             cp = cos(th[2]);
  // (3.3): rho13 = s_psi s_phi + c_psi s_theta c_phi, rho23 = s_psi s_theta c_phi - s_phi
  // c_psi.
  const Jet2 r13 = sp * sf + cp * st * cf;
  const Jet2 r23 = sp * st * cf - sf * cp;
  r.eta.eta = {r13.v, r23.v, th[2].v};
  r.eta.eta_dot = {r13.d1, r23.d1, th[2].d1};
  r.eta.eta_ddot = {r13.d2, r23.d2, th[2].d2};
  return r;
}

}  // namespace quadmc
