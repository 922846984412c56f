#pragma once
/// @file
/// Translational controller of the quadrotor (DESIGN section 4, dissertation
/// (5.21)-(5.27)). Errors e_p = p - p_d, e_v = v - p_d', chi = integral of e_p
/// (controller state). Per axis nu from the nested-saturation law; then
///   F = g e3 - p_d'' - nu,  T = m0 |F|,  b3d = F / |F|,
/// so that with exact attitude and mass e_v' = nu + Delta.

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/nested_saturation.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Command of the translational law at one control sample.
struct TranslationalCommand {
  Eigen::Vector3d nu;    ///< virtual control [m/s^2], inertial
  Eigen::Vector3d F;     ///< g e3 - p_d'' - nu [m/s^2]
  Eigen::Vector3d b3d;   ///< desired third column of R_IB (unit)
  double thrust_n;       ///< T = m0 |F| [N]
  bool singular;         ///< |F| ~ 0: b3d undefined
  bool outer_saturated;  ///< sigma3 beyond its linear region on any axis
};

/// Evaluates the law. Pure; inline for the time-step loop.
template <TranslationalLaw Law>
inline TranslationalCommand translational_command(const NestedSaturationParams& p,
                                                  double mass0_kg,
                                                  const Eigen::Vector3d& chi,
                                                  const Eigen::Vector3d& e_p,
                                                  const Eigen::Vector3d& e_v,
                                                  const Eigen::Vector3d& a_ref) {
  TranslationalCommand c;
  c.outer_saturated = false;
  for (int i = 0; i < 3; ++i) {
    const NestedSaturationOutput o =
        nested_saturation_x<Law>(chi[i], e_p[i], e_v[i], p.axis[i], p);
    c.nu[i] = o.nu;
    c.outer_saturated = c.outer_saturated || o.outer_beyond_linear;
  }
  c.F = -a_ref - c.nu;
  c.F.z() += kGravity;
  const double n = c.F.norm();
  c.singular = !(n > 1e-9);
  c.b3d = c.singular ? Eigen::Vector3d(0.0, 0.0, 1.0) : Eigen::Vector3d(c.F / n);
  c.thrust_n = mass0_kg * n;
  return c;
}

/// ZYX roll and pitch (phi_d, theta_d) [rad] whose third column is b3d at yaw psi [rad].
inline Eigen::Vector2d roll_pitch_of_b3(const Eigen::Vector3d& b3d, double psi) {
  // Rz(-psi) b3 = (s_theta c_phi, -s_phi, c_theta c_phi).
  const double c = std::cos(psi), s = std::sin(psi);
  const double bx = c * b3d.x() + s * b3d.y();
  const double by = -s * b3d.x() + c * b3d.y();
  return {std::atan2(-by, std::sqrt(bx * bx + b3d.z() * b3d.z())),
          std::atan2(bx, b3d.z())};
}

}  // namespace quadmc
