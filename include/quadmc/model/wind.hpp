#pragma once
/// @file
/// Wind and rotor drag of the quadrotor (`[wind]`; docs/design.md, "Wind and drag"): a
/// mean wind plus Dryden turbulence (MIL-F-8785C low-altitude form) realised by exactly
/// discretised shaping filters, felt through the rotor drag F = -R D R^T (v - w).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace quadmc {

/// Dryden scales of the three turbulence components (u along the mean wind, v across
/// it, w vertical; wind axes).
struct DrydenScales {
  Eigen::Vector3d sigma_m_s{0.0, 0.0, 0.0};  ///< standard deviations [m/s]
  Eigen::Vector3d length_m{0.0, 0.0, 0.0};   ///< length scales L [m]
  double airspeed_m_s{0.0};  ///< V: the speed the frozen turbulence passes at [m/s]
  /// Analytic one-sided PSD (MIL-F-8785C) of component i at angular frequency
  /// omega [rad/s], in (m/s)^2 / (rad/s): u: s^2 (2L / pi V) / (1 + (L w / V)^2), v and
  /// w: s^2 (L / pi V) (1 + 3 (L w / V)^2) / (1 + (L w / V)^2)^2. Integrates to s^2.
  double psd(int i, double omega_rad_s) const;
};

/// Wind parameters. Everything off (0) by default.
struct WindParams {
  /// Mean wind velocity w0 [m/s], inertial (NED): the air moves along it.
  Eigen::Vector3d mean_m_s{0.0, 0.0, 0.0};
  /// Wind speed at 20 ft (6.1 m) [m/s] of the MIL-F-8785C low-altitude model:
  /// sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
  /// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft); 0: no turbulence
  /// (unless sigma_m_s is given).
  double w20_m_s{0.0};
  double altitude_m{10.0};  ///< altitude h of those formulas [m], 3 ... 300
  /// Given directly instead (u, v, w) [m/s]; any nonzero: the formulas are not used.
  Eigen::Vector3d sigma_m_s{0.0, 0.0, 0.0};
  /// Length scales (u, v, w) [m] with sigma_m_s given directly (each > 0).
  Eigen::Vector3d length_m{0.0, 0.0, 0.0};
  /// Rotor-drag coefficients D = diag(dx, dy, dz) [kg/s], body axes: the force
  /// F = -R D R^T (v - w) acts on the vehicle; 0: no drag.
  Eigen::Vector3d drag_kg_s{0.0, 0.0, 0.0};

  bool turbulence() const;  ///< any Dryden component
  bool drag() const { return (drag_kg_s.array() != 0.0).any(); }  ///< any drag
  bool active() const { return drag(); }  ///< the plant feels anything
  /// The Dryden scales; V = |mean_m_s|.
  DrydenScales scales() const;
  /// Throws std::invalid_argument naming `wind.<key>`: finite values, drag >= 0,
  /// altitude in [3, 300] m, w20 >= 0, sigma >= 0 with every length > 0, turbulence
  /// needing |mean| >= 0.1 m/s (it is advected at that speed) and some drag, a mean
  /// wind needing some drag.
  void validate() const;
};

/// Exact discretisation of the Dryden shaping filters for steps of h seconds: u is an
/// Ornstein-Uhlenbeck process (a = exp(-V h / L), x+ = a x + s sqrt(1 - a^2) n), v and w
/// the second-order filters s sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2 (T = L / V) as a
/// companion-form state x'' + (2/T) x' + x / T^2 = white noise, stepped with exp(A h)
/// and the covariance P - exp(A h) P exp(A h)^T (P the stationary covariance), all
/// started in the stationary distribution.
class DrydenFilter {
 public:
  DrydenFilter(const DrydenScales& s, double h);
  /// The realisation at t = k h, k = 0 .. n - 1, in wind axes (u, v, w) [m/s]; the
  /// normal deviates come from the counter-based stream `seed` (Box-Muller on
  /// splitmix64 words), so the series is a pure function of (scales, h, n, seed).
  std::vector<Eigen::Vector3d> series(std::size_t n, std::uint64_t seed) const;

 private:
  DrydenScales s_;
  double a_u_{0.0}, b_u_{0.0};
  Eigen::Matrix2d phi_[2];     // v, w: exp(A h)
  Eigen::Matrix2d chol_[2];    // v, w: Cholesky factor of the step covariance
  Eigen::Matrix2d p_chol_[2];  // v, w: Cholesky factor of the stationary covariance
  Eigen::RowVector2d c_[2];    // v, w: output row
};

/// The gust velocity series of `wind` in inertial (NED) axes at t = k h, k = 0 .. n - 1
/// (u along the horizontal direction of the mean wind, v to its right, w down); empty
/// without turbulence.
std::vector<Eigen::Vector3d> wind_gusts(const WindParams& wind, double h, std::size_t n,
                                        std::uint64_t seed);

}  // namespace quadmc
