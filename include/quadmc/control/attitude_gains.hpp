#pragma once
/// @file
/// Gains of the attitude backstepping laws (`[gains.attitude]`), per output channel
/// (rho13, rho23, psi) / body axis. Defaults: dissertation ch. 8 (gamma not given
/// there: 5). The laws: control/attitude_backstepping.hpp (common part) and
/// control/attitude/*.hpp (third steps).

#include <Eigen/Core>

#include "quadmc/math/switching.hpp"

namespace quadmc {

/// Gains of the attitude laws, in scalar type S (double; a batch type holding each lane's
/// sampled gains in the batched engine).
template <class S = double>
struct AttitudeGainsT {
  Eigen::Matrix<S, 3, 1> lambda1{3.0, 12.0, 3.0};  ///< L1 (integral) [1/s]
  Eigen::Matrix<S, 3, 1> lambda2{2.0, 6.0, 2.0};   ///< L2 [1/s]
  Eigen::Matrix<S, 3, 1> lambda3{1.0, 6.0, 1.0};   ///< L3 [1/s] (may be 0)
  /// K: damping (abs) [1/s], gain (sbs) and K^(0) (asbs1/asbs2) [rad/s^2].
  Eigen::Matrix<S, 3, 1> K{5.0, 5.0, 5.0};
  S gamma{5.0};    ///< adaptation rate
  S mu{0.01};      ///< asbs2 lower bound of K^ [rad/s^2]
  S epsilon{0.1};  ///< asbs2 boundary |z2| = eps [rad/s]
  SwitchingT<S> switching{SwitchingKind::kTanh, 0.05};  ///< sgn of the sliding terms
  bool model_compensation{false};  ///< sliding variants: also subtract f^(w)
  /// Throws std::invalid_argument naming `gains.attitude.<key>`.
  void validate() const;
};
template <>
void AttitudeGainsT<double>::validate() const;
using AttitudeGains = AttitudeGainsT<double>;

}  // namespace quadmc
