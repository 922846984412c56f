#pragma once
/// @file
/// `bs`: integral backstepping with nominal model compensation (dissertation 6.2):
///   u = u0 - f^(w),  f^ = a0 (.) (q r, p r, p q), a0 from the nominal inertia J0.

#include <cmath>

#include "quadmc/control/attitude_backstepping.hpp"

namespace quadmc::attitude {

struct Bs {
  static constexpr const char* kName = "bs";
  /// Unit of the gain the gain metrics report (no adapted gain (the gain metrics are
  /// NaN)).
  static constexpr const char* kGainUnit = "1";
  /// No adaptive gain: NaN (the gain metrics are then not defined).
  template <class S>
  static Vec3<S> initial_gain(const AttitudeGainsT<S>&, const Vec3<S>&) {
    return Vec3<S>::Constant(S(NAN));
  }
  template <class S>
  static Vec3<S> command(const BacksteppingTermsT<S>& t, const AttitudeGainsT<S>&,
                         const Vec3<S>& a_nominal, const Vec3<S>&) {
    return t.u0 - a_nominal.cwiseProduct(t.regressor);
  }
  template <class S>
  static void update(Vec3<S>&, const BacksteppingTermsT<S>&, const AttitudeGainsT<S>&,
                     double) {}
};

}  // namespace quadmc::attitude
