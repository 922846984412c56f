#pragma once
/// @file
/// `sbs`: sliding backstepping with a fixed gain (dissertation 7.4, second method; 7.5):
///   u = u0 - K (.) sgn(z2).

#include "quadmc/control/attitude_backstepping.hpp"

namespace quadmc::attitude {

struct Sbs {
  static constexpr const char* kName = "sbs";
  /// Unit of the gain the gain metrics report (K: the fixed switching gain).
  static constexpr const char* kGainUnit = "rad/s^2";
  template <class S>
  static Vec3<S> initial_gain(const AttitudeGainsT<S>& g, const Vec3<S>&) {
    return g.K.template cast<S>();
  }
  template <class S>
  static Vec3<S> command(const BacksteppingTermsT<S>& t, const AttitudeGainsT<S>& g,
                         const Vec3<S>& a_nominal, const Vec3<S>& K) {
    return sliding_attitude_command(t, g, a_nominal, K);
  }
  template <class S>
  static void update(Vec3<S>&, const BacksteppingTermsT<S>&, const AttitudeGainsT<S>&,
                     double) {}
};

}  // namespace quadmc::attitude
