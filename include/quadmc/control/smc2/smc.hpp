#pragma once
/// @file
/// `smc` (dissertation 7.2, (7.12)): u = -lambda x' - K sgn(x' + lambda x).

#include "quadmc/control/smc_law.hpp"

namespace quadmc::smc2 {

struct Smc : FixedSmcGain {
  static constexpr const char* kName = "smc";
  template <class S>
  static S command(const SmcGains& g, const S&, const S& x1, const S& x2) {
    return -g.lambda * x2 - g.K * g.switching(smc_surface(g, x1, x2));
  }
};

}  // namespace quadmc::smc2
