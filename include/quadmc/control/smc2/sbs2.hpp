#pragma once
/// @file
/// `sbs2`, sliding backstepping (dissertation 7.4, (7.35)):
///   u2 = -l1 x2 - K sgn(x2 + l1 x1)
/// (erratum 7: no "- 1" inside sgn and no -l1^2 x1; with f1 = 0 this is exactly the
/// plain SMC law (7.12), a property tests/control/smc_test.cpp checks).

#include "quadmc/control/smc_law.hpp"

namespace quadmc::smc2 {

struct Sbs2 : FixedSmcGain {
  static constexpr const char* kName = "sbs2";
  template <class S>
  static S command(const SmcGains& g, const S&, const S& x1, const S& x2) {
    return -g.lambda * x2 - g.K * g.switching(smc_surface(g, x1, x2));
  }
};

}  // namespace quadmc::smc2
