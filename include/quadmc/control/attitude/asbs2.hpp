#pragma once
/// @file
/// `asbs2`: adaptive sliding backstepping with Plestan's law (dissertation 7.3.2, (7.20),
/// 7.5): u = u0 - K^ (.) sgn(z2), K^' = gamma |z2| sign(|z2| - eps) if K^ > mu, else mu;
/// K^(0) = K. The law of the chapter 8 figures (erratum 11).

#include "quadmc/control/adaptive_gain.hpp"
#include "quadmc/control/attitude_backstepping.hpp"

namespace quadmc::attitude {

struct Asbs2 {
  static constexpr const char* kName = "asbs2";
  /// Unit of the gain the gain metrics report (K-hat).
  static constexpr const char* kGainUnit = "rad/s^2";
  template <class S>
  static Vec3<S> initial_gain(const AttitudeGainsT<S>& g, const Vec3<S>&) {
    return g.K.template cast<S>();
  }
  template <class S>
  static Vec3<S> command(const BacksteppingTermsT<S>& t, const AttitudeGainsT<S>& g,
                         const Vec3<S>& a_nominal, const Vec3<S>& K_hat) {
    return sliding_attitude_command(t, g, a_nominal, K_hat);
  }
  template <class S>
  static void update(Vec3<S>& K_hat, const BacksteppingTermsT<S>& t,
                     const AttitudeGainsT<S>& g, double dt) {
    for (int i = 0; i < 3; ++i)
      plestan_update(K_hat[i], t.z2[i], g.gamma, g.epsilon, g.mu, dt);
  }
};

}  // namespace quadmc::attitude
