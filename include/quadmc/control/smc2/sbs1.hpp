#pragma once
/// @file
/// `sbs1`, sliding backstepping (dissertation 7.4, (7.37a)):
///   u1 = -(1 + l1 l2) x1 - (l1 + l2) x2 - K sgn(x2 + l1 x1).

#include "quadmc/control/smc_law.hpp"

namespace quadmc::smc2 {

struct Sbs1 : FixedSmcGain {
  static constexpr const char* kName = "sbs1";
  template <class S>
  static S command(const SmcGains& g, const S&, const S& x1, const S& x2) {
    return -(1.0 + g.lambda * g.lambda2) * x1 - (g.lambda + g.lambda2) * x2 -
           g.K * g.switching(smc_surface(g, x1, x2));
  }
};

}  // namespace quadmc::smc2
