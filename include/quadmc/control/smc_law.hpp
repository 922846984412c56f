#pragma once
/// @file
/// Common part of the sliding-mode laws of the dissertation's second-order example
/// (ch. 7), x'' = I sin x + delta(t) + u: the sliding variable s = x' + lambda x. A law
/// is a type (control/smc2/*.hpp) with
///   static constexpr const char* kName;
///   template <class S> static S command(gains, gain, x1, x2);
///   template <class S> static void update(S& gain, gains, s, dt);
/// where `gain` is K^ of the adaptive laws (K for the fixed-gain ones), K^(0) = K.

#include "quadmc/control/smc_gains.hpp"
#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Sliding variable s = x2 + lambda x1.
template <class S>
inline S smc_surface(const SmcGains& g, const S& x1, const S& x2) {
  return x2 + g.lambda * x1;
}

/// Shared update of the fixed-gain laws: nothing adapts.
struct FixedSmcGain {
  template <class S>
  static void update(S&, const SmcGains&, const S&, double) {}
};

}  // namespace quadmc
