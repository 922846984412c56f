#pragma once
/// @file
/// The two adaptation laws of a switching gain K^ (dissertation 7.3), shared by the
/// attitude laws (asbs1, asbs2: one K^ per body axis, s = z2) and the smc2 laws (asmc1,
/// asmc2: s = the sliding variable), discretised by explicit Euler over one control
/// period dt [s]:
///   law 1, Huang (7.18), (7.22c):   K^' = gamma |s|
///   law 2, Plestan (7.20), (7.22d): K^' = gamma |s| sign(|s| - eps) if K^ > mu, else mu
/// The discrete Plestan law is projected onto K^ >= mu, the invariant of its continuous
/// law.

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// One Euler step of Huang's law: K += dt gamma |s|.
template <class S>
inline void huang_update(S& K, const S& s, const S& gamma, double dt) {
  K += (dt * gamma) * qm::abs(s);
}

/// One Euler step of Plestan's law, projected onto K >= mu.
template <class S>
inline void plestan_update(S& K, const S& s, const S& gamma, const S& epsilon,
                           const S& mu, double dt) {
  const S a = qm::abs(s);
  const S direction =
      qm::select(a > epsilon, S(1.0), qm::select(a < epsilon, S(-1.0), S(0.0)));
  const S rate = qm::select(K > mu, S(gamma * a * direction), S(mu));
  K = qm::fmax(K + dt * rate, S(mu));
}

}  // namespace quadmc
