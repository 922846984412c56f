#pragma once
/// @file
/// The translational law of the quadrotor (docs/design.md, "Translational laws";
/// dissertation (5.21)-(5.27)): errors e_p = p - p_d, e_v = v - p_d', chi = integral of
/// e_p (controller state); per axis nu from a nested-saturation law (Law = Teel or
/// RobustTeel); then
///   F = g e3 - p_d'' - nu,  T = m0 |F|,  b3d = F / |F|,
/// so that with exact attitude and mass e_v' = nu + Delta.

#include <cmath>

#include "quadmc/control/nested_saturation.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Command of the translational law at one control sample.
template <class S = double>
struct TranslationalCommand {
  Vec3<S> nu;                   ///< virtual control [m/s^2], inertial
  Vec3<S> F;                    ///< g e3 - p_d'' - nu [m/s^2]
  Vec3<S> b3d;                  ///< desired third column of R_IB (unit)
  S thrust_n;                   ///< T = m0 |F| [N]
  qm::Mask<S> singular;         ///< |F| ~ 0: b3d undefined
  qm::Mask<S> outer_saturated;  ///< sigma3 beyond its linear region on any axis
};

/// Evaluates the law. Pure; inline for the time-step loop.
template <class Law, class S>
inline TranslationalCommand<S> translational_command(
    const NestedSaturationParamsT<S>& p, const S& mass0_kg, const Vec3<S>& chi,
    const Vec3<S>& e_p, const Vec3<S>& e_v, const Vec3<S>& a_ref) {
  TranslationalCommand<S> c;
  c.outer_saturated = qm::Mask<S>(false);
  for (int i = 0; i < 3; ++i) {
    const NestedSaturationOutput<S> o =
        nested_saturation_x<Law>(chi[i], e_p[i], e_v[i], p.axis[i], p);
    c.nu[i] = o.nu;
    c.outer_saturated = c.outer_saturated || o.outer_beyond_linear;
  }
  c.F = -a_ref - c.nu;
  c.F.z() += kGravity;
  const S n = c.F.norm();
  c.singular = !(n > 1e-9);
  c.b3d = qm::select(c.singular, Vec3<S>(0.0, 0.0, 1.0), Vec3<S>(c.F / n));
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
