#pragma once
/// @file
/// `abs`: adaptive backstepping with nonlinear damping (dissertation 6.5, (6.80)):
///   u = u0 - a^ (.) phi - K (.) z2,  a^' = gamma z2 (.) phi,  phi = (q r, p r, p q),
///   a^(0) = the nominal Coriolis coefficients.

#include "quadmc/control/attitude_backstepping.hpp"

namespace quadmc::attitude {

struct Abs {
  static constexpr const char* kName = "abs";
  /// Unit of the gain the gain metrics report (a-hat: the Coriolis coefficients,
  /// dimensionless).
  static constexpr const char* kGainUnit = "1";
  template <class S>
  static Vec3<S> initial_gain(const AttitudeGainsT<S>&, const Vec3<S>& a_nominal) {
    return a_nominal.template cast<S>();
  }
  template <class S>
  static Vec3<S> command(const BacksteppingTermsT<S>& t, const AttitudeGainsT<S>& g,
                         const Vec3<S>&, const Vec3<S>& a_hat) {
    return t.u0 - a_hat.cwiseProduct(t.regressor) - g.K.cwiseProduct(t.z2);
  }
  template <class S>
  static void update(Vec3<S>& a_hat, const BacksteppingTermsT<S>& t,
                     const AttitudeGainsT<S>& g, double dt) {
    a_hat += (dt * g.gamma) * t.z2.cwiseProduct(t.regressor);
  }
};

}  // namespace quadmc::attitude
